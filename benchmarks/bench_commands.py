"""Benchmark: where the time of the everyday commands goes, in figures that compare across machines.

For ``evbook build``, ``check``, ``snapshot``, ``review`` and ``review-repo`` on the F-150 (and the first five
templates by name for review-repo) it prints

- the whole process, median of ``--runs`` after one warm-up, and its ratio to a bare ``python -c pass`` and to
  importing the dependencies alone (numpy, scipy, pandas, openpyxl, xlsxwriter, pint, PyYAML, click), so a
  figure read on another machine compares by its ratio;
- the same commands with the optional cache on (``EVBOOK_CACHE``; its entries made by the warm-up run), the
  figures of a second run of a command on unchanged inputs;
- the import of each command's module, as a new process;
- in one process, under cProfile, the phases of a build, a check and a snapshot: load, each model of the
  pipeline (the functions ``compute_models`` calls, by module), render, each sheet (the functions the writer
  calls, by sheet module), writing the file; for check also reading the workbook and evaluating its formulas;
  for snapshot the vehicle's load, models, render (cells only), the rendered book read as its file, the
  formulas recomputed.
  cProfile slows Python code by a factor that varies by phase: the phases are shares of a profiled run,
  printed with the unprofiled wall time of the same call.

Prints figures; asserts nothing (timings belong in benchmarks, not tests). The suite's whole run executes it
once with ``--runs 1 --quick`` (tests/test_benchmarks.py) so that it keeps working.

    python benchmarks/bench_commands.py [--runs 4] [--quick]
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEPENDENCIES = "numpy, scipy, pandas, openpyxl, xlsxwriter, pint, yaml, click"
EVBOOK = [sys.executable, "-m", "evbook"]
ENV = {**os.environ, "GIT_AUTHOR_NAME": "b", "GIT_AUTHOR_EMAIL": "b@example.org", "GIT_COMMITTER_NAME": "b",
       "GIT_COMMITTER_EMAIL": "b@example.org", "EVBOOK_CACHE": "0"}     # the cache off, except where named


def wall(cmd: list, runs: int, cwd=None, warm_up: bool = True, env=None) -> float:
    """Median wall-clock seconds of ``cmd`` as a new process, after one warm-up run (unless ``warm_up`` is
    False: the suite's smoke run); ``env`` the environment (default :data:`ENV`)."""
    env = env or ENV
    if warm_up:
        subprocess.run(cmd, capture_output=True, cwd=cwd, env=env)
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        r = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, env=env)
        times.append(time.perf_counter() - t)
        if r.returncode not in (0, 1):
            raise SystemExit(f"{' '.join(map(str, cmd))}: exit {r.returncode}: {r.stderr.strip()[-300:]}")
    return statistics.median(times)


def row(label: str, seconds: float, bare: float, deps: float) -> None:
    print(f"  {label:<46} {seconds:7.3f} s   {seconds / bare:6.1f}x bare   {seconds / deps:5.2f}x dependencies")


def _module(code) -> str:
    """evbook's module of a profiled function (``workbook.sheets.cycles``), or '' outside evbook."""
    path = Path(code[0])
    parts = path.with_suffix("").parts
    if "evbook" not in parts:
        return ""
    return ".".join(parts[len(parts) - parts[::-1].index("evbook"):])


def edges_out_of(stats: pstats.Stats, caller_module: str, caller_name: str | None = None) -> dict:
    """Cumulative seconds of the calls made by the functions of ``caller_module`` (or by one function of it),
    summed by the callee's module: what each called part cost, nested calls included."""
    out = defaultdict(float)
    for callee, (_cc, _nc, _tt, _ct, callers) in stats.stats.items():
        for caller, edge in callers.items():
            if _module(caller) == caller_module and (caller_name is None or caller[2] == caller_name):
                mod = _module(callee)
                if mod and mod != caller_module:
                    out[mod] += edge[3]
    return dict(out)


def cumulative(stats: pstats.Stats, module: str, name: str) -> float:
    return sum(v[3] for k, v in stats.stats.items() if _module(k) == module and k[2] == name)


def profile_build(template: Path, out: Path) -> None:
    from evbook.workbook.build import build_workbook

    t = time.perf_counter()
    build_workbook(template, out, force=True)
    plain = time.perf_counter() - t
    prof = cProfile.Profile()
    prof.runcall(build_workbook, template, out, force=True)
    st = pstats.Stats(prof)
    total = cumulative(st, "workbook.build", "build_workbook")
    print(f"\n  build of {template.name} in one process: {plain:.3f} s unprofiled, {total:.3f} s profiled; "
          f"shares of the profiled run:")
    load_s = cumulative(st, "io.loader", "load")
    models = cumulative(st, "model.pipeline", "compute_models")
    render = sum(v[3] for k, v in st.stats.items() if _module(k) == "workbook.writer" and k[2] == "render")
    print(f"    load (YAML -> inputs)                      {load_s / total * 100:5.1f} %")
    print(f"    models (compute_models)                    {models / total * 100:5.1f} %")
    for mod, s in sorted(edges_out_of(st, "model.pipeline", "compute_models").items(), key=lambda x: -x[1]):
        if s / total >= 0.005:
            print(f"      {mod:<40} {s / total * 100:5.1f} %")
    print(f"    render (the sheets, then the package)      {render / total * 100:5.1f} %")
    for mod, s in sorted(edges_out_of(st, "workbook.writer").items(), key=lambda x: -x[1]):
        if s / total >= 0.005:
            print(f"      {mod:<40} {s / total * 100:5.1f} %")
    xlsx = sum(v[3] for k, v in st.stats.items() if "xlsxwriter" in k[0] and k[2] == "close"
               and k[0].endswith("workbook.py"))
    print(f"      of which xlsxwriter packages the file    {xlsx / total * 100:5.1f} %")


def profile_check(book: Path) -> None:
    from evbook.verify.check import check_workbook

    t = time.perf_counter()
    check_workbook(book)
    plain = time.perf_counter() - t
    prof = cProfile.Profile()
    prof.runcall(check_workbook, book)
    st = pstats.Stats(prof)
    total = cumulative(st, "verify.check", "check_workbook")
    print(f"\n  check of {book.name} in one process: {plain:.3f} s unprofiled, {total:.3f} s profiled; "
          f"shares of the profiled run, by the module each call of verify.check went to:")
    for mod, s in sorted(edges_out_of(st, "verify.check").items(), key=lambda x: -x[1]):
        if s / total >= 0.01:
            print(f"      {mod:<40} {s / total * 100:5.1f} %")


def profile_snapshot(template: Path) -> None:
    from evbook.verify.values import snapshot_text, values_of

    def snapshot():
        return snapshot_text(values_of(template))

    t = time.perf_counter()
    snapshot()
    plain = time.perf_counter() - t
    prof = cProfile.Profile()
    prof.runcall(snapshot)
    st = pstats.Stats(prof)
    total = cumulative(st, "verify.values", "values_of")
    print(f"\n  snapshot of {template.name} in one process: {plain:.3f} s unprofiled, {total:.3f} s profiled; "
          f"shares of the profiled run:")
    for label, module, name in (("load (YAML -> inputs)", "io.loader", "load"),
                                ("models (compute_models)", "model.pipeline", "compute_models"),
                                ("render (the cells, not laid out or zipped)", "workbook.writer", "render"),
                                ("the rendered book read as its file", "workbook.book_file", "of_book"),
                                ("formulas recomputed (xleval)", "verify.cells", "recompute_formulas")):
        print(f"    {label:<46} {cumulative(st, module, name) / total * 100:5.1f} %")


def review_repo_case(tmp: Path, runs: int, env=None, folder: str = "repo") -> float:
    """review-repo of the first five templates (by name), each changed on a branch, against main."""
    repo = tmp / folder
    (repo / "templates").mkdir(parents=True)
    names = sorted(p.name for p in (ROOT / "templates").glob("*.yaml"))[:5]
    for n in names:
        shutil.copy(ROOT / "templates" / n, repo / "templates" / n)
    git = ["git", "-C", str(repo)]
    subprocess.run(git + ["init", "-q", "-b", "main"], check=True, env=ENV)
    subprocess.run(git + ["add", "-A"], check=True, env=ENV)
    subprocess.run(git + ["commit", "-qm", "base"], check=True, env=ENV)
    subprocess.run(git + ["checkout", "-qb", "change"], check=True, env=ENV)
    for n in names:
        p = repo / "templates" / n
        p.write_text(p.read_text() + "\nnotes: changed on the branch\n" if "\nnotes:" not in p.read_text()
                     else p.read_text().replace("\nnotes:", "\nnotes: changed on the branch.", 1))
    subprocess.run(git + ["commit", "-qam", "change"], check=True, env=ENV)
    return wall(EVBOOK + ["review-repo", "--base", "main", "--format", "text"], runs, cwd=repo, env=env)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=4)
    ap.add_argument("--quick", action="store_true",
                    help="the suite's smoke run: no warm-up, two command modules' imports, no review-repo")
    args = ap.parse_args()
    import compileall

    import evbook

    # as an installed evbook runs (pip compiles its bytecode): an editable checkout under PYTHONDONTWRITEBYTECODE
    # would otherwise compile the package's modules again in every process measured (about 0.15 s each)
    compileall.compile_dir(str(Path(evbook.__file__).parent), quiet=1)
    print(f"evbook commands, median of {args.runs} after a warm-up; load average {os.getloadavg()[0]:.2f}, "
          f"{os.cpu_count()} CPUs; PYTHONDONTWRITEBYTECODE={os.environ.get('PYTHONDONTWRITEBYTECODE', '')!r}, "
          "the package's bytecode compiled first")
    warm = not args.quick
    bare = wall([sys.executable, "-c", "pass"], args.runs, warm_up=warm)
    deps = wall([sys.executable, "-c", f"import {DEPENDENCIES}"], args.runs, warm_up=warm)
    print(f"  {'python -c pass':<46} {bare:7.3f} s")
    print(f"  {'import the dependencies':<46} {deps:7.3f} s   ({DEPENDENCIES})")
    modules = ("evbook", "evbook.cli", "evbook.workbook.build", "evbook.verify.check", "evbook.verify.values",
               "evbook.verify.review", "evbook.verify.repo")
    for module in modules[2:4] if args.quick else modules:
        row(f"import {module}", wall([sys.executable, "-c", f"import {module}"], args.runs, warm_up=warm), bare, deps)
    f150 = ROOT / "templates" / "f150.yaml"
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        book, heavier = tmp / "f150.xlsx", tmp / "heavier.yaml"
        heavier.write_text(f150.read_text().replace("  mass: 1000 lb", "  mass: 1500 lb", 1))
        row("evbook build templates/f150.yaml",
            wall(EVBOOK + ["build", str(f150), "-o", str(book), "--force"], args.runs, warm_up=warm), bare, deps)
        row("evbook check (the F-150 workbook)", wall(EVBOOK + ["check", str(book)], args.runs, warm_up=warm), bare, deps)
        snap = tmp / "f150.values.tsv"
        row("evbook snapshot templates/f150.yaml",
            wall(EVBOOK + ["snapshot", str(f150), "-o", str(snap)], args.runs, warm_up=warm), bare, deps)
        row("evbook review f150.yaml heavier.yaml",
            wall(EVBOOK + ["review", str(f150), str(heavier)], args.runs, warm_up=warm), bare, deps)
        if not args.quick:
            row("evbook review-repo (5 templates, each changed)", review_repo_case(tmp, args.runs), bare, deps)
            # the optional cache on, every entry made by the warm-up run (a second run of the same command)
            cached = {**ENV, "EVBOOK_CACHE": str(tmp / "cache")}
            print("  with the cache on (EVBOOK_CACHE), after the warm-up made its entries:")
            row("evbook check (the F-150 workbook)", wall(EVBOOK + ["check", str(book)], args.runs, env=cached),
                bare, deps)
            row("evbook snapshot templates/f150.yaml",
                wall(EVBOOK + ["snapshot", str(f150), "-o", str(snap)], args.runs, env=cached), bare, deps)
            row("evbook review f150.yaml heavier.yaml",
                wall(EVBOOK + ["review", str(f150), str(heavier)], args.runs, env=cached), bare, deps)
            row("evbook review-repo (5 templates, each changed)",
                review_repo_case(tmp, args.runs, env=cached, folder="repo-cached"), bare, deps)
        profile_build(f150, tmp / "profiled.xlsx")
        profile_check(book)
        profile_snapshot(f150)


if __name__ == "__main__":
    main()
