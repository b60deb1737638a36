"""``evbook check``: what happened to a workbook since its build, most important first.

The workbook records what its build wrote (:mod:`evbook.workbook.build_record`): the
inputs as built and which cells are Python-computed. The report has three
parts:

(a) **inputs typed differently** from the build: key, cell, old → new as
    typed (``battery.mass  1000 lb → 1500 lb  (Inputs!C25)``);
(b) **stale results**: Python-computed cells that a fresh run on the inputs
    as they now stand would change, and the one command that refreshes them;
(c) **problems**: a formula overwritten by a constant or changed in meaning
    (compared by meaning, :mod:`evbook.workbook.formula_meaning`, with the formulas
    *this* workbook's build wrote), an error cell, a missing or moved defined
    name, an invalid input, a FALSE check of the workbook's Checks sheet
    (other than the staleness flag), a cached value an independent engine
    does not reproduce, a live formula the Python model disagrees with, a
    Python-computed value that differs from a fresh run of unchanged inputs.

Exit 0 when there is nothing under (b) and (c), 1 otherwise, 2 for an
unreadable file. A workbook saved unchanged by LibreOffice or Excel checks
clean: their rewrites of formula text (15-digit constants, ``FALSE()``,
``_xlfn.``, ``$``...) do not change the meaning.

Engines: ``xleval`` (``auto``, evbook's own evaluator), ``libreoffice``
(headless, run in parallel with the Python model), ``gnumeric``
(``ssconvert --recalc``, in parallel too) or ``formulas`` (pure Python,
slower).
"""

from __future__ import annotations

import functools
import re
import tempfile
from concurrent.futures import ThreadPoolExecutor
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from .cache import cache_folder, cached
from ..errors import EvbookError, InputError
from ..io.loader import from_data
from ..model.derived_inputs import derive_inputs
from ..model.live_run import agrees, python_name_of
from ..io.typed_inputs import cells_by_key, differences
from ..model.pipeline import compute_models
from ..workbook.build_record import read_record
from ..workbook.formula_meaning import difference
from ..workbook.addresses import CHECKS, SHEET_CHECKS, letter
from ..workbook.readback import read_raw
from ..workbook.book_file import name_area, name_ref, open_workbook
from ..workbook.writer import render
from . import engines, xleval
from .cells import book_cells, read_cells, recompute_formulas
from .compare import number_text
from .processes import Failed, in_background
from .headline import headline_rank

ENGINES = ("auto", "xleval", "libreoffice", "gnumeric", "formulas")

#: Problems a report lists one by one, in the order found (inputs, names and structure first); the rest are counted
#: by kind: an invalid input can make every formula that depends on it disagree, a thousand lines that follow
#: from the few above them.
LISTED_PROBLEMS = 50


@dataclass
class Finding:
    """One problem: what kind, where (name and/or sheet!cell), in words."""

    kind: str
    where: str
    message: str

    def __str__(self):
        return f"{self.kind}: {self.where}: {self.message}"


@dataclass
class Stale:
    """Python-computed cells a fresh run would change."""

    cells: int
    total: int
    examples: list = field(default_factory=list)      # (label, old text, new text)
    command: str = ""


@dataclass
class CheckReport:
    path: Path
    engine: str
    rtol: float
    typed: list = field(default_factory=list)         # TypedChange
    stale: Stale | None = None
    findings: list = field(default_factory=list)      # Finding
    formulas: int = 0
    uncached: int = 0
    notes: list = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.findings and self.stale is None

    def text(self) -> str:
        n_typed = len(self.typed)
        if self.ok:
            head = (f"{self.path}: OK: {self.formulas} formulas recomputed with {self.engine} mean what this "
                    f"workbook's build wrote and agree with the cached values and the Python model (rtol {self.rtol:g})")
        else:
            head = (f"{self.path}: " + ("STALE" if not self.findings else "PROBLEMS")
                    + f" ({self.formulas} formulas recomputed with {self.engine}, rtol {self.rtol:g})")
        lines = [head]
        if n_typed:
            lines.append(f"  {n_typed} input{'s' if n_typed != 1 else ''} typed differently from the build "
                         "(as built → now):")
            width = max(len(t.key) for t in self.typed)
            lines += [f"    {t.text(width)}" for t in self.typed]
        if self.stale is not None:
            s = self.stale
            ex = "; ".join(f"{label} {old} → {new}" for label, old, new in s.examples[:3])
            lines.append(f"  stale: {s.cells} of {s.total} Python-computed cells differ from a fresh run on these "
                         f"inputs" + (f" ({ex})" if ex else ""))
            lines.append(f"    refresh: {s.command}")
        if self.findings:
            lines.append(f"  {len(self.findings)} problem{'s' if len(self.findings) != 1 else ''}:")
            lines += [f"    {f}" for f in self.findings[:LISTED_PROBLEMS]]
            rest = self.findings[LISTED_PROBLEMS:]
            if rest:
                kinds = Counter(f.kind for f in rest)
                lines.append(f"    ... and {len(rest)} more (" + ", ".join(f"{n} {kind}" for kind, n in
                                                                  kinds.most_common()) + ")")
        lines += [f"  note: {n}" for n in self.notes]
        if self.uncached:
            lines.append(f"  note: {self.uncached} formula cells carry no cached value (saved without "
                         "recalculation); compared with the engine and the Python model only")
        return "\n".join(lines)


def _fmt(v):
    if isinstance(v, bool):
        return "TRUE" if v else "FALSE"
    if isinstance(v, float):
        return number_text(v, 6)
    return repr(v)


def _fmt_pair(old, new):
    """Two values with as many digits as it takes to tell them apart (6 to 17 significant digits)."""
    if isinstance(old, float) and isinstance(new, float):
        for digits in (6, 9, 12, 17):
            a, b = f"{old:.{digits}g}", f"{new:.{digits}g}"
            if a != b:
                return a, b
    return _fmt(old), _fmt(new)


def _build_cells(inputs):
    """The cells of the workbook evbook builds from `inputs` (:class:`~evbook.verify.cells.Cells`; from evbook's
    cache when it is on, :mod:`evbook.verify.cache`), rendered but not laid out (column fitting and page setup change
    no formula or value, tests/test_page_fit.py)."""
    def build():
        _, book = render(inputs, compute_models(inputs), package=False, layout=False)
        return book_cells(book)
    return cached("cells", inputs, build)


def _cells_of_names(names: dict) -> dict:
    """``{name: (sheet, cell)}`` of the defined names that refer to one cell."""
    out = {}
    for name, ref in names.items():
        m = re.match(r"^=?'?(.+?)'?!\$([A-Z]+)\$(\d+)$", ref)
        if m:
            out[name] = (m.group(1), f"{m.group(2)}{m.group(3)}")
    return out


def _names_by_cell(names: dict) -> dict:
    return {cell: name for name, cell in _cells_of_names(names).items()}


#: a reference's slot in a formula shape (:func:`evbook.verify.xleval.shape_of`), with its sheet when qualified
_SLOT_IN_SHAPE = re.compile(r"(?:('(?:[^']|'')+'|[^\s'!(),;:=+\-*/^&<>{}\"]+)!)?__ref(\d+)__")
#: an identifier of a formula shape outside its string literals (group 1), not a function's: a defined name if the
#: workbook has one of that name (a sheet prefix, TRUE and FALSE are not)
_NAME_IN_SHAPE = re.compile(r'"(?:[^"]|"")*"|(?<![A-Za-z0-9_.\\])([A-Za-z_\\][A-Za-z0-9_.\\]*)(?![A-Za-z0-9_.\\(!])')


@functools.lru_cache(maxsize=8192)
def _shape_references(shape: str, sheet: str) -> tuple:
    """(the sheet of each reference slot, in slot order; the lower-case identifiers) of a formula shape on
    ``sheet``: formulas filled down a column share one shape, so a workbook's few hundred shapes are read once
    for its thousands of formulas."""
    sheets: dict = {}
    for m in _SLOT_IN_SHAPE.finditer(shape):
        q = m.group(1)
        sheets[int(m.group(2))] = (q[1:-1].replace("''", "'") if q.startswith("'") else q).upper() if q else sheet
    names = tuple(m.group(1).lower() for m in _NAME_IN_SHAPE.finditer(shape)
                  if m.group(1) and not m.group(1).startswith("__ref") and m.group(1).upper() not in ("TRUE", "FALSE"))
    return tuple(sheets[k] for k in sorted(sheets)), names


def _referenced_cells(text: str, sheet: str, names: dict) -> set:
    """Cells (sheet, A1) a formula refers to, names resolved through ``names`` ({lower name: [(sheet, A1)]}); a
    range of more than 5,000 cells, or a whole column or row, is left out."""
    from openpyxl.utils.cell import get_column_letter, range_boundaries

    shape, refs = xleval.shape_of(text)
    sheets, idents = _shape_references(shape, sheet.upper())
    out = set()
    for ident in idents:
        out.update(names.get(ident, ()))
    for sh, ref in zip(sheets, refs):
        c1, r1, c2, r2 = range_boundaries(ref)
        if (r2 - r1 + 1) * (c2 - c1 + 1) > 5000:
            continue
        out.update((sh, f"{get_column_letter(c)}{r}") for r in range(r1, r2 + 1) for c in range(c1, c2 + 1))
    return out


def _dependents_of(cells: set, formulas: dict, names: dict) -> set:
    """Formula cells whose value depends (transitively) on any of ``cells``."""
    from openpyxl.utils.cell import get_column_letter, range_boundaries

    resolved = {}
    for name, ref in names.items():
        m = re.match(r"^=?'?(.+?)'?!(\$?[A-Z]+\$?\d+(?::\$?[A-Z]+\$?\d+)?)$", ref or "")
        if not m:
            continue
        c1, r1, c2, r2 = range_boundaries(m.group(2).replace("$", ""))
        resolved[name.lower()] = [(m.group(1).upper(), f"{get_column_letter(c)}{r}")
                                  for r in range(r1, r2 + 1) for c in range(c1, c2 + 1)]
    upper = {(s.upper(), a) for s, a in cells}
    refs = {cell: _referenced_cells(text, cell[0], resolved) for cell, text in formulas.items()}
    dependent: set = set()
    changed = True
    while changed:
        changed = False
        for cell, deps in refs.items():
            key = (cell[0].upper(), cell[1])
            if key in upper:
                continue
            if deps & upper:
                upper.add(key)
                dependent.add(cell)
                changed = True
    return dependent


# --------------------------------------------------------------------------- engine
def _engine_name(engine: str) -> str:
    if engine not in ENGINES:
        raise EvbookError(f"unknown engine {engine!r} (one of {', '.join(ENGINES)})")
    if engine == "auto":
        return "xleval"
    return engine


def _fallback_engine() -> str:
    """The engine used when xleval meets a formula it does not implement."""
    return "libreoffice" if engines.libreoffice_available() else "formulas"


def _libreoffice_values(path: Path) -> dict:
    """LibreOffice's recalculated values of every cell (read back once, read only)."""
    with tempfile.TemporaryDirectory(prefix="evbook-check-lo-") as tmp:
        copy, = engines.libreoffice_recalc_files([path], tmp)
        return read_cells(copy, None).values


def _gnumeric_values(path: Path) -> dict:
    """Gnumeric's recalculated values of every cell (``ssconvert --recalc``; read back once, read only)."""
    with tempfile.TemporaryDirectory(prefix="evbook-check-gnumeric-") as tmp:
        copy, = engines.gnumeric_recalc_files([path], tmp)
        return read_cells(copy, None).values


def _start_engine(engine: str, path: Path):
    """Start the recalculation; returns a callable giving ``{cell: value}`` (LibreOffice or Gnumeric runs
    meanwhile)."""
    programs = {"gnumeric": (_gnumeric_values, engines.GnumericError, "Gnumeric"),
                "libreoffice": (_libreoffice_values, engines.LibreOfficeError, "LibreOffice")}
    if engine in programs:
        values, failure, program = programs[engine]
        pool = ThreadPoolExecutor(max_workers=1)
        future = pool.submit(values, path)

        def result():
            try:
                return future.result()
            except engines.EngineUnavailable as exc:
                raise EvbookError(f"--engine {engine}: {exc}") from None
            except failure as exc:
                raise EvbookError(f"{program} could not recalculate {path}: {str(exc).splitlines()[0]}") from None
            finally:
                pool.shutdown(wait=False)
        return result

    def result():
        try:
            return engines.recalculate_formulas(path)
        except engines.UnsupportedWorkbook as exc:
            raise EvbookError(str(exc)) from None
    return result


# --------------------------------------------------------------------------- the check
def _invalid(exc: InputError) -> Finding:
    return Finding("invalid input", exc.line or exc.where, f"{exc.where}: {exc.message}" if exc.line else exc.message)


def _inputs(wb, path: Path, record, report: CheckReport):
    """(a): the inputs as built (the build record) and as they now stand; sets ``report.typed``, the
    differences. Returns (built inputs or None, inputs now or None)."""
    try:
        raw, raw_cells = read_raw(wb, path.name)
    except InputError as exc:
        raw, raw_cells = None, {}
        report.findings.append(_invalid(exc))
    built_inputs = None
    if record is not None:
        try:
            built_inputs = record.inputs(source=f"{path.name} (build record)")
        except InputError:
            report.notes.append("the build record's inputs cannot be read; compared with a build from the inputs "
                                "as they now stand")
    else:
        report.notes.append("no build record (a workbook from an older evbook, or the _evbook sheet deleted): "
                            "compared with a build from the inputs as they now stand")
    now_inputs = None
    if raw is not None:
        try:
            now_inputs = derive_inputs(from_data(raw, raw_cells, source=path.name))
        except InputError as exc:
            report.findings.append(_invalid(exc))
    if record is not None and raw is not None:
        report.typed = differences(record.data, raw, cells_by_key(raw_cells))
    if built_inputs is None:
        built_inputs = now_inputs if not report.typed else None
    return built_inputs, now_inputs


def cells_or_failed(inputs):
    """:func:`_build_cells` for a worker of :func:`evbook.verify.processes.in_background`: the cells, or what
    went wrong."""
    try:
        return _build_cells(inputs)
    except EvbookError as exc:
        return Failed.of(exc)


def _start_builds(built_inputs, now_inputs, report: CheckReport):
    """Start the builds of what this workbook's build wrote and of what the Python model gives for the inputs as
    they stand, in worker processes while this one evaluates the file's formulas
    (:func:`evbook.verify.processes.in_background`; here when evbook's cache is on, whose entries are read
    sooner than a worker starts). Returns the function that waits for them: ``(built, now)``, as
    :class:`~evbook.verify.cells.Cells` or None; a build that fails is a finding, and after a failed build of
    record neither is compared."""
    again = now_inputs is not None and (built_inputs is None or bool(report.typed))
    jobs = {k: v for k, v in (("built", built_inputs), ("now", now_inputs if again else None)) if v is not None}
    pending = in_background(cells_or_failed, list(jobs.values()), fork=cache_folder() is None)

    def results():
        got = dict(zip(jobs, pending()))
        built, now = got.get("built"), got.get("now")
        for cells in (built, now):       # the first failure is a finding; nothing after it is compared
            if isinstance(cells, Failed):
                report.findings.append(Finding("model", "inputs", cells.message.splitlines()[0]))
                return (None, None) if cells is built else (built, None)
        return built, now if again else (built if now_inputs is not None else None)
    return results



def _structure(wb, ref, file, where, add) -> set:
    """(c) structure: names and formulas against what the build wrote; returns the overwritten formula cells."""
    from openpyxl.utils.cell import column_index_from_string

    overwritten = set()
    for name in sorted(ref.names):
        expected = ref.names[name]
        got = name_ref(wb, name)
        if got is None:
            add(Finding("defined name", name, "missing or broken"))
            continue
        area = name_area(wb, name)
        m = re.match(r"^=?'?(.+?)'?!\$([A-Z]+)\$(\d+)(?::\$([A-Z]+)\$(\d+))?$", expected)
        if m and (area.sheet, area.first_col, area.first_row, area.last_col, area.last_row, area.cut) != (
                m.group(1), column_index_from_string(m.group(2)), int(m.group(3)),
                column_index_from_string(m.group(4) or m.group(2)), int(m.group(5) or m.group(3)), False):
            add(Finding("defined name", name, f"refers to {area}, the build put it at {expected.lstrip('=')}"))
    for cell, text in ref.formulas.items():
        if cell in file.formulas:
            why = difference(text, file.formulas[cell], cell[0])
            if why:
                add(Finding("formula changed", where(cell),
                            f"holds {file.formulas[cell]} where the build wrote {text} ({why})"))
        else:
            value = file.values.get(cell)
            overwritten.add(cell)
            add(Finding("overwritten formula", where(cell),
                        f"holds the constant {_fmt(value)} where the build wrote {text}"))
    return overwritten


def _engine_values(engine, recalculated, file, wb, path, report: CheckReport) -> dict:
    """The engine's values of every formula cell (xleval, else the fallback engine it names)."""
    if recalculated is not None:
        return recalculated()
    try:
        return recompute_formulas(file, wb)
    except xleval.Unsupported as exc:
        fallback = _fallback_engine()
        report.notes.append(f"xleval cannot evaluate this workbook ({exc}); recalculated with {fallback}")
        report.engine = fallback
        return _start_engine(fallback, path)()


def _false_checks(file, values, names_of, where, add) -> None:
    """The workbook's own checks that are FALSE, except the staleness flag (reported as such)."""
    value_col, label_col = letter(CHECKS.value), letter(CHECKS.label)
    for cell in file.formulas:
        if cell[0] != SHEET_CHECKS or not re.fullmatch(rf"{value_col}\d+", cell[1]) or values.get(cell) is not False:
            continue
        text = file.formulas[cell].lower()
        if "_results_stale" in text or "checks_master" in text or names_of.get(cell) == "checks_master":
            continue       # the staleness flag is reported under (b); the master check sums up the others
        label = file.values.get((SHEET_CHECKS, label_col + cell[1][len(value_col):])) or ""
        add(Finding("check FALSE", where(cell), str(label).rstrip()))


def _stale(path, python, file, now, values, names_of, where, report: CheckReport) -> list:
    """(b) staleness: the Python-computed cells a fresh run on the inputs as they stand would change; a
    :class:`Stale` when inputs were typed differently, else findings. Returns those cells' (cell, old, new)."""
    python_cells = [(s, a) for s, addrs in python.items() for a in sorted(addrs)]
    if now is not None:          # a sheet a build from the inputs does not write (evbook select's Selection)
        written = {c[0] for c in now.values} | {c[0] for c in now.formulas}
        others = sorted({c[0] for c in python_cells} - written)
        if others:
            n = sum(1 for c in python_cells if c[0] in others)
            report.notes.append(f"{n} Python cells of the {', '.join(others)} sheet not rerun: a build from the "
                                "inputs does not write it (evbook select -o does; run it again to refresh them)")
            python_cells = [c for c in python_cells if c[0] in written]
    differing = []
    if now is not None:
        for cell in python_cells:
            old, new = file.values.get(cell), now.values.get(cell)
            if cell in file.formulas and old is None:      # LibreOffice writes TRUE/FALSE constants as =TRUE()
                old = values.get(cell)
            if engines.compare({cell: new}, {cell: old}, rtol=report.rtol) and not (old is None and new is None):
                differing.append((cell, old, new))
    if differing and report.typed:
        named = [(c, o, n) for c, o, n in differing if c in names_of]
        named.sort(key=lambda x: headline_rank(names_of[x[0]]))       # the headline outputs first
        examples = [(names_of[c], *_fmt_pair(o, n)) for c, o, n in named][:3]
        out = path.with_name(f"{path.stem}-rebuilt{path.suffix}")
        report.stale = Stale(len(differing), len(python_cells), examples,
                             f"evbook build --from {path} -o {out}")
    else:
        for cell, old, new in differing[:20]:
            report.findings.append(Finding("python", where(cell), f"the cell holds {_fmt(old)}, a fresh run gives "
                                                                  f"{_fmt(new)}"))
        if len(differing) > 20:
            report.findings.append(Finding("python", f"{len(differing) - 20} more cells", "differ from a fresh run"))
    return differing


def _value_findings(file, values, now, skip, stale_cells, where, report: CheckReport) -> None:
    """(c) values: errors, cached values against the engine, the Python model against the engine."""
    add, engine, rtol = report.findings.append, report.engine, report.rtol
    for cell, text in file.formulas.items():
        value = values.get(cell)
        if engines.is_error(value):
            add(Finding("error", where(cell), f"evaluates to {value}"))
            continue
        cached = file.values.get(cell)
        if cached is None:
            report.uncached += 1
        elif engines.compare({cell: cached}, {cell: value}, rtol=rtol):
            add(Finding("cached value", where(cell), f"cached {_fmt(cached)}, {engine} gives {_fmt(value)}"))
        if now is None or cell in skip or cell not in now.formulas or cell in stale_cells:
            continue
        if difference(now.formulas[cell], text, cell[0]) is not None:
            continue
        expected = now.values.get(cell)
        if engines.compare({cell: expected}, {cell: value}, rtol=rtol):
            add(Finding("python", where(cell), f"the Python model gives {_fmt(expected)}, {engine} gives "
                                               f"{_fmt(value)}"))


def _live_run(values, now, report: CheckReport) -> None:
    """The live run (LiveRun sheet) as the engine recomputed it, held against the Python model of record on the
    inputs as they stand (``now``): not stale after an edit, but checked, within the tolerance the midpoint rule's
    step gives (:mod:`evbook.model.live_run`). A note with the 0-60 mph time; a finding for a result beyond it."""
    if now is None:
        return
    cell_of = _cells_of_names(now.names)
    held = []
    for name in sorted(cell_of):
        pair = python_name_of(name)
        if pair is None or pair[0] not in cell_of or pair[2] not in cell_of:
            continue
        live, python = values.get(cell_of[name]), now.values.get(cell_of[pair[0]])
        if live is None:           # not in this workbook (an older build): reported as a missing name
            continue
        if not isinstance(now.values.get(cell_of[pair[2]]), float):
            python = "not reached"             # Python did not reach the speed
        held.append(name)
        if not agrees(live, python, pair[1]):
            report.findings.append(Finding("live run", name, f"{report.engine} gives {_fmt(live)}, the Python model "
                                                             f"of record {_fmt(python)} (tolerance {pair[1]:g})"))
    if held and report.typed and "zero_to_sixty_live" in held:
        live = values.get(cell_of["zero_to_sixty_live"])
        python = now.values.get(cell_of["zero_to_sixty_time"])
        report.notes.append(f"live run: {len(held)} live results ({report.engine}) held against the Python model of "
                            f"record on the inputs as they stand: zero_to_sixty_live {_fmt(live)} s, Python "
                            f"{_fmt(python)} s")


def check_workbook(path, engine: str = "auto", rtol: float = 1e-9) -> CheckReport:
    """Check a workbook; see the module docstring. Raises UnreadableWorkbook (exit 2)."""
    if not (rtol >= 0):
        raise EvbookError(f"--rtol must be >= 0, got {rtol!r}")
    path = Path(path)
    wb = open_workbook(path, snapshot=True)
    engine = _engine_name(engine)
    recalculated = _start_engine(engine, path) if engine != "xleval" else None
    report = CheckReport(path, engine, rtol)
    record = read_record(wb)
    built_inputs, now_inputs = _inputs(wb, path, record, report)
    file = read_cells(path, wb)
    report.formulas = len(file.formulas)
    builds = _start_builds(built_inputs, now_inputs, report)
    values = _engine_values(engine, recalculated, file, wb, path, report)
    built, now = builds()
    ref = built or now
    names_of = _names_by_cell(ref.names) if ref else {}

    def where(cell):
        name = names_of.get(cell)
        loc = f"{cell[0]}!{cell[1]}"
        return f"{name} ({loc})" if name else loc

    python = record.python if record is not None else {}
    overwritten = _structure(wb, ref, file, where, report.findings.append) if ref is not None else set()
    _false_checks(file, values, names_of, where, report.findings.append)
    differing = _stale(path, python, file, now, values, names_of, where, report)
    stale_cells = set(c for c, _, _ in differing)
    # cells where a build from the inputs as they stand would write another formula (a unit edited: the SI
    # conversion changes) cannot be compared with the Python model, nor can what depends on them; the edit
    # itself is reported under (a) and by the workbook's own unit check
    diverged = set()
    if now is not None and now is not ref:
        diverged = {cell for cell, text in file.formulas.items()
                    if cell in now.formulas and difference(now.formulas[cell], text, cell[0]) is not None}
    roots = stale_cells | diverged | overwritten      # what depends on an overwritten formula follows it
    skip = (_dependents_of(roots, file.formulas, file.names) | diverged) if roots else set()
    _value_findings(file, values, now, skip, stale_cells, where, report)
    _live_run(values, now, report)
    return report


def report_or_failed(job: tuple) -> CheckReport | Failed:
    """:func:`check_workbook` of ``(path, engine, rtol)`` for a worker of
    :func:`evbook.verify.processes.in_processes`: the report, or what went wrong."""
    path, engine, rtol = job
    try:
        return check_workbook(path, engine=engine, rtol=rtol)
    except EvbookError as exc:
        return Failed.of(exc)
