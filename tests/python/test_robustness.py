"""Robustness through fmpy (issue 5): misuse an importer or a user can
produce gives fmi2Error / fmi2Warning with a log message naming the call or
the variable, and nothing worse; every call in every state; bad steps;
corrupt FMU state blobs; recovery; physical extremes. The same cases are
tested through the C API in tests/robustness_*.rs."""

import ctypes
import itertools
import math
import os

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CoSimulation,
                       fmi2LastSuccessfulTime)
from fmpy.logging import addLoggerProxy

LABELS = ["ok", "warning", "discard", "error", "fatal", "pending"]


# Every logger handed to fmpy's native proxy (see Recorder).
_PROXIED_LOGGERS = []


class Recorder:
    """A logger that keeps every (status label, formatted message)."""

    def __init__(self):
        self.entries = []
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(ctypes.CDLL(None).calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(ctypes.CDLL(None).free)
        # fmpy's native proxy formats the variadic message for Python. It
        # keeps one Python logger for the whole process (the last one added),
        # which fmpy's default callbacks also go through: keep every
        # recorder's callback alive, so that an instance logging after this
        # recorder's test (with fmpy's defaults) does not call a freed one.
        addLoggerProxy(ctypes.byref(self.callbacks))
        _PROXIED_LOGGERS.append(self.callbacks)  # holds the Python thunk (its _objects)

    def _log(self, env, name, status, category, message):
        self.entries.append((LABELS[status], message.decode("utf-8", "replace")))

    def has(self, label, *parts):
        return any(s == label and all(p in m for p in parts) for s, m in self.entries)


# scripts/valgrind.sh starts every instance at elbow 90°, where the given
# feedback gains suffice and initialization analyses the loop once: at the
# default start posture it tries three gain factors (25 ms here, about 10 s
# under valgrind, for every test: fmpy unloads the library with each
# instance, and the process-wide memo of the choice with it).
VALGRIND_ELBOW_START = (float(os.environ["ACTIVEARM_VALGRIND_ELBOW_START"])
                        if "ACTIVEARM_VALGRIND_ELBOW_START" in os.environ else None)


class Arm:
    """An FMU2Slave with a recording logger and names for references."""

    def __init__(self, md, unzipped, name="robust"):
        self.md = md
        self.log = Recorder()
        self.var = {v.name: v for v in md.modelVariables}
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                               modelIdentifier=md.coSimulation.modelIdentifier,
                               instanceName=name)
        self.slave.instantiate(callbacks=self.log.callbacks)

    def vr(self, name):
        return self.var[name].valueReference

    def set(self, name, value):
        return self.slave.setReal([self.vr(name)], [value])

    def get(self, name):
        return self.slave.getReal([self.vr(name)])[0]

    def initialize(self, stop_time=2.0):
        if VALGRIND_ELBOW_START is not None:
            for name in ("elbow.angle_start", "elbow.target"):
                self.set(name, VALGRIND_ELBOW_START)
            # The start posture's analysis only: the vehicle-load analyses
            # triple the initialization under valgrind, and the C harness
            # runs them there.
            self.slave.setBoolean([self.vr("controller.check_vehicle_loads")], [False])
        self.slave.setupExperiment(startTime=0.0, stopTime=stop_time)
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()

    def recover(self):
        """fmi2Reset, initialize, one step: the instance is usable again."""
        self.slave.reset()
        self.initialize()
        self.slave.doStep(0.0, 1e-3)

    def free(self):
        self.slave.freeInstance()


@pytest.fixture
def arm(model_description, unzipped):
    created = []

    def make(name="robust"):
        instance = Arm(model_description, unzipped, name)
        created.append(instance)
        return instance

    yield make
    for instance in reversed(created):
        instance.free()


def settable_reals(md):
    return [v.name for v in md.modelVariables
            if v.type == "Real" and v.causality in ("input", "parameter")]


# ---------------------------------------------------------------- values

@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf], ids=["nan", "inf", "-inf"])
def test_non_finite_on_every_input_and_parameter(arm, model_description, bad):
    fmu = arm()
    names = settable_reals(model_description)
    assert len(names) > 20
    for name in names:
        with pytest.raises(FMICallException) as error:
            fmu.set(name, bad)
        assert error.value.status == 3
        assert fmu.log.has("error", "fmi2SetReal", name), name
        fmu.slave.reset()
    fmu.recover()


ABSURD = [("elbow.target", 100.0), ("hand.force.x", 1e9), ("hand.force.z", -1e9),
          ("hand.payload_mass", -1.0), ("activation_dynamics.activation_time_constant", 0.0),
          ("activation_dynamics.deactivation_time_constant", -0.05),
          ("pid.derivative_filter_time", 0.0), ("solver.step_size", -1e-3),
          ("cocontraction", 5.0), ("neural_delay", -1.0)]


@pytest.mark.parametrize("name,value", ABSURD)
def test_absurd_values_are_errors_naming_the_variable(arm, name, value):
    fmu = arm()
    with pytest.raises(FMICallException):
        fmu.set(name, value)
    assert fmu.log.has("error", "fmi2SetReal", name)
    fmu.recover()


def test_target_outside_the_range_of_motion_is_clamped_with_a_warning(arm):
    fmu = arm()
    fmu.initialize()
    fmu.set("elbow.target", 3.0)  # fmi2Warning: fmpy does not raise
    assert fmu.log.has("warning", "elbow.target", "clamped")
    time = 0.0
    for _ in range(200):
        fmu.slave.doStep(time, 5e-3)
        time += 5e-3
    assert 2.0 < fmu.get("elbow.angle") < 2.7


def test_unknown_references_nvr_zero_and_strings(arm, model_description):
    fmu = arm()
    fmu.initialize()
    assert fmu.slave.getReal([]) == []
    fmu.slave.setReal([], [])
    for call in [lambda: fmu.slave.getReal([99999]), lambda: fmu.slave.setReal([99999], [1.0]),
                 lambda: fmu.slave.getInteger([4242]), lambda: fmu.slave.setBoolean([4242], [True]),
                 lambda: fmu.slave.getString([0]), lambda: fmu.slave.setString([0], ["text"])]:
        with pytest.raises(FMICallException):
            call()
        fmu.slave.reset()
        fmu.initialize()
    assert fmu.log.has("error", "unknown Real value reference 99999")


# ------------------------------------------------- instantiation and callbacks

def _raw_instantiate(fmu_slave, name, callbacks, logging_on=0):
    f = fmu_slave.dll.fmi2Instantiate
    f.restype = ctypes.c_void_p
    f.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_void_p,
                  ctypes.c_int, ctypes.c_int]
    return f(name, fmi2CoSimulation, fmu_slave.guid.encode(), b"file:///tmp", callbacks, 0,
             logging_on)


def test_null_callbacks_null_logger_and_huge_name(model_description, unzipped):
    slave = FMU2Slave(guid=model_description.guid, unzipDirectory=unzipped,
                      modelIdentifier="ActiveArm", instanceName="raw")
    free = slave.dll.fmi2FreeInstance
    free.argtypes = [ctypes.c_void_p]
    try:
        # NULL callback struct: NULL, no crash.
        assert _raw_instantiate(slave, b"a", None) is None
        # NULL logger, logging on, then misuse.
        silent = fmi2CallbackFunctions()
        c = _raw_instantiate(slave, b"a", ctypes.addressof(silent), 1)
        assert c
        step = slave.dll.fmi2DoStep
        step.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
        assert step(c, 0.0, 1e-3, 1) == 3
        free(c)
        # NULL and empty names are refused; a 10 kB name works.
        recorder = Recorder()
        address = ctypes.addressof(recorder.callbacks)
        assert _raw_instantiate(slave, None, address) is None
        assert _raw_instantiate(slave, b"", address) is None
        assert recorder.has("error", "instanceName")
        c = _raw_instantiate(slave, b"n" * 10240, address, 1)
        assert c
        assert step(c, 0.0, 1e-3, 1) == 3
        free(c)
        # NULL component.
        assert step(None, 0.0, 1e-3, 1) == 3
        free(None)
    finally:
        slave.freeLibrary()


# ------------------------------------------------------ state machine

I, N, C, T, E = "instantiated", "initialization mode", "step complete", "terminated", "error"
# The FMI 2.0 Co-Simulation calling-sequence table (section 4.2.4), for the
# states reachable through fmpy (step failed is covered by the Rust tests).
STANDARD = {
    "setupExperiment": {I},
    "enterInitializationMode": {I},
    "exitInitializationMode": {N},
    "terminate": {C},
    "reset": {I, N, C, T, E},
    "getReal": {N, C, T, E},
    "setReal": {I, N, C},
    "doStep": {C},
    "getRealStatus": {C, T},
    "getFMUstate": {I, N, C, T, E},
    "setDebugLogging": {I, N, C, T, E},
}
# Stricter than the standard (a safe fmi2Error): an FMU state taken in the
# error state could not be restored, so none is taken.
STRICTER = {("getFMUstate", E)}


def _drive(fmu, state):
    if state == N:
        fmu.slave.setupExperiment(startTime=0.0, stopTime=2.0)
        fmu.slave.enterInitializationMode()
    elif state in (C, T, E):
        fmu.initialize()
        if state == T:
            fmu.slave.terminate()
        if state == E:
            with pytest.raises(FMICallException):
                fmu.slave.doStep(7.0, 1e-3)
    fmu.log.entries.clear()


def _call(fmu, name):
    s = fmu.slave
    return {
        "setupExperiment": lambda: s.setupExperiment(startTime=0.0, stopTime=2.0),
        "enterInitializationMode": s.enterInitializationMode,
        "exitInitializationMode": s.exitInitializationMode,
        "terminate": s.terminate,
        "reset": s.reset,
        "getReal": lambda: s.getReal([fmu.vr("elbow.angle")]),
        "setReal": lambda: s.setReal([fmu.vr("elbow.target")], [0.5]),
        "doStep": lambda: s.doStep(0.0, 1e-3),
        "getRealStatus": lambda: s.getRealStatus(fmi2LastSuccessfulTime),
        "getFMUstate": lambda: s.freeFMUstate(s.getFMUstate()),
        "setDebugLogging": lambda: s.setDebugLogging(True, []),
    }[name]()


@pytest.mark.parametrize("name,state", list(itertools.product(sorted(STANDARD), [I, N, C, T, E])))
def test_every_call_in_every_state(arm, name, state):
    fmu = arm()
    _drive(fmu, state)
    allowed = state in STANDARD[name] and (name, state) not in STRICTER
    if allowed:
        _call(fmu, name)
    else:
        with pytest.raises(FMICallException) as error:
            _call(fmu, name)
        assert error.value.status == 3
        assert fmu.log.has("error", "fmi2" + name[0].upper() + name[1:], f"state {state}")
    fmu.recover()


# ------------------------------------------------------------- stepping

@pytest.mark.parametrize("t,h", [(0.5, 1e-3), (math.nan, 1e-3), (0.0, 0.0), (0.0, -1e-3),
                                 (0.0, math.nan), (0.0, math.inf), (0.0, 2.5)],
                         ids=["mismatch", "nan-time", "h=0", "h<0", "h-nan", "h-inf",
                              "past-stop"])
def test_bad_steps_are_errors(arm, t, h):
    fmu = arm()
    fmu.initialize(stop_time=2.0)
    with pytest.raises(FMICallException):
        fmu.slave.doStep(t, h)
    assert fmu.log.has("error", "fmi2DoStep")
    fmu.recover()


def test_tiny_and_huge_steps(arm):
    fmu = arm()
    fmu.initialize(stop_time=None)
    time = 0.0
    for _ in range(50):
        fmu.slave.doStep(time, 1e-12)
        time += 1e-12
    fmu.slave.doStep(time, 100.0)
    assert fmu.slave.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(100.0 + time)
    assert all(math.isfinite(x) for x in fmu.slave.getReal(
        [v.valueReference for v in fmu.md.modelVariables if v.type == "Real"]))


# ------------------------------------------------------ FMU state blobs

def test_corrupt_blobs_are_rejected_and_the_instance_recovers(arm):
    fmu = arm()
    fmu.initialize()
    fmu.slave.doStep(0.0, 0.01)
    state = fmu.slave.getFMUstate()
    good = bytes(fmu.slave.serializeFMUstate(state))
    fmu.slave.freeFMUstate(state)
    flipped = bytearray(good)
    flipped[len(good) // 3] ^= 0x01
    blobs = {"empty": b"", "truncated": good[:-9], "one byte": good[:1],
             "bit flip": bytes(flipped), "oversized": good + bytes(1 << 20),
             "foreign": b"PK\x03\x04" + bytes(200), "doubled": good + good}
    victim = arm("victim")
    victim.initialize()
    for name, blob in blobs.items():
        with pytest.raises(FMICallException):
            victim.slave.deSerializeFMUstate(blob)
        assert victim.log.has("error", "fmi2DeSerializeFMUstate"), name
        victim.slave.reset()
        victim.initialize()
    # The good blob still works in the instance that refused the others.
    restored = victim.slave.deSerializeFMUstate(good)
    victim.slave.setFMUstate(restored)
    victim.slave.freeFMUstate(restored)
    assert victim.slave.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(0.01)


def test_set_fmu_state_recovers_and_other_instances_are_unaffected(arm):
    reference, victim, bystander = arm("reference"), arm("victim"), arm("bystander")
    for fmu in (reference, victim, bystander):
        fmu.initialize()
    state = victim.slave.getFMUstate()
    names = [reference.vr("elbow.angle"), reference.vr("force.BICshort")]
    expected, seen = [], []
    for k in range(100):
        t = k * 1e-3
        reference.slave.doStep(t, 1e-3)
        expected.append(reference.slave.getReal(names))
        with pytest.raises(FMICallException):
            victim.set("hand.force.z", math.nan)
        victim.slave.setFMUstate(state)  # from the error state
        bystander.slave.doStep(t, 1e-3)
        seen.append(bystander.slave.getReal(names))
    victim.slave.freeFMUstate(state)
    assert np.array_equal(np.array(expected), np.array(seen))
    victim.slave.doStep(0.0, 1e-3)


# ------------------------------------------------------------- physics

def _run_checked(fmu, inputs, duration, h=2e-3):
    reals = [v for v in fmu.md.modelVariables if v.type == "Real" and v.causality == "output"]
    refs = [v.valueReference for v in reals]
    for name, value in inputs.items():
        fmu.set(name, value)
    time = 0.0
    for _ in range(int(round(duration / h))):
        fmu.slave.doStep(time, h)
        time += h
        values = fmu.slave.getReal(refs)
        for v, x in zip(reals, values):
            assert math.isfinite(x), v.name
            if v.min is not None:
                assert x >= float(v.min), (v.name, x)
            if v.max is not None:
                assert x <= float(v.max), (v.name, x)
            if v.name.startswith(("activation.", "excitation.")):
                assert 0.0 <= x <= 1.0, (v.name, x)
    return time


@pytest.mark.parametrize("case", ["cocontraction", "flexion stop", "extension stop", "20 kg"])
def test_physical_extremes_stay_finite_and_in_range(arm, case):
    fmu = arm()
    if case == "20 kg":
        fmu.set("hand.payload_mass", 20.0)
    fmu.initialize(stop_time=None)
    inputs = {
        "cocontraction": {"cocontraction": 1.0},
        "flexion stop": {"elbow.target": 10.0, "forearm.target": 10.0},
        "extension stop": {"elbow.target": -10.0, "forearm.target": -10.0,
                           "hand.moment.y": 100.0},
        "20 kg": {"elbow.target": 1.5},
    }[case]
    _run_checked(fmu, inputs, 2.0)
    angle = fmu.get("elbow.angle")
    assert -0.35 < angle < 2.85
