"""A thin wrapper of fmpy's FMU2Slave for the tests: names instead of value
references, and the usual instantiate-initialize-step sequence."""

from fmpy.fmi2 import FMU2Slave


class Instance:
    def __init__(self, model_description, unzipped, name="test", guid=None):
        self.md = model_description
        self.refs = {v.name: v.valueReference for v in model_description.modelVariables}
        self.types = {v.name: v.type for v in model_description.modelVariables}
        self.slave = FMU2Slave(guid=guid or model_description.guid, unzipDirectory=unzipped,
                               modelIdentifier=model_description.coSimulation.modelIdentifier,
                               instanceName=name)
        self.instantiated = False
        self.freed = False

    def instantiate(self):
        self.slave.instantiate()
        self.instantiated = True

    def start(self, parameters=None, inputs=None, start_time=0.0, stop_time=None):
        """Instantiate (if needed), set values, initialize."""
        if not self.instantiated:
            self.instantiate()
        self.slave.setupExperiment(startTime=start_time, stopTime=stop_time)
        self.set({**(parameters or {}), **(inputs or {})})
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()

    def set(self, values):
        for name, value in values.items():
            kind = self.types[name]
            if kind == "Real":
                self.slave.setReal([self.refs[name]], [value])
            elif kind == "Boolean":
                self.slave.setBoolean([self.refs[name]], [value])
            else:
                self.slave.setInteger([self.refs[name]], [value])

    def get(self, names):
        return self.slave.getReal([self.refs[n] for n in names])

    def run(self, steps, time, names, inputs=None):
        """Steps by the given sizes from `time`; returns (end time, rows of `names`
        after every step). `inputs(t)` may give inputs to set before each step."""
        rows = []
        for h in steps:
            if inputs is not None:
                self.set(inputs(time))
            self.slave.doStep(currentCommunicationPoint=time, communicationStepSize=h)
            time += h
            rows.append(self.get(names))
        return time, rows

    def free(self):
        if self.freed:
            return
        self.freed = True
        if self.instantiated:
            self.slave.freeInstance()
        else:
            self.slave.freeLibrary()
