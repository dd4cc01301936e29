#!/usr/bin/env bash
# Creates the Python environment of the tests and tools: the rubsim package
# (python/, editable) with every optional part, the benchmark harness
# (benchmarks/harness, importable as rubsim_bench, editable), the
# independent readers the tests compare against (mcap,
# mcap-protobuf-support, pymcap-cli, the official foxglove schemas) and
# pytest:
#   tools/python_env.sh [VENV_DIR]     (default .venv)
# then run tests with RUBSIM_PYTHON=VENV_DIR/bin/python (or keep .venv).
# Versions are pinned to ones tested together here (Python 3.11). torch
# (rubsim.torch and the benchmark's optional CNN baseline) is not
# installed: it is large.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="${1:-.venv}"
# pip through the venv's python: a copied venv's pip script may point at its original
python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet \
    mcap==1.6.0 \
    mcap-protobuf-support==0.6.0 \
    protobuf==7.37.0 \
    pymcap-cli==0.34.0 \
    numpy==2.4.6 \
    scipy==1.17.1 \
    scikit-learn==1.9.1 \
    joblib==1.6.0 \
    threadpoolctl==3.8.0 \
    matplotlib==3.11.2 \
    contourpy==1.3.3 cycler==0.12.1 fonttools==4.69.1 kiwisolver==1.5.1 \
    packaging==26.4 pillow==13.0.0 pyparsing==3.3.3 python-dateutil==4.0.0 \
    setuptools==84.2.1 \
    zstandard==0.26.0 \
    pyarrow==26.0.1 \
    pandas==3.1.2 \
    datasets==5.2.0 \
    rerun-sdk==0.46.1 \
    foxglove-schemas-protobuf==0.4.0 \
    pytest==9.2.0
"$venv/bin/python" -m pip install --quiet --no-deps -e "$root/python"
"$venv/bin/python" -m pip install --quiet --no-build-isolation --no-deps \
    -e "$root/benchmarks/harness"
echo "Python environment ready: $venv/bin/python"
