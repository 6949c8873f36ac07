"""Fixtures: the packaged FMU (built by scripts/test.sh before pytest runs)."""

import os
import shutil
from pathlib import Path

import pytest
from fmpy import extract, read_model_description

from activearm_fmu import Instance

ROOT = Path(__file__).resolve().parents[2]
# ACTIVEARM_FMU may name another build of the FMU to test.
FMU_PATH = Path(os.environ.get("ACTIVEARM_FMU", ROOT / "target" / "fmu" / "ActiveArm.fmu"))


@pytest.fixture(scope="session")
def fmu_path():
    if not FMU_PATH.is_file():
        pytest.fail(f"{FMU_PATH} is missing: build it with `cargo run --release -p package` "
                    "(scripts/test.sh does this before running pytest)", pytrace=False)
    return str(FMU_PATH)


@pytest.fixture(scope="session")
def model_description(fmu_path):
    return read_model_description(fmu_path)


@pytest.fixture(scope="session")
def unzipped(fmu_path):
    directory = extract(fmu_path)
    yield directory
    shutil.rmtree(directory, ignore_errors=True)


@pytest.fixture
def make_instance(model_description, unzipped):
    """Factory of FMU2Slave wrappers; every instance is freed after the test."""
    created = []

    def make(name="test", **kwargs):
        instance = Instance(model_description, unzipped, name, **kwargs)
        created.append(instance)
        return instance

    yield make
    for instance in reversed(created):
        instance.free()
