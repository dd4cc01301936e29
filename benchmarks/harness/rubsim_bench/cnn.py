"""A small 1D-CNN on raw acceleration windows, the baseline that sees what
the feature table leaves out. Needs torch (not installed by
tools/python_env.sh: it is large); without it the baseline is skipped with
a message.

Input: every accelerometer channel of the measured file, cut into windows
of 4096 samples (0.16 s at 25.6 kHz: 39 blade passes at 2400 rpm), scaled by
one factor (the training windows' standard deviation), so the RMS still
counts. Network: Conv1d(C→16, 64, stride 4) · ReLU · MaxPool(4) ·
Conv1d(16→32, 16) · ReLU · global max pool · Linear(32→classes); Adam
(1e-3), 8 epochs, batches of 64, seeded and single-threaded with
deterministic algorithms. A recording's prediction is the mean of its
windows' class probabilities.
"""

from __future__ import annotations

import numpy as np

from . import data

WINDOW = 4096
EPOCHS = 8
BATCH = 64


def unavailable() -> str:
    """Why the CNN cannot run here, or "" when it can."""
    try:
        import torch  # noqa: F401
    except ImportError:
        return "torch is not installed (pip install torch to run it)"
    return ""


def _windows(dataset_dir, rows_by_id, ids):
    x, owner = [], []
    for k, rid in enumerate(ids):
        _, samples, _ = data.accelerations(dataset_dir, rows_by_id[rid])
        n = samples.shape[1] // WINDOW
        x.append(samples[:, : n * WINDOW].reshape(samples.shape[0], n, WINDOW).transpose(1, 0, 2))
        owner.extend([k] * n)
    return np.concatenate(x).astype(np.float32), np.array(owner)


def fit_predict(dataset_dir, manifest, kind, ids_train, y_train, ids_test, seed):
    """(scores or None, labels) for the test ids, as baselines.model_predict."""
    import torch
    from torch import nn

    torch.manual_seed(seed)
    torch.use_deterministic_algorithms(True)
    torch.set_num_threads(1)
    rows_by_id = {data.recording_id(r): r for r in manifest}
    classes = sorted(set(y_train))
    xa, owner_a = _windows(dataset_dir, rows_by_id, ids_train)
    scale = float(xa.std()) or 1.0
    ya = np.array([classes.index(v) for v in y_train])[owner_a]
    net = nn.Sequential(
        nn.Conv1d(xa.shape[1], 16, 64, stride=4), nn.ReLU(), nn.MaxPool1d(4),
        nn.Conv1d(16, 32, 16), nn.ReLU(), nn.AdaptiveMaxPool1d(1), nn.Flatten(),
        nn.Linear(32, len(classes)),
    )
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    xt, yt = torch.from_numpy(xa / scale), torch.from_numpy(ya)
    gen = torch.Generator().manual_seed(seed)
    for _ in range(EPOCHS):
        for batch in torch.randperm(len(xt), generator=gen).split(BATCH):
            opt.zero_grad()
            nn.functional.cross_entropy(net(xt[batch]), yt[batch]).backward()
            opt.step()
    xb, owner_b = _windows(dataset_dir, rows_by_id, ids_test)
    with torch.no_grad():
        p = torch.softmax(net(torch.from_numpy(xb / scale)), dim=1).numpy()
    per_rec = np.stack([p[owner_b == k].mean(axis=0) for k in range(len(ids_test))])
    labels = np.array(classes)[per_rec.argmax(axis=1)]
    if kind == "binary":
        return per_rec[:, classes.index("1")], labels
    return None, labels
