"""Communication steps: variable sizes, reset, and parallel instances."""

import threading

import numpy as np

NAMES = ["elbow.angle", "forearm.angle"]


def target(time):
    return {"elbow.target": 1.6 if time >= 0.1 - 1e-9 else 0.2, "forearm.target": -0.3}


def fixed_run(fmu, steps=600, h=1e-3):
    fmu.start()
    return fmu.run([h] * steps, 0.0, NAMES, target)[1]


def test_mixed_step_sizes_match_fixed_steps_at_common_times(make_instance):
    reference = np.array(fixed_run(make_instance("fixed")))
    mixed = make_instance("mixed")
    mixed.start()
    # The input switches at 0.1 s: a communication point in both runs.
    pattern = [1e-3] * 10 + [1e-2] * 2 + [1e-3] * 40 + [1e-2] * 3  # 0.1 s
    time, rows, compared = 0.0, [], 0
    for _ in range(6):
        for h in pattern:
            time, values = mixed.run([h], time, NAMES, target)
            k = int(round(time / 1e-3)) - 1
            assert abs(time - (k + 1) * 1e-3) < 1e-12
            assert np.max(np.abs(np.array(values[0]) - reference[k])) < 1e-6, f"t = {time}"
            compared += 1
    assert compared == 6 * len(pattern)
    assert reference[-1][0] > 1.0, "the arm should have moved"


def test_reset_and_rerun_is_identical(make_instance):
    fmu = make_instance()
    first = fixed_run(fmu, steps=300)
    fmu.slave.reset()
    second = fixed_run(fmu, steps=300)
    assert np.array_equal(first, second)


def test_two_instances_in_two_threads_agree(make_instance):
    instances = [make_instance(f"thread{k}") for k in range(2)]
    results = [None, None]
    errors = []

    def work(k):
        try:
            results[k] = fixed_run(instances[k], steps=400)
        except Exception as error:  # reported below
            errors.append(error)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert np.array_equal(results[0], results[1])
