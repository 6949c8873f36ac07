"""Writes the vehicle pulses of data/pulses/ from their documented parameters
(data/pulses/README.md): `python3 tools/make_pulses.py`. Deceleration in
m/s², positive when the vehicle slows down."""

import math
from pathlib import Path

OUT = Path(__file__).resolve().parent.parent / "data" / "pulses"


def write(name, step, stop, deceleration):
    lines = ["time_s,deceleration_m_s2"]
    count = round(stop / step)
    for k in range(count + 1):
        t = k * step
        lines.append(f"{t:.3f},{deceleration(t):.4f}")
    (OUT / name).write_text("\n".join(lines) + "\n")


def emergency_braking(t):
    # 1 g (9.81 m/s²) reached in 0.15 s, then held: scenario 6's pulse.
    return 9.81 * min(t / 0.15, 1.0)


DELTA_V = 15.0 / 3.6  # m/s: RCAR low-speed structural test, 15 km/h
DURATION = 0.1  # s: assumed half-sine duration


def low_speed_crash(t):
    peak = DELTA_V * math.pi / (2.0 * DURATION)
    return peak * math.sin(math.pi * t / DURATION) if t <= DURATION else 0.0


if __name__ == "__main__":
    write("emergency_braking.csv", 0.005, 2.0, emergency_braking)
    write("low_speed_crash.csv", 0.001, 0.3, low_speed_crash)
