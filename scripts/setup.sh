#!/usr/bin/env bash
# Idempotent set-up on a fresh Debian machine with a Rust toolchain:
# system packages (only the missing ones) and the Python test environment
# .venv (only when requirements.txt changed since the last install).
set -euo pipefail
cd "$(dirname "$0")/.."

# command -> Debian package that provides it
declare -A PROVIDER=(
    [python3]=python3
    [cc]=gcc
    [readelf]=binutils
    [nm]=binutils
    [c++]=g++
    [unzip]=unzip
    [valgrind]=valgrind
)
missing=()
for command in "${!PROVIDER[@]}"; do
    command -v "$command" >/dev/null 2>&1 || missing+=("${PROVIDER[$command]}")
done
if ! python3 -c 'import venv, ensurepip' >/dev/null 2>&1; then
    missing+=(python3-venv)
fi
if ((${#missing[@]})); then
    echo "setup: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q
    apt-get install -y -q --no-install-recommends $(printf '%s\n' "${missing[@]}" | sort -u)
fi

command -v cargo >/dev/null 2>&1 || {
    echo "setup: cargo not found; install a Rust toolchain (rustup) first" >&2
    exit 1
}

stamp=.venv/.requirements.sha256
wanted=$(sha256sum requirements.txt | cut -d' ' -f1)
if [[ -x .venv/bin/python && -f $stamp && $(cat "$stamp") == "$wanted" ]]; then
    echo "setup: .venv up to date"
else
    [[ -x .venv/bin/python ]] || python3 -m venv .venv
    .venv/bin/python -m pip install -q --disable-pip-version-check -r requirements.txt
    echo "$wanted" >"$stamp"
    echo "setup: .venv installed from requirements.txt"
fi
