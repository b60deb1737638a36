"""Benchmark ``evbook check`` on the F-150 workbook: whole process, and where the time goes.

Usage::

    python benchmarks/bench_check.py [--repeat 3] [--engines xleval,libreoffice,formulas] [--profile]

Builds ``templates/f150.yaml`` into a temporary folder, then times
``evbook check BOOK`` as a new process (what a CI job pays) for each engine,
and prints the best and the median of ``--repeat`` runs. ``--profile`` also
times the phases in one process: imports, reading the file, the Python model
and render, the engine (``formulas``: loading/compiling and evaluating
separately; LibreOffice: the ``soffice`` conversion), so that the choice of
engine rests on figures. The machine's load average is printed beside the
figures: on a shared 2-core machine they move with it; the CPU seconds (user +
system of the process and its children, ``soffice`` included) move less.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def whole_process(book: Path, engine: str, repeat: int) -> tuple[list[float], list[float]]:
    """Wall-clock seconds and CPU seconds (user + system, the process and its children, soffice included)."""
    import resource

    times, cpu = [], []
    for _ in range(repeat):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        r = subprocess.run([sys.executable, "-m", "evbook.cli", "check", str(book), "--engine", engine],
                           capture_output=True, text=True)
        times.append(time.perf_counter() - t)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
        if r.returncode != 0:
            print(f"  ({engine}: exit {r.returncode}: {r.stdout.strip().splitlines()[:3]} {r.stderr.strip()[-300:]})")
    return times, cpu


def phases(book: Path) -> None:
    t0 = time.perf_counter()
    import evbook.verify.check  # noqa: F401
    from evbook.verify import engines
    t1 = time.perf_counter()
    print(f"  imports (numpy, scipy, pint, openpyxl, xlsxwriter, evbook)  {t1 - t0:6.2f} s")
    from evbook.workbook.readback import read_inputs
    inp = read_inputs(book)
    t2 = time.perf_counter()
    print(f"  open + read the inputs (openpyxl)                           {t2 - t1:6.2f} s")
    from evbook.model.pipeline import compute_models
    from evbook.workbook.writer import render
    models = compute_models(inp)
    t3 = time.perf_counter()
    render(inp, models.results, models.dynamic, models.derived, models.studies)
    t4 = time.perf_counter()
    print(f"  Python model (steady state, 0-60, derived, studies)         {t3 - t2:6.2f} s")
    print(f"  render the reference workbook (xlsxwriter)                  {t4 - t3:6.2f} s")
    engines.formula_cells(book)
    engines.cached_values(book)
    t5 = time.perf_counter()
    print(f"  formulas and cached values of the file (openpyxl)           {t5 - t4:6.2f} s")
    model = engines.FormulasModel(book)
    t6 = time.perf_counter()
    model.calculate()
    t7 = time.perf_counter()
    print(f"  formulas engine: load + compile {len(model.formula_cells)} formulas             {t6 - t5:6.2f} s")
    print(f"  formulas engine: evaluate                                   {t7 - t6:6.2f} s")
    if engines.libreoffice_available():
        engines.recalculate_libreoffice(book)
        t8 = time.perf_counter()
        print(f"  LibreOffice headless: convert (recalculate) + read back     {t8 - t7:6.2f} s")


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--engines", default="xleval,libreoffice,formulas")
    p.add_argument("--profile", action="store_true")
    args = p.parse_args()
    with tempfile.TemporaryDirectory(prefix="evbook-bench-check-") as tmp:
        book = Path(tmp) / "f150.xlsx"
        from evbook.workbook.build import build_workbook

        build_workbook(ROOT / "templates" / "f150.yaml", book)
        print(f"evbook check on {book.name} (F-150 template), {os.cpu_count()} CPUs, "
              f"load average {os.getloadavg()[0]:.1f}")
        for engine in args.engines.split(","):
            times, cpu = whole_process(book, engine, args.repeat)
            print(f"  whole process, --engine {engine:11s}  best {min(times):6.2f} s   median "
                  f"{statistics.median(times):6.2f} s   CPU {statistics.median(cpu):6.2f} s   "
                  f"({args.repeat} runs; load {os.getloadavg()[0]:.1f})")
        if args.profile:
            print("phases, one process:")
            phases(book)
    return 0


if __name__ == "__main__":
    sys.exit(main())
