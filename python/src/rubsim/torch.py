"""A PyTorch ``Dataset`` over a rubsim dataset; importing this submodule
imports torch (``import rubsim`` does not).

>>> from rubsim.torch import TorchDataset            # doctest: +SKIP
>>> td = TorchDataset(Dataset("data/", split="train"), length=4096, hop=2048)
>>> x, y = td[0]        # float32 tensor (channels, 4096), class id
"""

from __future__ import annotations

import numpy as np
import torch

from .dataset import Dataset


class TorchDataset(torch.utils.data.Dataset):
    """(x float32 tensor (channels, samples), target) per recording, or per
    window when ``length`` (and ``hop``, default ``length``) is given.
    ``target`` names a label: ``class_id`` (default), a regression target
    (``peak_contact_force_n``, …) or, for windows, ``contact_fraction`` /
    ``in_contact``."""

    def __init__(self, ds: Dataset, length=None, hop=None, target="class_id"):
        if length is None:
            self.x, labels = ds.accel(), ds.labels
        else:
            w = ds.windows(length, hop or length)
            self.x, labels = w.x, w.labels
        self.y = np.asarray(labels[target])

    def __len__(self):
        return len(self.x)

    def __getitem__(self, k):
        return torch.from_numpy(np.ascontiguousarray(self.x[k])), self.y[k].item()
