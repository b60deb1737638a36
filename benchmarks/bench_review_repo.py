"""Benchmark: whole-process time of `evbook review-repo` on the five templates against a base ref.

Makes a git repository with templates/*.yaml on main, then a branch where the F-150's battery mass is
1000 lb -> 1500 lb, and times three cases: no committed snapshots (only the changed vehicle is computed
twice), a committed snapshot beside every template (each computed once more to check it), and every
template changed (all ten sides computed). Also prints the size of the markdown report and the line of its
first headline output. Prints figures; asserts nothing.

    python benchmarks/bench_review_repo.py [--runs 3]
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "GIT_AUTHOR_NAME": "b", "GIT_AUTHOR_EMAIL": "b@example.org", "GIT_COMMITTER_NAME": "b",
       "GIT_COMMITTER_EMAIL": "b@example.org", "PYTHONPATH": str(ROOT / "src")}
EVBOOK = [sys.executable, "-c", "import sys; from evbook.cli import main; sys.argv[0] = 'evbook'; main()"]


def git(repo, *args):
    subprocess.run(["git", "-C", str(repo), *args], check=True, capture_output=True, env=ENV)


def timed(repo, runs, out_md):
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        done = subprocess.run([*EVBOOK, "review-repo", "--base", "main", "--markdown", str(out_md), "--format",
                               "json"], cwd=repo, capture_output=True, env=ENV)
        times.append(time.perf_counter() - t)
        if done.returncode not in (0, 1):
            raise SystemExit(done.stderr.decode())
    return times


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="evbook-bench-") as tmp:
        repo = Path(tmp) / "repo"
        (repo / "templates").mkdir(parents=True)
        for f in sorted((ROOT / "templates").glob("*.yaml")):
            shutil.copyfile(f, repo / "templates" / f.name)
        git(repo, "init", "-q", "-b", "main")
        git(repo, "add", ".")
        git(repo, "commit", "-q", "-m", "base")
        git(repo, "checkout", "-q", "-b", "change")
        f150 = repo / "templates" / "f150.yaml"
        f150.write_text(f150.read_text().replace("  mass: 1000 lb", "  mass: 1500 lb"))
        md = Path(tmp) / "report.md"
        cases = [("F-150 changed, no snapshots", lambda: None)]

        def snapshots():
            for f in sorted((repo / "templates").glob("*.yaml")):
                subprocess.run([*EVBOOK, "snapshot", str(f)], check=True, capture_output=True, env=ENV)

        def all_changed():
            for f in sorted((repo / "templates").glob("*.yaml")):
                text = f.read_text()
                f.write_text(re.sub(r"(?m)^(\s+voltage:\s*)(\d+)", lambda m: m.group(1) + str(int(m.group(2)) + 1),
                                    text, count=1))
        cases += [("F-150 changed, every template with a snapshot", snapshots),
                  ("every template changed (battery voltage + 1 V), with snapshots", all_changed)]
        print(f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f}")
        for label, prepare in cases:
            prepare()
            times = timed(repo, args.runs, md)
            text = md.read_text()
            first = next((i for i, line in enumerate(text.splitlines(), 1) if line.startswith("| `cruise_")), None)
            print(f"{label}: median {statistics.median(times):.2f} s (min {min(times):.2f}, max {max(times):.2f}; "
                  f"{args.runs} runs); markdown {len(text.encode()):,} bytes, {text.count(chr(10))} lines, "
                  f"first headline output on line {first}")


if __name__ == "__main__":
    main()
