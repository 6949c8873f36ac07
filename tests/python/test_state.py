"""FMU state: get/set and serialize/deserialize continue identically."""

import numpy as np

NAMES = ["elbow.angle", "elbow.velocity", "forearm.angle", "activation.BIClong", "force.TRIlong"]
STEP = 1e-3


def target(time):
    return {"elbow.target": 1.5 if time >= 0.05 - 1e-9 else 0.2, "forearm.target": 0.3}


def test_get_and_set_state_round_trip(make_instance):
    fmu = make_instance()
    fmu.start()
    time, _ = fmu.run([STEP] * 100, 0.0, NAMES, target)
    state = fmu.slave.getFMUstate()
    _, first = fmu.run([STEP] * 100, time, NAMES, target)
    fmu.slave.setFMUstate(state)
    _, second = fmu.run([STEP] * 100, time, NAMES, target)
    fmu.slave.freeFMUstate(state)
    assert np.array_equal(first, second)


def test_serialized_state_continues_in_a_second_instance(make_instance):
    source = make_instance("source")
    source.start()
    time, _ = source.run([STEP] * 100, 0.0, NAMES, target)
    state = source.slave.getFMUstate()
    serialized = source.slave.serializeFMUstate(state)
    source.slave.freeFMUstate(state)
    _, expected = source.run([STEP] * 100, time, NAMES, target)

    copy = make_instance("copy")
    copy.start()
    restored = copy.slave.deSerializeFMUstate(serialized)
    copy.slave.setFMUstate(restored)
    copy.slave.freeFMUstate(restored)
    _, actual = copy.run([STEP] * 100, time, NAMES, target)
    assert np.array_equal(expected, actual)
