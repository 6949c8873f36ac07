#!/usr/bin/env bash
# Runs a population study on Dask: bash scripts/study.sh STUDY.toml
# [--scheduler tcp://host:port] [--workers N] [--output DIR] [--fmu PATH]
# Sets up the environment and builds the FMU first, like the other scripts.
# Format and outputs: study/README.md.
set -euo pipefail
cd "$(dirname "$0")/.."
if (($# < 1)); then
    echo "usage: bash scripts/study.sh STUDY.toml [--scheduler tcp://host:port] [--workers N] [--output DIR]" >&2
    exit 2
fi
bash scripts/setup.sh >/dev/null
bash scripts/package.sh >/dev/null
exec .venv/bin/python -m study "$@"
