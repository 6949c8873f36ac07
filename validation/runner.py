"""Runs the scenarios of scenarios/*.toml through the packaged FMU with fmpy's
FMU2Slave, stepping it by hand so that closed-loop triggers can act.

Scenario format (TOML; see scenarios/README.md for the full description):

    name, title, description, stop_time, step (communication step, s)
    modes = ["paper", "human"]       # controller configurations (modes.toml);
                                     # omitted: every mode of modes.toml
    sample = "tuning"                # default sample of the variants:
                                     # "tuning" (in sample) | "validation",
                                     # or a table mode -> sample
    [let]         name = number      # scenario variables; any value written
                                     # "=expression" is computed from them
    [parameters]  name = value       # start values of parameters (an input
                                     # named here, e.g. shoulder.flexion, is
                                     # held at that value over the run)
    [inputs]      name = value       # initial input values
    [[changes]]   time, input, value, ramp (s, 0 = step)
    [[triggers]]  when (variable), within (tolerance), of (number or variable),
                  after (s), set = {input = value}   # fires once
    [[trajectories]] input, kind ("sine" | "minimum_jerk"), start, end, ...
    [[variants]]  name, sample, let = {...}, parameters = {...}, inputs = {...}
    [[analysis]]  kind, ... (evaluated by validation.analysis)
    [[comparisons]] metric, variant, relative_to, ... (ratios between variants)

Inputs are held over each communication step [t, t + step]; outputs are
recorded at every communication point before the inputs for the next step are
decided (so a trigger reacts one step after its condition, like a person's
decision reacting to what it has seen).
"""

import ast
import copy
import math
import operator
import shutil
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

ROOT = Path(__file__).resolve().parent.parent
SCENARIO_DIR = ROOT / "scenarios"
DEFAULT_FMU = ROOT / "target" / "fmu" / "ActiveArm.fmu"
MUSCLES = ("BIClong", "BICshort", "TRIlong", "TRIlat", "TRImed", "BRA", "BRD", "PT", "SUP")
EPS = 1e-9
#: Files of scenarios/ that are not scenarios.
NOT_SCENARIOS = {"modes.toml", "stability.toml"}
#: The two samples: conditions the controller was tuned on, and the others.
SAMPLES = ("tuning", "validation")
SAMPLE_LABEL = {"tuning": "in sample (tuning)", "validation": "out of sample (validation)"}

_OPERATORS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
              ast.Div: operator.truediv, ast.Pow: operator.pow, ast.USub: operator.neg,
              ast.UAdd: operator.pos}
_FUNCTIONS = {"sin": math.sin, "cos": math.cos, "sqrt": math.sqrt, "min": min, "max": max,
              "abs": abs}
_CONSTANTS = {"pi": math.pi}


def evaluate_expression(text, variables):
    """The value of an arithmetic expression (numbers, the scenario's `let`
    variables, pi, + − * / **, sin, cos, sqrt, min, max, abs)."""
    names = {**_CONSTANTS, **variables}

    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return node.value
        if isinstance(node, ast.Name):
            if node.id not in names:
                raise ValueError(f"unknown name {node.id!r} in {text!r}")
            return names[node.id]
        if isinstance(node, ast.BinOp) and type(node.op) in _OPERATORS:
            return _OPERATORS[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _OPERATORS:
            return _OPERATORS[type(node.op)](ev(node.operand))
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                and node.func.id in _FUNCTIONS and not node.keywords):
            return _FUNCTIONS[node.func.id](*(ev(a) for a in node.args))
        raise ValueError(f"not allowed in an expression: {text!r}")

    return float(ev(ast.parse(text, mode="eval")))


def substitute(value, variables):
    """`value` with every string "=expression" (at any depth) replaced by its
    value."""
    if isinstance(value, str) and value.startswith("="):
        return evaluate_expression(value[1:], variables)
    if isinstance(value, dict):
        return {k: substitute(v, variables) for k, v in value.items()}
    if isinstance(value, list):
        return [substitute(v, variables) for v in value]
    return value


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
    comparisons: list = field(default_factory=list)
    let: dict = field(default_factory=dict)
    sample: str = "tuning"
    path: Path = None
    raw: dict = field(default_factory=dict)

    def variant(self, key):
        """The variant of this name or index."""
        if isinstance(key, int):
            return self.variants[key]
        for v in self.variants:
            if v.get("name", "") == key:
                return v
        raise LookupError(f"{self.name}: no variant {key!r}")

    def sample_of(self, variant, mode=None):
        """"tuning" or "validation": the variant's `sample`, else the
        scenario's; either may be a table mode -> sample (with an optional
        "default"), which needs the mode (without one, the table is returned)."""
        sample = variant.get("sample", self.sample)
        if isinstance(sample, dict) and mode is not None:
            return sample.get(mode, sample.get("default", "validation"))
        return sample

    def resolve(self, variant, mode=None):
        """This scenario for one variant: its `let` variables set, every
        "=expression" computed, and the variant's sample (in the mode)
        recorded."""
        variables = {**self.let, **variant.get("let", {})}
        for k in variables:
            variables[k] = substitute(variables[k], {**self.let, **variant.get("let", {})})
        sub = lambda x: substitute(copy.deepcopy(x), variables)  # noqa: E731
        return replace(self, parameters=sub(self.parameters), inputs=sub(self.inputs),
                       changes=sub(self.changes), triggers=sub(self.triggers),
                       trajectories=sub(self.trajectories), analysis=sub(self.analysis),
                       let=variables, variants=[variant], sample=self.sample_of(variant, mode))


def load_scenario(path):
    path = Path(path)
    with open(path, "rb") as file:
        data = tomllib.load(file)
    for key in ("name", "stop_time"):
        if key not in data:
            raise ValueError(f"{path}: missing '{key}'")
    variants = data.get("variants") or [{"name": ""}]
    sample = data.get("sample", "tuning")
    for v in variants:
        given = v.get("sample", sample)
        for value in (given.values() if isinstance(given, dict) else [given]):
            if value not in SAMPLES:
                raise ValueError(f"{path}: variant {v.get('name')!r}: sample must be one of "
                                 f"{SAMPLES} (or a table mode -> one of them)")
    modes = data.get("modes")
    return Scenario(
        name=data["name"], title=data.get("title", data["name"]),
        description=data.get("description", ""), stop_time=float(data["stop_time"]),
        step=float(data.get("step", 1e-3)),
        modes=list(modes) if modes is not None else list(load_modes(path.parent)),
        parameters=dict(data.get("parameters", {})), inputs=dict(data.get("inputs", {})),
        changes=list(data.get("changes", [])), triggers=list(data.get("triggers", [])),
        trajectories=list(data.get("trajectories", [])), variants=variants,
        analysis=list(data.get("analysis", [])), comparisons=list(data.get("comparisons", [])),
        let=dict(data.get("let", {})), sample=sample, path=path, raw=data)


def load_scenarios(directory=SCENARIO_DIR):
    """All scenarios of the directory (modes.toml, stability.toml excluded),
    sorted by file name."""
    return [load_scenario(p) for p in sorted(Path(directory).glob("*.toml"))
            if p.name not in NOT_SCENARIOS]


def scenario_named(name, directory=SCENARIO_DIR):
    for s in load_scenarios(directory):
        if s.name == name:
            return s
    raise LookupError(f"scenario {name} not found in {directory}")


def load_modes(directory=SCENARIO_DIR):
    """The controller configurations: mode name -> {"controller" (the item of
    the FMU's ControllerMode enumeration; default: the mode's name),
    "parameters", "description", ...}, in file order."""
    with open(Path(directory) / "modes.toml", "rb") as file:
        return tomllib.load(file)


def mode_parameters(fmu, config, mode):
    """The start values that select a mode of modes.toml: its parameters and
    controller.mode = the value of its controller item; None if the FMU's
    ControllerMode has no such item."""
    items = fmu.mode_items()
    item = config.get("controller", mode)
    if item not in items:
        return None
    return {k: v for k, v in {**config.get("parameters", {}), "controller.mode": items[item]}.items()
            if fmu.has(k)}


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


STATUS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]


def set_value(slave, variable, value):
    """Sets one variable of an FMU2Slave by its type (Real, Boolean,
    Integer/Enumeration); a Boolean may be given as "true"/"false"."""
    vr = [variable.valueReference]
    if variable.type == "Real":
        slave.setReal(vr, [float(value)])
    elif variable.type == "Boolean":
        if isinstance(value, str):
            value = value.strip().lower() in ("true", "1")
        slave.setBoolean(vr, [bool(value)])
    else:
        slave.setInteger(vr, [int(value)])


def capturing_callbacks(messages):
    """fmi2 callbacks whose logger appends (instance, status, category,
    message) to `messages` instead of printing (variadic arguments formatted
    by fmpy's native logger proxy). Keep the returned object alive as long as
    the instances that use it."""
    def log(component, instance, status, category, message):
        messages.append((instance.decode("utf-8", "replace"), STATUS[status],
                         category.decode("utf-8", "replace") if category else "",
                         message.decode("utf-8", "replace")))
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(log)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    try:
        from fmpy.logging import addLoggerProxy
        from ctypes import byref
        addLoggerProxy(byref(callbacks))
    except Exception:  # noqa: BLE001 - unformatted messages are still captured
        pass
    return callbacks


class Fmu:
    """The packaged FMU, extracted once; runs scenarios in fresh instances.
    The FMU's log messages (warnings, errors) are kept in `messages`, not
    printed: (instance name, status, category, message)."""

    def __init__(self, path=DEFAULT_FMU):
        self.path = str(path)
        self.md = read_model_description(self.path)
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.unzipped = extract(self.path)
        self.outputs = [v.name for v in self.md.modelVariables
                        if v.causality == "output" and v.type == "Real"]
        self.input_names = [v.name for v in self.md.modelVariables if v.causality == "input"]
        self._count = 0
        self.messages = []
        self.callbacks = capturing_callbacks(self.messages)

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

    def start(self, name):
        """The start value of a variable (float; Booleans as 0/1)."""
        value = self.variables[name].start
        if isinstance(value, str):
            value = {"true": 1.0, "false": 0.0}.get(value.lower(), value)
        return float(value)

    def _set(self, slave, values):
        for name, value in values.items():
            set_value(slave, self.variables[name], value)

    def simulate(self, scenario, parameters=None, inputs=None):
        """One run of the scenario with extra parameters and initial inputs
        (mode and variant). Returns a dict: name -> numpy array, with "time",
        every Real output and every input as applied over the following step;
        plus "_triggers": {index: fire time}. The scenario must be resolved
        (Scenario.resolve) if it uses `let` expressions."""
        md = self.md
        self._count += 1
        instance = f"{scenario.name}_{self._count}"
        first_message = len(self.messages)
        slave = FMU2Slave(guid=md.guid, unzipDirectory=self.unzipped,
                          modelIdentifier=md.coSimulation.modelIdentifier,
                          instanceName=instance)
        all_parameters = {**scenario.parameters, **(parameters or {})}
        # A "parameter" that is an input (shoulder.flexion, an input since
        # issue 12) is an initial input value held over the run: the inputs
        # are set at every step.
        held = {n: v for n, v in all_parameters.items() if n in self.input_names}
        all_parameters = {n: v for n, v in all_parameters.items() if n not in held}
        initial = {**held, **scenario.inputs, **(inputs or {})}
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
            slave.instantiate(callbacks=self.callbacks)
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
        result["_messages"] = [m for m in self.messages[first_message:] if m[0] == instance
                               and m[1] != "OK"]
        return result


@dataclass
class Run:
    scenario: Scenario     # resolved for this variant
    mode: str
    variant: str
    parameters: dict       # every start value set (mode, scenario, variant, overrides)
    inputs: dict
    result: dict
    sample: str = "tuning"
    defaults: dict = field(default_factory=dict)  # the FMU's start values

    def parameter(self, name):
        """The value a parameter had in this run (set, or the FMU's start value)."""
        if name in self.parameters:
            return float(self.parameters[name])
        return float(self.defaults[name])


def run_one(fmu, scenario, mode, variant, modes_config=None, extra_parameters=None):
    """One run of a scenario's variant (name, index or dict) in a mode; None if
    the FMU does not offer the mode."""
    modes_config = modes_config or load_modes()
    base = mode_parameters(fmu, modes_config[mode], mode)
    if base is None:
        return None
    if not isinstance(variant, dict):
        variant = scenario.variant(variant)
    resolved = scenario.resolve(variant, mode)
    p = {**base, **variant.get("parameters", {}), **(extra_parameters or {})}
    p = substitute(p, resolved.let)
    i = substitute(dict(variant.get("inputs", {})), resolved.let)
    result = fmu.simulate(resolved, p, i)
    defaults = {n: fmu.start(n) for n, v in fmu.variables.items()
                if v.causality == "parameter" and v.start is not None}
    return Run(resolved, mode, variant.get("name", ""), {**resolved.parameters, **p}, i, result,
               resolved.sample, defaults)


def runs_of(fmu, scenario, modes_config, modes=None, extra_parameters=None, samples=None):
    """Every (mode, variant) run of a scenario that the FMU supports; modes not
    offered by the FMU's controller.mode are skipped (returned in `skipped`)."""
    runs, skipped = [], []
    for mode in scenario.modes:
        if modes is not None and mode not in modes:
            continue
        if mode_parameters(fmu, modes_config[mode], mode) is None:
            skipped.append(mode)
            continue
        for variant in scenario.variants:
            if samples is not None and scenario.sample_of(variant, mode) not in samples:
                continue
            runs.append(run_one(fmu, scenario, mode, variant, modes_config, extra_parameters))
    return runs, skipped
