"""Before any value is set, the binary reports the model description's start
values (read in initialization mode: FMI 2.0 allows no fmi2Get* before it)."""

import pytest


def test_every_parameter_and_input_starts_at_the_declared_value(make_instance, model_description):
    fmu = make_instance()
    fmu.instantiate()
    fmu.slave.setupExperiment(startTime=0.0)
    fmu.slave.enterInitializationMode()
    checked = 0
    for v in model_description.modelVariables:
        if v.causality not in ("parameter", "input"):
            continue
        if v.type == "Real":
            assert fmu.slave.getReal([v.valueReference])[0] == float(v.start), v.name
        elif v.type == "Boolean":
            expected = v.start in (True, "true", "1")
            assert fmu.slave.getBoolean([v.valueReference])[0] == expected, v.name
        else:
            assert fmu.slave.getInteger([v.valueReference])[0] == int(v.start), v.name
        checked += 1
    assert checked > 20


@pytest.mark.parametrize("name", ["elbow.angle", "forearm.angle"])
def test_outputs_after_initialization_are_the_start_posture(make_instance, name):
    fmu = make_instance()
    fmu.start()
    start = fmu.get([name.replace(".angle", ".angle_start")])[0]
    assert fmu.get([name])[0] == start
