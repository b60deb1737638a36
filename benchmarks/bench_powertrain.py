"""Benchmark of evbook.powertrain: AWD with datasheet motors (issue 12).

A plain script: it prints figures and asserts nothing about time.

    python benchmarks/bench_powertrain.py [--runs 7]

Goals (issue 12): a single AWD / datasheet-motor 0-60 mph run <= 5 ms; a
10,000-design grid (100 battery masses x 100 gear ratios) with AWD and
datasheet motors <= 2 s on the 2-core machine. Also prints the agreement of
the F-150 (one table motor) with evbook.grid and solve_ivp.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))


def timed(fn, runs):
    out = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def describe(samples, unit=1e-3, name="ms"):
    s = sorted(samples)
    return (f"median {statistics.median(s) / unit:8.2f} {name}   min {s[0] / unit:8.2f}   "
            f"max {s[-1] / unit:8.2f}   ({len(s)} runs)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=7)
    args = ap.parse_args()
    from evbook.physics import powertrain as pt
    from evbook.physics.dynamics import simulate_zero_to_sixty
    from evbook.physics.grid import zero_to_sixty_grid
    from evbook.io.loader import load

    inputs = load(ROOT / "templates" / "f150.yaml")
    si, motor = dict(inputs.si), inputs.motor
    one = pt.Powertrain.single(si["vehicle_driven_axle"], motor)
    t_pt = pt.acceleration_runs(si, one).time
    t_grid = float(zero_to_sixty_grid(si, motor).time_to_60)
    t_ivp = simulate_zero_to_sixty(si, motor, rtol=1e-10, atol=1e-10).time_to_60
    print(f"F-150 0-60 mph: powertrain {t_pt:.10f} s, grid {t_grid:.10f} s, solve_ivp(1e-10) {t_ivp:.10f} s")

    awd = dict(si)
    awd.update(vehicle_mass=1700.0, battery_mass=480.0, vehicle_frontal_area=2.22, vehicle_drag_coefficient=0.23,
               vehicle_lift_coefficient=0.1, vehicle_wheelbase=2.875, vehicle_cg_height=0.46,
               vehicle_drag_height=0.55, vehicle_front_weight_fraction=0.48, vehicle_wheel_radius=0.334,
               drivetrain_gear_ratio=9.0, battery_max_power=330e3, environment_road_friction_coefficient=0.9,
               vehicle_rotating_mass=45.0, drivetrain_gear_efficiency=0.97)
    front = pt.DatasheetMotor(240.0, 150e3, 18000 * math.pi / 30, efficiency=0.92)
    rear = pt.DatasheetMotor(420.0, 220e3, 18000 * math.pi / 30, efficiency=0.94)
    P = pt.Powertrain(front=front, rear=rear)
    run = pt.acceleration_runs(awd, P)
    print(f"AWD datasheet car 0-60 mph {run.time:.6f} s, traction limited {run.traction_limited_share:.1%}")
    print("single AWD run       ", describe(timed(lambda: pt.acceleration_runs(awd, P), 50 * args.runs)))
    print("single 50-70 mph run ", describe(timed(lambda: pt.acceleration_runs(awd, P, 50 * 0.44704,
                                                                              70 * 0.44704), 50 * args.runs)))
    print("single F-150 run     ", describe(timed(lambda: pt.acceleration_runs(si, one), 50 * args.runs)))
    # the run the Dynamic and Trace sheets show (physics.powertrain_run: the time plus the trace every 0.05 s)
    from evbook.physics.powertrain_run import zero_to_sixty
    print("AWD run with trace   ", describe(timed(lambda: zero_to_sixty(awd, P, 0.05), 10 * args.runs)))
    mass = np.linspace(200.0, 900.0, 100)[:, None]
    ratio = np.linspace(6.0, 12.0, 100)[None, :]

    def grid():
        return pt.acceleration_runs(awd, P, battery_mass=mass, drivetrain_gear_ratio=ratio)

    g = grid()
    print(f"10,000-design AWD grid: {np.count_nonzero(g.status == pt.REACHED)} reach 60 mph, "
          f"{np.nanmin(g.time):.3f}-{np.nanmax(g.time):.3f} s")
    print("10,000-design grid   ", describe(timed(grid, args.runs), 1.0, "s"))
    sample = [(i, j) for i in range(0, 100, 23) for j in range(0, 100, 19)]
    worst = max(abs(g.time[i, j] - pt.acceleration_runs(dict(awd, battery_mass=mass[i, 0],
                                                                drivetrain_gear_ratio=ratio[0, j]), P).time)
                for i, j in sample)
    print(f"grid vs single runs at {len(sample)} points: max |dt| {worst:.2e} s")


if __name__ == "__main__":
    main()
