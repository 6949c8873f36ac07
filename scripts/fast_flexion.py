"""The paper's fast elbow flexion and back, closed loop through the FMU.

The specified elbow angle jumps from 0.2 rad to 1.8 rad at t = 0.1 s and
back to 0.2 rad as soon as the elbow comes within 0.05 rad of 1.8 rad. The
switch depends on the output, so the FMU is stepped by hand (1 ms steps).
Writes results/fast_flexion.csv and results/fast_flexion.png and prints the
movement time and peak activations.
"""

import argparse
import csv
import shutil
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parent.parent
START_ANGLE = 0.2
FLEXED_ANGLE = 1.8
JUMP_TIME = 0.1
TOLERANCE = 0.05
STOP_TIME = 1.5
STEP = 1e-3


def simulate(fmu_path):
    """Runs the scenario; returns a dict of name -> numpy array."""
    md = read_model_description(fmu_path)
    refs = {v.name: v.valueReference for v in md.modelVariables}
    muscles = [v.name.split(".", 1)[1] for v in md.modelVariables if v.name.startswith("activation.")]
    recorded = ["elbow.angle", "forearm.angle"]
    recorded += [f"activation.{m}" for m in muscles] + [f"force.{m}" for m in muscles]
    unzipped = extract(fmu_path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="fast_flexion")
    rows = {name: [] for name in ["time", "elbow.target"] + recorded}
    try:
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0, stopTime=STOP_TIME)
        fmu.setReal([refs["elbow.angle_start"], refs["elbow.target"]], [START_ANGLE, START_ANGLE])
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        target, returned = START_ANGLE, False
        steps = int(round(STOP_TIME / STEP))
        for k in range(steps + 1):
            time = k * STEP
            values = fmu.getReal([refs[n] for n in recorded])
            angle = values[0]
            if time >= JUMP_TIME - 1e-12 and not returned:
                target = FLEXED_ANGLE
                if abs(angle - FLEXED_ANGLE) <= TOLERANCE:
                    target, returned = START_ANGLE, True
            rows["time"].append(time)
            rows["elbow.target"].append(target)
            for name, value in zip(recorded, values):
                rows[name].append(value)
            if k == steps:
                break
            fmu.setReal([refs["elbow.target"]], [target])
            fmu.doStep(currentCommunicationPoint=time, communicationStepSize=STEP)
        fmu.terminate()
    finally:
        fmu.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)
    return {name: np.array(values) for name, values in rows.items()}


def movement_time(result):
    """(onset, peak time, end) of the flexion and back, None where not reached."""
    time, angle = result["time"], result["elbow.angle"]
    away = np.flatnonzero(np.abs(angle - START_ANGLE) > TOLERANCE)
    if away.size == 0:
        return None, None, None
    onset = time[away[0]]
    peak = int(np.argmax(angle))
    back = np.flatnonzero(np.abs(angle[peak:] - START_ANGLE) <= TOLERANCE)
    end = time[peak + back[0]] if back.size else None
    return onset, time[peak], end


def muscles(result):
    return [name.split(".", 1)[1] for name in result if name.startswith("activation.")]


def write_csv(result, path):
    names = list(result)
    with open(path, "w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(names)
        for row in zip(*(result[n] for n in names)):
            writer.writerow([f"{x:.9g}" for x in row])


def write_plot(result, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 7))
    time = result["time"]
    top.plot(time, np.degrees(result["elbow.target"]), "k--", label="specified angle")
    top.plot(time, np.degrees(result["elbow.angle"]), label="elbow angle")
    top.plot(time, np.degrees(result["forearm.angle"]), label="pronation angle")
    top.set_ylabel("angle (deg)")
    top.legend()
    top.grid(True)
    for m in muscles(result):
        bottom.plot(time, result[f"activation.{m}"], label=m)
    bottom.set_xlabel("time (s)")
    bottom.set_ylabel("activation (1)")
    bottom.legend(ncol=3, fontsize="small")
    bottom.grid(True)
    fig.suptitle("ActiveArm: fast elbow flexion and back")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", default=ROOT / "target" / "fmu" / "ActiveArm.fmu", type=Path)
    parser.add_argument("--output-dir", default=ROOT / "results", type=Path)
    args = parser.parse_args()
    if not args.fmu.is_file():
        raise SystemExit(f"{args.fmu} not found: run `cargo run --release -p package` first")
    result = simulate(str(args.fmu))
    args.output_dir.mkdir(parents=True, exist_ok=True)
    write_csv(result, args.output_dir / "fast_flexion.csv")
    write_plot(result, args.output_dir / "fast_flexion.png")
    onset, peak, end = movement_time(result)
    print(f"wrote {args.output_dir / 'fast_flexion.csv'} and fast_flexion.png")
    print(f"peak elbow angle: {result['elbow.angle'].max():.3f} rad at t = {peak} s")
    if onset is None or end is None:
        print(f"movement not completed (onset {onset}, end {end})")
    else:
        print(f"movement time: {end - onset:.3f} s (onset {onset:.3f} s, end {end:.3f} s)")
    for m in muscles(result):
        print(f"peak activation {m:9s} {result[f'activation.{m}'].max():.3f}")


if __name__ == "__main__":
    main()
