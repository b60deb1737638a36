"""Benchmark of the dynamic 0-60 mph model (evbook.physics.dynamics).

A plain script: it prints figures and asserts nothing about time.

    python benchmarks/bench_dynamics.py [--runs 300] [--sweep-points 50]

Goals: one F-150 simulation in-process <= 5 ms (median of many runs); the
Fig. 9 sweep over >= 50 battery masses <= 0.25 s.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def timed(fn, runs):
    out = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def describe(samples, unit=1e-3, name="ms"):
    s = sorted(samples)
    med = statistics.median(s)
    return (f"median {med / unit:7.3f} {name}   p10 {s[len(s) // 10] / unit:7.3f}   "
            f"p90 {s[(9 * len(s)) // 10] / unit:7.3f}   ({len(s)} runs)")


def single_call_variant(si, motor, rtol, atol):
    """For comparison only: one solve_ivp over the whole run, kinks not located."""
    from scipy.integrate import solve_ivp

    from evbook.physics import dynamics

    model = dynamics._ScalarModel(dynamics._Vehicle.from_si(si, motor))

    def rhs(t, y):
        return (y[1], model.accel(y[1]))

    def reach(t, y):
        return y[1] - dynamics.SIXTY_MPH

    reach.terminal = True
    sol = solve_ivp(rhs, (0.0, 120.0), [0.0, 0.0], rtol=rtol, atol=atol, events=reach, dense_output=True)
    return float(sol.t_events[0][0])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=300, help="runs of the single simulation")
    parser.add_argument("--sweep-points", type=int, default=50, help="battery masses in the sweep")
    parser.add_argument("--sweep-runs", type=int, default=15, help="repetitions of the sweep")
    args = parser.parse_args(argv)

    from evbook.physics import dynamics
    from evbook.io.loader import load

    inputs = load(ROOT / "templates" / "f150.yaml")
    si, motor = inputs.si, inputs.motor

    # Import cost in a fresh interpreter (python -X importtime, cumulative microseconds).
    log = subprocess.run([sys.executable, "-X", "importtime", "-c", "import evbook.physics.dynamics"],
                         capture_output=True, text=True, check=True).stderr
    cumulative = {}
    for line in log.splitlines():
        parts = line.split("|")
        if len(parts) == 3 and parts[1].strip().isdigit():
            cumulative[parts[2].strip()] = int(parts[1])
    heavy = [name for name in ("scipy", "pandas") if name in cumulative]
    print(f"import evbook.physics.dynamics: {cumulative.get('evbook.physics.dynamics', 0) / 1e3:.1f} ms cumulative, of which "
          f"numpy {cumulative.get('numpy', 0) / 1e3:.1f} ms; scipy/pandas imported: {heavy or 'no'}")

    t0 = time.perf_counter()
    result = dynamics.simulate_zero_to_sixty(si, motor)            # first call imports scipy.integrate
    print(f"first simulation (no scipy import):       {(time.perf_counter() - t0) * 1e3:6.1f} ms")

    print("\nF-150 template (rear drive, 140 kW battery, template motor):")
    print(f"  0-60 mph time           {result.time_to_60:.4f} s")
    print(f"  distance                {result.distance:.2f} m")
    print(f"  share traction limited  {result.traction_limited_share:.3f}")
    print(f"  peak motor torque       {result.peak_motor_torque:.1f} N*m")
    print(f"  peak motor power        {result.peak_motor_power / 1e3:.2f} kW")
    print(f"  peak battery power      {result.peak_battery_power / 1e3:.2f} kW")
    print(f"  peak battery current    {result.peak_battery_current:.1f} A")
    front = dynamics.simulate_zero_to_sixty(dict(si, vehicle_driven_axle="front"), motor)
    print(f"  (front drive: {front.time_to_60:.4f} s, share traction limited "
          f"{front.traction_limited_share:.3f})")

    vehicle = dynamics._Vehicle.from_si(si, motor)
    model = dynamics._ScalarModel(vehicle)
    grid = np.linspace(0.0, dynamics.SIXTY_MPH, dynamics._GRID_POINTS)
    segments = dynamics._segments(vehicle, model, dynamics.SIXTY_MPH, grid,
                                  vehicle.state(grid)["traction_limited"])
    print(f"  smooth segments (one Dormand-Prince 5(4) run each): {len(segments)}")

    print("\nOne F-150 simulation, in-process (goal <= 5 ms):")
    print("  simulate_zero_to_sixty  " + describe(timed(lambda: dynamics.simulate_zero_to_sixty(si, motor),
                                                         args.runs)))
    print("  ... front drive         " + describe(timed(
        lambda: dynamics.simulate_zero_to_sixty(dict(si, vehicle_driven_axle="front"), motor), args.runs)))
    print("  result.trace(0.05)      " + describe(timed(lambda: result.trace(0.05), args.runs)))
    print("  result.to_pandas()      " + describe(timed(lambda: result.to_pandas(), max(args.runs // 3, 10))))

    masses = np.linspace(200.0, 2000.0, args.sweep_points) * 0.45359237        # 200-2000 lb [kg]
    times = dynamics.zero_to_sixty_vs_battery_mass(si, motor, masses)
    print(f"\nFig. 9 sweep, {args.sweep_points} battery masses {masses[0]:.0f}-{masses[-1]:.0f} kg "
          f"(goal <= 0.25 s):")
    print("  zero_to_sixty_vs_battery_mass  " + describe(
        timed(lambda: dynamics.zero_to_sixty_vs_battery_mass(si, motor, masses), args.sweep_runs),
        unit=1.0, name="s"))
    print(f"  0-60 time from {np.nanmin(times):.3f} s to {np.nanmax(times):.3f} s")

    # Accuracy against a tight-tolerance run, and the single-call alternative.
    reference = dynamics.simulate_zero_to_sixty(si, motor, rtol=1e-11, atol=1e-11).time_to_60
    print("\nAccuracy and cost vs tolerance (error vs the segmented run at rtol = atol = 1e-11):")
    print("  tol      segmented (default method)          single solve_ivp, kinks not located")
    for tol in (1e-5, 1e-6, 1e-7, 1e-8):
        seg = dynamics.simulate_zero_to_sixty(si, motor, rtol=tol, atol=tol).time_to_60
        seg_t = statistics.median(timed(lambda: dynamics.simulate_zero_to_sixty(si, motor, rtol=tol, atol=tol),
                                        60))
        one = single_call_variant(si, motor, tol, tol)
        one_t = statistics.median(timed(lambda: single_call_variant(si, motor, tol, tol), 60))
        print(f"  {tol:.0e}   error {seg - reference:+.1e} s  {seg_t * 1e3:5.2f} ms      "
              f"error {one - reference:+.1e} s  {one_t * 1e3:5.2f} ms")


if __name__ == "__main__":
    main()
