"""rubsim diagnostic benchmark.

A suite file (``benchmarks/*.toml``) names a dataset scenario, a recording
count, split rules and tasks. ``rubsim-bench build`` generates the dataset
and its feature table with the rubsim binary and freezes the task files;
``rubsim-bench baselines`` fits the shipped baselines and writes their
predictions; ``rubsim-bench score`` scores any predictions CSV (the
baselines' go through the same code) and writes ``report.md``,
``scores.json`` and the figures. See benchmarks/README.md.
"""

__version__ = "0.1.0"
