"""Every exported function is callable; unsupported ones and wrong call
orders return an error status (fmpy raises FMICallException)."""

import subprocess
from pathlib import Path

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (fmi2DoStepStatus, fmi2LastSuccessfulTime, fmi2PendingStatus,
                       fmi2Terminated)

COMMON = """GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance
SetupExperiment EnterInitializationMode ExitInitializationMode Terminate Reset
GetReal GetInteger GetBoolean GetString SetReal SetInteger SetBoolean SetString
GetFMUstate SetFMUstate FreeFMUstate SerializedFMUstateSize SerializeFMUstate
DeSerializeFMUstate GetDirectionalDerivative""".split()
CO_SIMULATION = """SetRealInputDerivatives GetRealOutputDerivatives DoStep CancelStep
GetStatus GetRealStatus GetIntegerStatus GetBooleanStatus GetStringStatus""".split()


def test_every_co_simulation_function_is_exported(unzipped):
    library = Path(unzipped) / "binaries" / "linux64" / "ActiveArm.so"
    symbols = subprocess.run(["nm", "-D", "--defined-only", str(library)],
                             capture_output=True, text=True, check=True).stdout.split()
    missing = [f"fmi2{name}" for name in COMMON + CO_SIMULATION if f"fmi2{name}" not in symbols]
    assert missing == []


def test_inquiry_functions(make_instance):
    fmu = make_instance()
    assert fmu.slave.getTypesPlatform() == "default"
    assert fmu.slave.getVersion() == "2.0"


def test_debug_logging_accepts_declared_categories_only(make_instance, model_description):
    fmu = make_instance()
    fmu.instantiate()
    categories = [c.name for c in model_description.logCategories]
    fmu.slave.setDebugLogging(True, categories)
    fmu.slave.setDebugLogging(False, [])
    with pytest.raises(FMICallException):
        fmu.slave.setDebugLogging(True, ["noSuchCategory"])


UNSUPPORTED = {
    "getDirectionalDerivative": lambda f: f.slave.getDirectionalDerivative(
        [f.refs["elbow.angle"]], [f.refs["elbow.target"]], [1.0]),
    "setRealInputDerivatives": lambda f: f.slave.setRealInputDerivatives(
        [f.refs["elbow.target"]], [1], [0.0]),
    "getRealOutputDerivatives": lambda f: f.slave.getRealOutputDerivatives(
        [f.refs["elbow.angle"]], [1]),
    "cancelStep": lambda f: f.slave.cancelStep(),
}


@pytest.mark.parametrize("name", sorted(UNSUPPORTED))
def test_unsupported_functions_return_error(make_instance, name):
    fmu = make_instance()
    fmu.start()
    with pytest.raises(FMICallException) as error:
        UNSUPPORTED[name](fmu)
    assert error.value.status == 3  # fmi2Error
    # After an error the instance is usable again once reset.
    fmu.slave.reset()
    fmu.start()
    fmu.slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)


def test_status_inquiries(make_instance):
    fmu = make_instance()
    fmu.start()
    fmu.slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
    # No asynchronous steps: the last successful time and the terminated
    # flag are meaningful; the pending and string status are not.
    assert fmu.slave.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(0.01)
    assert fmu.slave.getBooleanStatus(fmi2Terminated) is False
    for inquiry, kind in [(fmu.slave.getStatus, fmi2DoStepStatus),
                          (fmu.slave.getStatus, fmi2PendingStatus),
                          (fmu.slave.getIntegerStatus, fmi2DoStepStatus),
                          (fmu.slave.getStringStatus, fmi2PendingStatus)]:
        try:
            inquiry(kind)
        except FMICallException as error:
            assert error.status in (2, 3), error  # discard or error, never fatal


def test_get_of_every_type(make_instance, model_description):
    fmu = make_instance()
    fmu.start()
    booleans = [v.valueReference for v in model_description.modelVariables if v.type == "Boolean"]
    integers = [v.valueReference for v in model_description.modelVariables
                if v.type in ("Integer", "Enumeration")]
    assert len(fmu.slave.getBoolean(booleans)) == len(booleans)
    assert len(fmu.slave.getInteger(integers)) == len(integers)
    assert fmu.slave.getString([]) == []
    fmu.slave.setString([], [])


INVALID_ACCESS = {
    "getReal unknown reference": lambda f: f.slave.getReal([100000]),
    "getString (no String variables)": lambda f: f.slave.getString([1]),
    "setString (no String variables)": lambda f: f.slave.setString([1], ["x"]),
    "setBoolean unknown reference": lambda f: f.slave.setBoolean([100000], [True]),
}


@pytest.mark.parametrize("name", sorted(INVALID_ACCESS))
def test_invalid_access_is_an_error(make_instance, name):
    fmu = make_instance()
    fmu.start()
    with pytest.raises(FMICallException):
        INVALID_ACCESS[name](fmu)


def test_wrong_guid_fails_to_instantiate(make_instance):
    fmu = make_instance(guid="{00000000-0000-0000-0000-000000000000}")
    with pytest.raises(Exception, match="instantiate"):
        fmu.instantiate()


def test_step_before_initialization_is_an_error(make_instance):
    fmu = make_instance()
    fmu.instantiate()
    with pytest.raises(FMICallException):
        fmu.slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)


def test_setup_experiment_after_initialization_is_an_error(make_instance):
    fmu = make_instance()
    fmu.start()
    with pytest.raises(FMICallException):
        fmu.slave.setupExperiment(startTime=0.0)
    with pytest.raises(FMICallException):
        fmu.slave.enterInitializationMode()


def test_parameter_cannot_change_after_initialization(make_instance):
    fmu = make_instance()
    fmu.start()
    with pytest.raises(FMICallException):
        fmu.set({"elbow.angle_start": 1.0})


def test_exit_initialization_without_enter_is_an_error(make_instance):
    fmu = make_instance()
    fmu.instantiate()
    with pytest.raises(FMICallException):
        fmu.slave.exitInitializationMode()


def test_step_after_terminate_is_an_error(make_instance):
    fmu = make_instance()
    fmu.start()
    fmu.slave.terminate()
    with pytest.raises(FMICallException):
        fmu.slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)


def test_step_from_the_wrong_time_is_an_error(make_instance):
    fmu = make_instance()
    fmu.start()
    fmu.slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    with pytest.raises(FMICallException):
        fmu.slave.doStep(currentCommunicationPoint=0.5, communicationStepSize=1e-3)


INVALID_VALUES = {
    "NaN parameter": lambda f: f.set({"elbow.angle_start": float("nan")}),
    "parameter out of range": lambda f: f.set({"elbow.angle_start": 100.0}),
    "unknown enumeration item": lambda f: f.set({"controller.mode": 99}),
    "setting an output": lambda f: f.slave.setReal([f.refs["elbow.angle"]], [0.5]),
}


@pytest.mark.parametrize("name", sorted(INVALID_VALUES))
def test_invalid_values_are_rejected(make_instance, name):
    fmu = make_instance()
    fmu.instantiate()
    with pytest.raises(FMICallException):
        INVALID_VALUES[name](fmu)
