"""Benchmark: whole-process time of `evbook build templates/f150.yaml`.

Goals: <= 1.0 s for the steady-state workbook (issue 2) and <= 1.5 s with the
dynamic sheets (issue 3), on the project's 2-core machine, imports included.
Prints figures; asserts nothing (timings belong in benchmarks, not tests).

    python benchmarks/bench_build.py [--runs 10]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    args = ap.parse_args()
    exe = shutil.which("evbook")
    cmd = [exe] if exe else [sys.executable, "-m", "evbook.cli"]
    import yaml

    with tempfile.TemporaryDirectory() as tmp:
        steady = Path(tmp) / "f150_steady.yaml"
        data = yaml.safe_load((ROOT / "templates" / "f150.yaml").read_text())
        data.pop("motor")
        data["studies"]["sweeps"] = [s for s in data["studies"].get("sweeps", [])
                                     if s["output"] != "zero_to_sixty_time"]     # dynamic studies need the motor
        steady.write_text(yaml.safe_dump(data, sort_keys=False))
        cases = [("templates/f150.yaml (steady state + dynamic sheets)", ROOT / "templates" / "f150.yaml", 1.5),
                 ("the template without its motor (steady state only)", steady, 1.0)]
        print(f"evbook build, whole process (imports included), {args.runs} runs on {os.cpu_count()} cores:")
        for label, src, goal in cases:
            out = Path(tmp) / f"book_{src.stem}.xlsx"
            times = []
            for _ in range(args.runs + 1):
                t0 = time.perf_counter()
                subprocess.run(cmd + ["build", str(src), "-o", str(out), "--force"], check=True,
                               stdout=subprocess.DEVNULL)
                times.append(time.perf_counter() - t0)
            times = times[1:]          # the first run warms the file cache
            print(f"  {label}:\n    median {statistics.median(times):.3f} s   min {min(times):.3f} s   "
                  f"max {max(times):.3f} s   (goal <= {goal} s; workbook {out.stat().st_size / 1024:.0f} KiB)")


if __name__ == "__main__":
    main()
