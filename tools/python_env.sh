#!/usr/bin/env bash
# Creates the Python environment of the independent-reader test
# (tests/record_python.rs) and tools/validate_mcap.py:
#   tools/python_env.sh [VENV_DIR]     (default .venv)
# then run tests with RUBSIM_PYTHON=VENV_DIR/bin/python (or keep .venv).
# Versions are pinned to ones tested together here (Python 3.11).
set -euo pipefail
venv="${1:-.venv}"
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet \
    mcap==1.6.0 \
    mcap-protobuf-support==0.6.0 \
    protobuf==7.37.0 \
    pymcap-cli==0.34.0 \
    numpy==2.4.6
echo "Python environment ready: $venv/bin/python"
