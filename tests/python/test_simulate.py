"""fmpy.simulate_fmu: the default experiment and an elbow target step."""

import numpy as np
from fmpy import simulate_fmu


def test_default_experiment_runs(fmu_path, model_description):
    result = simulate_fmu(fmu_path, output=["elbow.angle", "forearm.angle"])
    experiment = model_description.defaultExperiment
    assert np.isclose(result["time"][0], float(experiment.startTime))
    assert np.isclose(result["time"][-1], float(experiment.stopTime))
    assert np.all(np.isfinite(result["elbow.angle"]))
    # At the default inputs the arm holds its start posture.
    assert np.max(np.abs(result["elbow.angle"] - 0.2)) < 0.05


def test_elbow_target_step_moves_the_arm_toward_it(fmu_path):
    signals = np.array([(0.0, 0.2), (0.1, 0.2), (0.1, 1.2), (1.5, 1.2)],
                       dtype=[("time", np.float64), ("elbow.target", np.float64)])
    result = simulate_fmu(fmu_path, input=signals, stop_time=1.5, output_interval=1e-3,
                          output=["elbow.angle", "elbow.target"])
    time, angle = result["time"], result["elbow.angle"]
    assert np.all(np.abs(angle[time < 0.1] - 0.2) < 0.01), "the arm moved before the step"
    assert angle.max() > 0.2 + 0.8 * (1.2 - 0.2), "the arm did not approach the target"
    assert abs(angle[-1] - 1.2) < 0.1, f"final angle {angle[-1]} not near the target"
