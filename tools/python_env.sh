#!/usr/bin/env bash
# Creates the Python environment of the independent-reader test
# (tests/record_python.rs), tools/validate_mcap.py and the benchmark
# harness (benchmarks/harness, importable as rubsim_bench, installed
# editable so the checkout's code is what runs):
#   tools/python_env.sh [VENV_DIR]     (default .venv)
# then run tests with RUBSIM_PYTHON=VENV_DIR/bin/python (or keep .venv).
# pip runs as `python -m pip`: a venv copied from elsewhere keeps pip
# scripts whose first line names the original interpreter.
# Versions are pinned to ones tested together here (Python 3.11). torch
# (the benchmark's optional CNN baseline) is not installed: it is large.
set -euo pipefail
venv="${1:-.venv}"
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
    setuptools==84.2.1
"$venv/bin/python" -m pip install --quiet --no-build-isolation --no-deps \
    -e "$(dirname "$0")/../benchmarks/harness"
echo "Python environment ready: $venv/bin/python"
