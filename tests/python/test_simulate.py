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


def test_left_arm_is_the_mirror_image_with_fmpy(fmu_path, model_description):
    """arm.side = 2 (left): a lateral hand load mirrored (y negated) and a
    moment mirrored (x, z negated) give the right arm's angles exactly."""
    side = next(v for v in model_description.modelVariables if v.name == "arm.side")
    items = {t.name: {i.name: int(i.value) for i in t.items}
             for t in model_description.typeDefinitions}
    assert items[side.declaredType.name] == {"right": 1, "left": 2}
    start = {"elbow.angle_start": 0.8, "forearm.angle_start": 0.2,
             "elbow.target": 0.8, "forearm.target": 0.2}
    names = ("hand.force.y", "hand.moment.x", "hand.moment.z")

    def loads(force_y, moment_x, moment_z):
        # The loads step on at 0.1 s (start values would be settled into).
        rows = [(0.0, 0.0, 0.0, 0.0), (0.1, 0.0, 0.0, 0.0),
                (0.1, force_y, moment_x, moment_z), (0.5, force_y, moment_x, moment_z)]
        return np.array(rows, dtype=[("time", np.float64)] + [(n, np.float64) for n in names])

    def run(side, signals):
        return simulate_fmu(fmu_path, stop_time=0.5, output_interval=1e-3, input=signals,
                            start_values={**start, "arm.side": side},
                            output=["elbow.angle", "forearm.angle"])

    right = run(1, loads(8.0, 0.1, 0.2))
    left = run(2, loads(-8.0, -0.1, -0.2))
    left_unmirrored = run(2, loads(8.0, 0.1, 0.2))
    for name in ("elbow.angle", "forearm.angle"):
        assert np.array_equal(right[name], left[name]), name
    # The loads moved the arm, and the mirror is not a no-op.
    assert abs(right["forearm.angle"][-1] - 0.2) > 1e-3
    assert abs(left_unmirrored["forearm.angle"][-1] - right["forearm.angle"][-1]) > 1e-3


def test_net_muscle_moment_carries_the_payload_at_rest(make_instance):
    """elbow.muscle_moment at rest after initialization: 1 kg more at the
    hand needs m·g·d·sin θ more flexing moment (upper arm hanging, d the
    hand's distance from the elbow, |hand.position|); pronation needs none."""
    theta, g = 1.2, 9.80665
    moments = []
    for payload in (0.0, 1.0):
        fmu = make_instance(f"payload{payload}")
        fmu.start(parameters={"elbow.angle_start": theta, "hand.payload_mass": payload},
                  inputs={"elbow.target": theta})
        elbow, forearm, x, y, z = fmu.get(["elbow.muscle_moment", "forearm.muscle_moment",
                                           "hand.position.x", "hand.position.y",
                                           "hand.position.z"])
        moments.append((elbow, forearm, np.sqrt(x * x + y * y + z * z)))
    (m0, f0, d), (m1, f1, _) = moments
    assert m0 > 0.5, "the forearm's own weight needs a flexing moment"
    assert abs((m1 - m0) - 1.0 * g * d * np.sin(theta)) < 1e-3 * (m1 - m0)
    assert abs(f1 - f0) < 1e-3


def test_the_upper_arm_moves_as_an_input(fmu_path, model_description):
    """shoulder.flexion is a continuous input with its rate and
    acceleration: the upper arm raised 0 → 0.75 rad in 1 s while the elbow
    holds 1.4 rad. The hand turns with the upper arm (its direction is the
    forearm's absolute flexion, shoulder + elbow), the elbow holds within
    0.1 rad, and a raised start value is a settled start."""
    variables = {v.name: v for v in model_description.modelVariables}
    for name in ("shoulder.flexion", "shoulder.flexion_velocity",
                 "shoulder.flexion_acceleration"):
        assert variables[name].causality == "input", name
        assert variables[name].variability == "continuous", name
    a, half = 3.0, 0.5
    times = np.linspace(0.0, 1.5, 1501)
    rows = []
    for t in times:
        if t < half:
            q, w, dw = 0.5 * a * t * t, a * t, a
        else:
            s = min(t - half, half)
            q = 0.5 * a * half * half + a * half * s - 0.5 * a * s * s
            w, dw = a * (half - s), (-a if t < 2 * half else 0.0)
        rows.append((t, q, w, dw))
    names = ("shoulder.flexion", "shoulder.flexion_velocity", "shoulder.flexion_acceleration")
    signals = np.array(rows, dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    start = {"elbow.angle_start": 1.4, "elbow.target": 1.4}
    result = simulate_fmu(fmu_path, stop_time=1.5, output_interval=1e-3, input=signals,
                          start_values=start,
                          output=["elbow.angle", "hand.position.x", "hand.position.z"])
    # Mid-raise (0.25 s: q = 3/32 rad) and at the end (0.75 rad).
    for index, shoulder in ((250, 0.5 * a * 0.25 ** 2), (-1, 0.75)):
        total = result["elbow.angle"][index] + shoulder
        direction = np.arctan2(result["hand.position.x"][index],
                               -result["hand.position.z"][index])
        assert abs(direction - total) < 1e-9, (index, direction, total)
    deviation = np.max(np.abs(result["elbow.angle"] - 1.4))
    assert 1e-3 < deviation < 0.1, deviation

    raised = simulate_fmu(fmu_path, stop_time=0.5, output_interval=1e-3,
                          start_values={**start, "shoulder.flexion": 0.75},
                          output=["elbow.angle"])
    assert np.max(np.abs(raised["elbow.angle"] - 1.4)) <= 1e-4
