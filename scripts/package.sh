#!/usr/bin/env bash
# Builds target/fmu/ActiveArm.fmu (release library, model description, docs).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release -q -p package
