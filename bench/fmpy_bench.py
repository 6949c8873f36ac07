"""fmpy simulate_fmu cost of ActiveArm beside a trivial FMU (issue 6, benchmark 3),
in the physiological default configuration and in the paper configuration
(controller.mode = 1, activation_dynamics.enabled = false, neural_delay = 0,
set as start values; issue 10).

Both run the fast flexion closed loop inside fmpy's own simulate_fmu loop
(target 0.2 -> 1.8 rad at t = 0.1 s, back to 0.2 rad once elbow.angle is
within 0.05 rad of 1.8 rad, decided in the step_finished callback), recording
every output at every communication step (simulate_fmu's default). The
trivial FMU, built here from bench/trivial/trivial.c against fmpy's FMI 2.0
headers, declares exactly ActiveArm's variables and does nothing in
fmi2DoStep: its cost is the Python harness's own floor.

Usage: python bench/fmpy_bench.py target/fmu/ActiveArm.fmu
"""

import os
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

import fmpy
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parent.parent
QUICK = os.environ.get("BENCH_QUICK") == "1"  # a smoke run: 1 repeat of 2 s
REPEATS = 1 if QUICK else 5
DURATION = 2.0 if QUICK else 10.0  # s simulated per run
# (name, start values): the FMU's defaults, and the paper configuration.
CONFIGURATIONS = [
    ("default", {}),
    ("paper", {"controller.mode": 1, "activation_dynamics.enabled": False, "neural_delay": 0.0}),
]


def build_trivial_fmu(activearm_fmu, directory):
    """The trivial FMU with ActiveArm's model description, renamed."""
    md = read_model_description(activearm_fmu)
    refs = {v.name: v.valueReference for v in md.modelVariables}
    with zipfile.ZipFile(activearm_fmu) as z:
        xml = z.read("modelDescription.xml").decode()
    xml = xml.replace(f'modelIdentifier="{md.coSimulation.modelIdentifier}"',
                      'modelIdentifier="Trivial"')
    xml = xml.replace(md.guid, "{00000000-0000-0000-0000-000000000000}")
    binary = directory / "binaries" / "linux64" / "Trivial.so"
    binary.parent.mkdir(parents=True)
    headers = Path(fmpy.__file__).parent / "c-code"
    subprocess.run(["gcc", "-O2", "-shared", "-fPIC", "-Wall", f"-I{headers}",
                    f"-DVR_TARGET={refs['elbow.target']}", f"-DVR_ANGLE={refs['elbow.angle']}",
                    "-o", str(binary), str(ROOT / "bench" / "trivial" / "trivial.c")],
                   check=True)
    (directory / "modelDescription.xml").write_text(xml)
    fmu = directory.parent / "Trivial.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.write(directory / "modelDescription.xml", "modelDescription.xml")
        z.write(binary, "binaries/linux64/Trivial.so")
    return fmu


def run(fmu_path, step, start_values):
    """Wall seconds of one simulate_fmu call over DURATION at `step`, and the steps."""
    md = read_model_description(fmu_path)
    refs = {v.name: v.valueReference for v in md.modelVariables}
    target_vr, angle_vr = [refs["elbow.target"]], [refs["elbow.angle"]]
    unzipped = extract(fmu_path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
    fmu.instantiate()
    scenario = {"returned": False}

    def step_finished(t, recorder):
        angle = fmu.getReal(angle_vr)[0]
        target = 0.2
        if t >= 0.1 - 1e-12 and not scenario["returned"]:
            target = 1.8
            if abs(angle - 1.8) <= 0.05:
                target, scenario["returned"] = 0.2, True
        fmu.setReal(target_vr, [target])
        return True

    try:
        start, cpu = time.perf_counter(), time.process_time()
        result = simulate_fmu(unzipped, model_description=md, fmu_instance=fmu, start_time=0.0,
                              stop_time=DURATION, output_interval=step,
                              start_values=start_values, step_finished=step_finished)
        wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    finally:
        fmu.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)
    return wall, cpu, len(result) - 1, scenario["returned"]


def best(fmu_path, step, start_values):
    """Best wall and best CPU time (s) over the repeats, steps, whether the flexion returned."""
    runs = [run(fmu_path, step, start_values) for _ in range(REPEATS)]
    return min(r[0] for r in runs), min(r[1] for r in runs), runs[0][2], runs[0][3]


def main():
    activearm = Path(sys.argv[1]).resolve()
    print(f"== fmpy {fmpy.__version__} simulate_fmu, fast flexion closed loop in step_finished, "
          f"{DURATION:.0f} s, all outputs recorded, best of {REPEATS}")
    with tempfile.TemporaryDirectory() as tmp:
        trivial = build_trivial_fmu(activearm, Path(tmp) / "trivial")
        for (name, start_values), step in [(c, s) for c in CONFIGURATIONS for s in (1e-3, 1e-2)]:
            arm_wall, arm_cpu, steps, returned = best(activearm, step, start_values)
            floor_wall, floor_cpu, floor_steps, _ = best(trivial, step, start_values)
            assert steps == floor_steps, (steps, floor_steps)
            assert step > 5e-3 or returned, "ActiveArm did not reach 1.8 rad"
            print(f"  {name} configuration, communication step {step * 1e3:g} ms ({steps} steps):")
            print(f"    ActiveArm   {arm_wall / steps * 1e6:7.1f} us per step wall "
                  f"({DURATION / arm_wall:6.1f} simulated s per wall s), "
                  f"{arm_cpu / steps * 1e6:7.1f} us CPU")
            print(f"    trivial FMU {floor_wall / steps * 1e6:7.1f} us per step wall, "
                  f"{floor_cpu / steps * 1e6:7.1f} us CPU")
            print(f"    ratio ActiveArm / trivial: {arm_wall / floor_wall:.2f} wall, "
                  f"{arm_cpu / floor_cpu:.2f} CPU"
                  + ("  (target <= 1.5)" if step == 1e-3 else ""))


if __name__ == "__main__":
    main()
