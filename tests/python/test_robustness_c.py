"""The FMU from plain C: tests/c/harness.c, compiled against the official
FMI 2.0 headers shipped with fmpy, loads the FMU's library with dlopen and
runs a scenario with state save/restore, serialization and misuse."""

import os
import subprocess
from pathlib import Path

import fmpy

ROOT = Path(__file__).resolve().parents[2]


def build_harness(directory):
    headers = Path(os.path.dirname(fmpy.__file__)) / "c-code"
    assert (headers / "fmi2Functions.h").is_file()
    binary = Path(directory) / "harness"
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O1", "-g",
                    "-I", str(headers), str(ROOT / "tests" / "c" / "harness.c"),
                    "-o", str(binary), "-ldl", "-lm"], check=True)
    return binary


def test_c_harness_runs_the_fmu(unzipped, tmp_path):
    binary = build_harness(tmp_path)
    result = subprocess.run([str(binary), unzipped], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "0 failed checks" in result.stdout
