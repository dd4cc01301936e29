"""rubsim: load synthetic blade-casing rub recordings (MCAP) into numpy.

``Recording`` reads one recording lazily (only the topics asked for);
``Dataset`` a dataset directory with every label from its manifest.
Submodules: ``rubsim.export`` (Parquet / HuggingFace ``datasets``),
``rubsim.rerun`` (Rerun ``.rrd``), ``rubsim.torch`` (PyTorch ``Dataset``;
imports torch), ``rubsim.reference`` (the whole-file reference reader).
"""

from .dataset import CLASSES, Dataset, Windows
from .recording import Recording, truth_path

__version__ = "0.7.0"
__all__ = ["CLASSES", "Dataset", "Recording", "Windows", "truth_path"]
