"""Benchmark: whole-process time of `evbook build templates/f150.yaml`.

Goal (issue 2): <= 1.0 s on the project's 2-core machine, imports included.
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
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "f150.xlsx"
        times = []
        for _ in range(args.runs + 1):
            t0 = time.perf_counter()
            subprocess.run(cmd + ["build", str(ROOT / "templates" / "f150.yaml"), "-o", str(out)],
                           check=True, stdout=subprocess.DEVNULL)
            times.append(time.perf_counter() - t0)
        times = times[1:]          # the first run warms the file cache
        size = out.stat().st_size
    print(f"evbook build templates/f150.yaml, whole process, {args.runs} runs on {os.cpu_count()} cores:")
    print(f"  median {statistics.median(times):.3f} s   min {min(times):.3f} s   max {max(times):.3f} s"
          f"   (goal <= 1.0 s; workbook {size / 1024:.0f} KiB)")


if __name__ == "__main__":
    main()
