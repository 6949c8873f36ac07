"""Runs the scenarios of scenarios/*.toml through the packaged FMU with fmpy's
FMU2Slave, stepping it by hand so that closed-loop triggers can act.

Scenario format (TOML; see scenarios/README.md for the full description):

    name, title, description, stop_time, step (communication step, s)
    modes = ["paper", "human"]       # controller configurations (modes.toml)
    [parameters]  name = value       # start values of parameters
    [inputs]      name = value       # initial input values
    [[changes]]   time, input, value, ramp (s, 0 = step)
    [[triggers]]  when (variable), within (tolerance), of (number or variable),
                  after (s), set = {input = value}   # fires once
    [[trajectories]] input, kind ("sine" | "minimum_jerk"), start, end, ...
    [[variants]]  name, parameters = {...}, inputs = {...}
    [[analysis]]  kind, ... (evaluated by validation.report)

Inputs are held over each communication step [t, t + step]; outputs are
recorded at every communication point before the inputs for the next step are
decided (so a trigger reacts one step after its condition, like a person's
decision reacting to what it has seen).
"""

import math
import shutil
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parent.parent
SCENARIO_DIR = ROOT / "scenarios"
DEFAULT_FMU = ROOT / "target" / "fmu" / "ActiveArm.fmu"
MUSCLES = ("BIClong", "BICshort", "TRIlong", "TRIlat", "TRImed", "BRA", "BRD", "PT", "SUP")
EPS = 1e-9


@dataclass
class Scenario:
    name: str
    title: str
    description: str
    stop_time: float
    step: float
    modes: list
    parameters: dict
    inputs: dict
    changes: list
    triggers: list
    trajectories: list
    variants: list
    analysis: list
    path: Path = None
    raw: dict = field(default_factory=dict)


def load_scenario(path):
    path = Path(path)
    with open(path, "rb") as file:
        data = tomllib.load(file)
    for key in ("name", "stop_time"):
        if key not in data:
            raise ValueError(f"{path}: missing '{key}'")
    variants = data.get("variants") or [{"name": ""}]
    return Scenario(
        name=data["name"], title=data.get("title", data["name"]),
        description=data.get("description", ""), stop_time=float(data["stop_time"]),
        step=float(data.get("step", 1e-3)), modes=list(data.get("modes", ["paper"])),
        parameters=dict(data.get("parameters", {})), inputs=dict(data.get("inputs", {})),
        changes=list(data.get("changes", [])), triggers=list(data.get("triggers", [])),
        trajectories=list(data.get("trajectories", [])), variants=variants,
        analysis=list(data.get("analysis", [])), path=path, raw=data)


def load_scenarios(directory=SCENARIO_DIR):
    """All scenarios of the directory (modes.toml excluded), sorted by file name."""
    return [load_scenario(p) for p in sorted(Path(directory).glob("*.toml"))
            if p.name != "modes.toml"]


def load_modes(directory=SCENARIO_DIR):
    """The controller configurations: mode name -> {"parameters", "description"}."""
    with open(Path(directory) / "modes.toml", "rb") as file:
        return tomllib.load(file)


def trajectory_value(spec, t):
    """The value of a smooth trajectory at time t (before start: its start
    value; after end: its end value)."""
    kind = spec["kind"]
    start = float(spec.get("start", 0.0))
    if kind == "sine":
        end = float(spec.get("end", math.inf))
        tau = min(max(t, start), end) - start
        return (float(spec.get("offset", 0.0)) + float(spec["amplitude"])
                * math.sin(2 * math.pi * float(spec["frequency"]) * tau
                           + float(spec.get("phase", 0.0))))
    if kind == "minimum_jerk":
        duration = float(spec["duration"])
        s = min(max((t - start) / duration, 0.0), 1.0)
        a, b = float(spec["from"]), float(spec["to"])
        return a + (b - a) * (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5)
    raise ValueError(f"unknown trajectory kind {kind!r}")


class Inputs:
    """The scenario's input schedule: timed changes (steps and ramps), smooth
    trajectories and closed-loop triggers, evaluated one communication point
    at a time."""

    def __init__(self, scenario, initial):
        self.values = dict(initial)
        self.changes = sorted(scenario.changes, key=lambda c: float(c["time"]))
        self.pending = list(range(len(self.changes)))
        self.ramps = {}  # input -> (t0, duration, from, to)
        self.trajectories = scenario.trajectories
        self.triggers = [dict(tr, fired=None) for tr in scenario.triggers]

    def _start(self, name, t0, value, ramp):
        if ramp > 0:
            self.ramps[name] = (t0, ramp, self.values.get(name, 0.0), float(value))
        else:
            self.ramps.pop(name, None)
            self.values[name] = float(value)

    def advance(self, t):
        """Applies the changes due at t and evaluates ramps and trajectories."""
        while self.pending and float(self.changes[self.pending[0]]["time"]) <= t + EPS:
            c = self.changes[self.pending.pop(0)]
            self._start(c["input"], float(c["time"]), c["value"], float(c.get("ramp", 0.0)))
        for name, (t0, duration, a, b) in list(self.ramps.items()):
            s = min(max((t - t0) / duration, 0.0), 1.0)
            self.values[name] = a + (b - a) * s
            if s >= 1.0:
                del self.ramps[name]
        for spec in self.trajectories:
            if t + EPS >= float(spec.get("start", 0.0)) and t <= float(spec.get("end", math.inf)) + EPS:
                self.values[spec["input"]] = trajectory_value(spec, t)

    def react(self, t, observed):
        """Fires the triggers whose condition holds at t; `observed` maps names
        of outputs (and the current inputs) to values."""
        lookup = {**observed, **self.values}
        for tr in self.triggers:
            if tr["fired"] is not None or t + EPS < float(tr.get("after", 0.0)):
                continue
            of = tr["of"]
            reference = lookup[of] if isinstance(of, str) else float(of)
            if abs(lookup[tr["when"]] - reference) <= float(tr["within"]):
                tr["fired"] = t
                for name, value in tr["set"].items():
                    self._start(name, t, value, float(tr.get("ramp", 0.0)))


class Fmu:
    """The packaged FMU, extracted once; runs scenarios in fresh instances."""

    def __init__(self, path=DEFAULT_FMU):
        self.path = str(path)
        self.md = read_model_description(self.path)
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.unzipped = extract(self.path)
        self.outputs = [v.name for v in self.md.modelVariables
                        if v.causality == "output" and v.type == "Real"]
        self.input_names = [v.name for v in self.md.modelVariables if v.causality == "input"]
        self._count = 0

    def close(self):
        shutil.rmtree(self.unzipped, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def mode_items(self):
        """Items of the controller.mode enumeration: name -> value."""
        for t in self.md.typeDefinitions:
            if t.name == "ControllerMode":
                return {item.name: int(item.value) for item in t.items}
        return {}

    def has(self, name):
        return name in self.variables

    def _set(self, slave, values):
        for name, value in values.items():
            v = self.variables[name]
            if v.type == "Real":
                slave.setReal([v.valueReference], [float(value)])
            elif v.type == "Boolean":
                slave.setBoolean([v.valueReference], [bool(value)])
            else:
                slave.setInteger([v.valueReference], [int(value)])

    def simulate(self, scenario, parameters=None, inputs=None):
        """One run of the scenario with extra parameters and initial inputs
        (mode and variant). Returns a dict: name -> numpy array, with "time",
        every Real output and every input as applied over the following step;
        plus "_triggers": {index: fire time}."""
        md = self.md
        self._count += 1
        slave = FMU2Slave(guid=md.guid, unzipDirectory=self.unzipped,
                          modelIdentifier=md.coSimulation.modelIdentifier,
                          instanceName=f"{scenario.name}_{self._count}")
        all_parameters = {**scenario.parameters, **(parameters or {})}
        initial = {**scenario.inputs, **(inputs or {})}
        schedule = Inputs(scenario, {**{n: float(self.variables[n].start or 0.0)
                                        for n in self.input_names}, **initial})
        out_refs = [self.variables[n].valueReference for n in self.outputs]
        in_names = list(schedule.values)
        in_refs = [self.variables[n].valueReference for n in in_names]
        steps = int(round(scenario.stop_time / scenario.step))
        rows = np.empty((steps + 1, len(self.outputs)))
        applied = np.empty((steps + 1, len(in_names)))
        time = np.arange(steps + 1) * scenario.step
        try:
            slave.instantiate()
            slave.setupExperiment(startTime=0.0, stopTime=scenario.stop_time)
            self._set(slave, all_parameters)
            schedule.advance(0.0)
            slave.setReal(in_refs, [schedule.values[n] for n in in_names])
            slave.enterInitializationMode()
            slave.exitInitializationMode()
            for k in range(steps + 1):
                t = float(time[k])
                rows[k] = slave.getReal(out_refs)
                schedule.advance(t)
                schedule.react(t, dict(zip(self.outputs, rows[k])))
                applied[k] = [schedule.values[n] for n in in_names]
                if k == steps:
                    break
                slave.setReal(in_refs, list(applied[k]))
                slave.doStep(currentCommunicationPoint=t, communicationStepSize=scenario.step)
            slave.terminate()
        finally:
            slave.freeInstance()
        result = {"time": time}
        result.update({n: rows[:, j] for j, n in enumerate(self.outputs)})
        result.update({n: applied[:, j] for j, n in enumerate(in_names)})
        result["_triggers"] = {i: tr["fired"] for i, tr in enumerate(schedule.triggers)}
        return result


@dataclass
class Run:
    scenario: Scenario
    mode: str
    variant: str
    parameters: dict
    inputs: dict
    result: dict


def runs_of(fmu, scenario, modes_config, modes=None, extra_parameters=None):
    """Every (mode, variant) run of a scenario that the FMU supports; modes not
    offered by the FMU's controller.mode are skipped (returned in `skipped`)."""
    items = fmu.mode_items()
    runs, skipped = [], []
    for mode in scenario.modes:
        if modes is not None and mode not in modes:
            continue
        config = modes_config[mode]
        if mode not in items:
            skipped.append(mode)
            continue
        parameters = {**config.get("parameters", {}), "controller.mode": items[mode]}
        parameters = {k: v for k, v in parameters.items() if fmu.has(k)}
        for variant in scenario.variants:
            p = {**parameters, **variant.get("parameters", {}), **(extra_parameters or {})}
            i = dict(variant.get("inputs", {}))
            result = fmu.simulate(scenario, p, i)
            runs.append(Run(scenario, mode, variant.get("name", ""), p, i, result))
    return runs, skipped
