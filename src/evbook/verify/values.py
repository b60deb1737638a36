"""The results of a vehicle by defined name: the text snapshot and the textconv of ``git diff``.

One line per defined name of the workbook, sorted by name, with its kind, its value, its unit and its cell:

``kind``
    ``input`` (a cell of the Inputs sheet or a constant no formula computes, e.g. a drive-cycle trace),
    ``formula`` (a live formula) or ``python`` (a Python-computed cell, listed as such by the build
    record :mod:`evbook.workbook.build_record`).
``value``
    Recomputed, never a cached value: every formula is evaluated with ``xleval`` (evbook's evaluator of
    the formula text, :mod:`evbook.verify.xleval`) over the workbook's constants, so a workbook saved
    without cached values (openpyxl) gives the same text as one saved by Excel, and a verdict whose
    inputs were edited without a rebuild reads ``STALE`` as the workbook itself would. A vehicle file is
    rendered in memory first (the same constants and formulas ``evbook build`` writes, read as its file
    reads, without writing the file), so its snapshot equals the snapshot of the workbook built from it. Numbers with 12 significant digits (the evbook model is
    compared with two spreadsheet engines to 1e-9; 12 digits keep that and drop floating-point noise),
    text as a JSON string, ``TRUE``/``FALSE``, an error code as it stands (``#DIV/0!``), nothing for empty.
    A range (a motor table column, a drive-cycle trace) is one line: ``n=765 first=0 last=1 min=0 max=1
    mean=0.5``.
``unit``
    The unit of the Names sheet (SI for the inputs, the reporting unit for outputs: kW, km, kWh).
``typed``
    For an input with a typed cell: its value as typed (``1000 lb``).

No path, date or version appears: the same vehicle gives the same bytes.

The cell table
--------------
A snapshot may go on with a second table, of cells (the golden snapshot of the test suite holds one:
:func:`evbook.verify.computed.snapshot`): after the named results, a column line ``cell kind value``, then one
line per cell: every formula and Python-computed cell and every cell a defined name covers, by sheet (in workbook
order) and address (row by row), with the value the workbook holds (its cached value; xleval's for a formula
saved without one), a number in full precision (``repr``: the text reads back as the same float), the other
types as in the value column. Such a snapshot lists, among the named results, also the names the default leaves
out: sheet-scoped ones (``Sheet!name``), unions (the cell column lists each area, comma-separated), and names that
are no reference to cells (kind ``definition``, their definition as a JSON string). :func:`parse_snapshot`
reads both tables; :func:`evbook.verify.computed.computed_of` turns a snapshot with cells into what
``evbook diff`` compares.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from .cache import cached
from ..errors import EvbookError, UnreadableWorkbook
from ..io.limits import MAX_XLSX_BYTES
from ..io.loader import load
from ..io.safefile import open_regular
from ..io.typed_inputs import cells_by_key, flatten, show
from ..model.pipeline import compute_models
from ..workbook.build_record import read_record
from ..workbook.addresses import SHEET_INPUTS, letter
from ..workbook.readback import read_raw
from ..workbook.book_file import Snapshot, check_name_cells, name_area, open_workbook
from ..workbook.writer import render
from . import xleval
from .processes import Failed
from .cells import names_units, read_cells, recompute_formulas
from .compare import ATOL, EMPTY, Value, number_text

__all__ = ["CELL_COLUMNS", "KINDS", "NamedValue", "Values", "SnapshotError", "values_of", "parse_snapshot",
           "read_snapshot", "SNAPSHOT_HEADER", "snapshot_text", "check_snapshot", "textconv", "value_column",
           "values_or_failed", "values_from"]

#: Kinds of a named value, and of a cell of the cell table.
KINDS = ("input", "formula", "python")

#: The kind of a name that is no reference to cells (only in a snapshot with a cell table).
DEFINITION = "definition"

#: The columns of a snapshot line.
COLUMNS = ("name", "kind", "value", "unit", "cell", "typed")

#: The columns of a line of the cell table.
CELL_COLUMNS = ("cell", "kind", "value")

#: How every snapshot file starts (what ``evbook snapshot -o`` looks for before it replaces a file).
SNAPSHOT_HEADER = "# evbook snapshot:"
_HEADER = ("# evbook snapshot: the results of this vehicle by defined name, recomputed (evbook snapshot).\n"
           "# Refresh it with: evbook snapshot VEHICLE.yaml -o THIS_FILE; check it with --check.\n"
           "# kind: input, formula (live) or python (Python-computed); numbers to 12 significant digits;\n"
           "# a range is one line: n, first, last, min, max, mean.\n")
_CELLS_HEADER = ("# cells: every formula and Python-computed cell and every cell a defined name covers, by sheet and\n"
                 "# address, as the workbook holds it (cached values); numbers in full precision. Refresh a snapshot\n"
                 "# with cells with: evbook diff --write-golden THIS_FILE VEHICLE.yaml (evbook snapshot writes none).\n")

#: Significant digits of a number in a snapshot.
DIGITS = 12

YAML_SUFFIXES = (".yaml", ".yml")
SNAPSHOT_SUFFIXES = (".tsv",)


class SnapshotError(EvbookError):
    """A snapshot that is not in its format (exit code 2): a ``.values.tsv`` file (:func:`snapshot_text`), with
    or without its cell table."""

    exit_code = 2


@dataclass(frozen=True)
class NamedValue:
    """One defined name's result: its :class:`~evbook.verify.compare.Value` and where it comes from.

    Attributes
    ----------
    name : str
    kind : str
        One of :data:`KINDS`.
    value : Value
        A number, text, a bool, empty or an error code; for a range (type ``range``) the summary
        ``(n, first, last, min, max, mean)`` of its numbers (NaN where it holds none), see :func:`summarise`.
    unit : str
    cell : str
        ``Sheet!E25`` or ``Sheet!E68:E76``.
    typed : str
        The value as typed, for an input cell ('' otherwise).
    """

    name: str
    kind: str
    value: Value
    unit: str
    cell: str
    typed: str = ""

    def value_text(self) -> str:
        """The value column of a snapshot line."""
        return value_column(self.value)

    def line(self) -> str:
        return "\t".join((self.name, self.kind, self.value_text(), self.unit, self.cell, self.typed))


@dataclass
class Values:
    """The named results of one vehicle.

    Attributes
    ----------
    label : str
        Where they come from (the path as given).
    names : dict
        ``{name: NamedValue}`` sorted by name.
    typed : dict or None
        ``{dotted input key: value as typed}`` (None for a snapshot file, which keeps only the typed column).
    typed_cells : dict
        ``{dotted input key: "Inputs!C25"}``.
    cells : dict or None
        The cell table, ``{(sheet, "D7"): (kind, Value)}`` in sheet and row order (None: the snapshot has none).
    """

    label: str
    names: dict = field(default_factory=dict)
    typed: dict | None = None
    typed_cells: dict = field(default_factory=dict)
    cells: dict | None = None

    def typed_inputs(self, by_name: bool = False) -> dict:
        """``{key: value as typed}``: the dotted keys of a workbook (every input, table rows too), or with
        `by_name` (always for a snapshot) the defined names of the typed column."""
        if self.typed is not None and not by_name:
            return self.typed
        return {v.name: v.typed for v in self.names.values() if v.typed}

    def cells_of_typed(self, by_name: bool = False) -> dict:
        if self.typed is not None and not by_name:
            return self.typed_cells
        return {v.name: v.cell for v in self.names.values() if v.typed}


def _number(v: float, digits: int | None = DIGITS) -> str:
    return repr(v) if digits is None else number_text(v, digits)


def value_column(v: Value, digits: int | None = DIGITS) -> str:
    """The value column of a snapshot line: 12 significant digits (`digits`; None: every digit, ``repr``, as
    in the cell table), TRUE/FALSE, an error code as it stands, text (and a definition) as a JSON string,
    nothing for empty, ``n=.. first=.. last=.. min=.. max=.. mean=..`` for a range."""
    if v.type == "range":
        n, *rest = v.value
        return f"n={n} " + " ".join(f"{k}={_number(x, digits)}" for k, x in zip(("first", "last", "min", "max",
                                                                               "mean"), rest))
    if v.type == "empty":
        return ""
    if v.type == "error":
        return str(v.value)
    if v.type == "bool":
        return "TRUE" if v.value else "FALSE"
    if v.type == "number":
        return _number(v.value, digits)
    return json.dumps(str(v.value), ensure_ascii=False)


def summarise(values) -> tuple:
    """``(n, first, last, min, max, mean)`` of a range's cells: n counts every cell, the others its numbers
    (NaN when it has none; first and last are the first and last cells when they are numbers)."""
    nums = [float(v) for v in values if isinstance(v, (int, float)) and not isinstance(v, bool)]
    nan = float("nan")

    def num(v):
        return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else nan

    if not nums:
        return (len(values), nan, nan, nan, nan, nan)
    return (len(values), num(values[0]), num(values[-1]), min(nums), max(nums), math.fsum(nums) / len(nums))


# --------------------------------------------------------------------------- reading
def _rendered(path: Path, inp):
    """The workbook ``evbook build`` writes for a vehicle file, as read from its file, without writing it: the
    cells of the rendered book (:meth:`evbook.workbook.book_file.Snapshot.of_book`), not laid out (column
    fitting and page setup change no formula or value, tests/test_page_fit.py)."""
    _, book = render(inp, compute_models(inp), package=False, layout=False)
    wb = Snapshot.of_book(book)
    check_name_cells(wb, path)
    return wb


def _values_of_vehicle(path: Path) -> Values:
    """The named results of a vehicle file: its file read, then what its inputs give (from evbook's cache when
    it is on, :mod:`evbook.verify.cache`), labelled with ``path``."""
    inp = load(path)
    out = cached("values", inp, lambda: _values_of_workbook(path, _rendered(path, inp)))
    out.label = str(path)
    return out


def values_of(source, data: bytes | None = None) -> Values:
    """The named results of a vehicle file, a workbook or a snapshot file.

    Parameters
    ----------
    source : str or os.PathLike
        A vehicle file (``.yaml``/``.yml``: rendered in memory), an evbook workbook (``.xlsx``: every formula
        recomputed by xleval over its constants) or a snapshot (``.tsv``, read as written).
    data : bytes, optional
        The workbook's bytes if already read (``source`` then only names it).

    Raises
    ------
    InputError, UnreadableWorkbook, SnapshotError
        One line naming the file and what is wrong (exit code 2).
    """
    path = Path(source)
    suffix = path.suffix.lower()
    if data is None and suffix in SNAPSHOT_SUFFIXES:
        return read_snapshot(path, str(source))
    if data is None and suffix in YAML_SUFFIXES:
        return _values_of_vehicle(path)
    if data is None and suffix != ".xlsx":
        raise EvbookError(f"{path}: not a vehicle file (.yaml, .yml), workbook (.xlsx) or snapshot (.tsv)")
    return _values_of_workbook(path, open_workbook(path, data=data, snapshot=True))


def _values_of_workbook(path: Path, wb) -> Values:
    """The named results of a workbook read by :func:`~evbook.workbook.book_file.open_workbook` (or rendered)."""
    if "checks_master" not in wb.defined_names:
        raise UnreadableWorkbook(f"{path}: not an evbook workbook (no checks_master defined name)")
    cells = read_cells(path, wb)
    try:
        computed = recompute_formulas(cells, wb)
    except xleval.Unsupported as exc:     # a formula evbook never writes (typed in by hand)
        raise UnreadableWorkbook(f"{path}: a formula beyond xleval ({exc}); see evbook check --engine "
                                 "libreoffice") from None
    record = read_record(wb)
    python = record.python if record is not None else {}
    out = Values(str(path))
    try:
        raw, raw_cells = read_raw(wb, path.name)
        out.typed, out.typed_cells = flatten(raw), cells_by_key(raw_cells)
    except EvbookError:
        out.typed = {}
    typed_by_name = {}
    for key, value in (out.typed or {}).items():
        if "[" not in key and value is not None:
            typed_by_name[key.replace(".", "_")] = show(value)
    units = names_units(cells.values)

    def value(cell):
        v = computed[cell] if cell in cells.formulas else cells.values.get(cell)
        return None if v == "" else v

    for name in sorted(cells.names, key=lambda n: (n.lower(), n)):
        area = name_area(wb, name)
        if area is None:
            continue
        first = f"{letter(area.first_col - 1)}{area.first_row}"
        addrs = [f"{letter(c - 1)}{r}" for r in range(area.first_row, area.last_row + 1)
                 for c in range(area.first_col, area.last_col + 1)]
        ref = first if len(addrs) == 1 else f"{first}:{addrs[-1]}"
        head = (area.sheet, first)
        if first in python.get(area.sheet, ()):
            kind = "python"
        elif area.sheet == SHEET_INPUTS or head not in cells.formulas:
            kind = "input"
        else:
            kind = "formula"
        unit = units.get(name, "")
        if len(addrs) == 1:
            nv = NamedValue(name, kind, Value.of(value(head)), unit, f"{area.sheet}!{ref}",
                            typed_by_name.get(name, "") if kind == "input" else "")
        else:
            nv = NamedValue(name, kind, Value("range", summarise([value((area.sheet, a)) for a in addrs])), unit,
                            f"{area.sheet}!{ref}")
        out.names[name] = nv
    return out


# --------------------------------------------------------------------------- the snapshot file
def snapshot_text(values: Values) -> str:
    """The snapshot file of `values`: comment lines, the column line, one tab-separated line per name; then,
    when `values` has a cell table, its comment lines, its column line and one line per cell."""
    lines = [_HEADER.rstrip("\n"), "\t".join(COLUMNS)]
    lines += [v.line() for v in values.names.values()]
    if values.cells is not None:
        lines += [_CELLS_HEADER.rstrip("\n"), "\t".join(CELL_COLUMNS)]
        lines += [f"{sheet}!{addr}\t{kind}\t{value_column(v, None)}" for (sheet, addr), (kind, v) in
                  values.cells.items()]
    return "\n".join(lines) + "\n"


_RANGE = re.compile(r"^n=(\d+) first=(\S+) last=(\S+) min=(\S+) max=(\S+) mean=(\S+)$")


def _parse_number(text: str) -> float:
    return float("nan") if text == "-" else float(text)


def _parse_value(text: str) -> Value:
    """The :class:`~evbook.verify.compare.Value` of a value column (:func:`value_column`)."""
    if text == "":
        return EMPTY
    if text in ("TRUE", "FALSE"):
        return Value("bool", text == "TRUE")
    if text.startswith('"'):
        v = json.loads(text)
        if not isinstance(v, str):
            raise ValueError(f"text must be a JSON string, not {text!r}")
        return Value("text", v)
    if text.startswith("#"):
        return Value("error", text)
    m = _RANGE.match(text)
    if m:
        return Value("range", (int(m.group(1)), *(_parse_number(g) for g in m.groups()[1:])))
    v = float(text)
    if not math.isfinite(v):
        raise ValueError(f"not a finite number: {text!r}")
    return Value("number", v)


def read_snapshot(path, label: str | None = None) -> Values:
    """A snapshot file read and parsed (:func:`parse_snapshot`); a file that cannot be read, is not UTF-8 text
    or is not a snapshot is one SnapshotError line naming it."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SnapshotError(f"{label or path}: cannot read the snapshot ({exc})") from None
    return parse_snapshot(text, label or str(path))


def parse_snapshot(text: str, label: str = "snapshot") -> Values:
    """Read a snapshot file written by :func:`snapshot_text`, with its cell table if it has one; SnapshotError
    names the line that is wrong."""
    out = Values(label)
    seen_columns = False
    for n, line in enumerate(text.splitlines(), 1):
        if not line.strip() or line.startswith("#"):
            continue
        parts = line.split("\t")
        if not seen_columns:
            if tuple(parts) != COLUMNS:
                raise SnapshotError(f"{label}:{n}: expected the column line {' '.join(COLUMNS)!r} "
                                    f"(tab-separated), got {line[:60]!r}")
            seen_columns = True
            continue
        if out.cells is None and tuple(parts) == CELL_COLUMNS:
            out.cells = {}
            continue
        try:
            if out.cells is None:
                out.names[parts[0]] = _named_value(parts, out.names)
            else:
                cell, kind, value = _cell_line(parts, out.cells)
                out.cells[cell] = (kind, value)
        except ValueError as exc:
            raise SnapshotError(f"{label}:{n}: {' '.join(str(exc).split())}") from None
    if not seen_columns:
        raise SnapshotError(f"{label}: not an evbook snapshot (no column line {' '.join(COLUMNS)!r})")
    return out


def _named_value(parts: list, names: dict) -> NamedValue:
    """The :class:`NamedValue` of a line of the named results; ValueError when malformed."""
    if len(parts) != len(COLUMNS):
        raise ValueError(f"expected {len(COLUMNS)} tab-separated fields, got {len(parts)}")
    name, kind, value, unit, cell, typed = parts
    if kind not in KINDS and kind != DEFINITION:
        raise ValueError(f"kind must be one of {', '.join(KINDS)}, not {kind!r}")
    if name in names:
        raise ValueError(f"name {name} listed twice")
    v = _parse_value(value)
    if kind == DEFINITION:
        if v.type != "text":
            raise ValueError(f"a definition is a JSON string, not {value!r}")
        v = Value(DEFINITION, v.value)
    return NamedValue(name, kind, v, unit, cell, typed)


_ADDRESS = re.compile(r"^[A-Z]{1,3}[1-9][0-9]*$")


def _cell_line(parts: list, cells: dict) -> tuple:
    """``((sheet, "A1"), kind, Value)`` of a line of the cell table; ValueError when malformed."""
    if len(parts) != len(CELL_COLUMNS):
        raise ValueError(f"expected {len(CELL_COLUMNS)} tab-separated fields in the cell table, got {len(parts)}")
    key, kind, value = parts
    sheet, bang, addr = key.rpartition("!")
    if not bang or not sheet or not _ADDRESS.match(addr):
        raise ValueError(f"a cell is Sheet!A1, not {key!r}")
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {', '.join(KINDS)}, not {kind!r}")
    if (sheet, addr) in cells:
        raise ValueError(f"cell {key} listed twice")
    v = _parse_value(value)
    if v.type == "range":
        raise ValueError(f"a cell holds one value, not {value!r}")
    return (sheet, addr), kind, v


def snapshot_differences(old: Values, new: Values, rtol: float = 1e-9) -> list[str]:
    """One line per name whose line differs (value, kind, unit, cell or typed value), added or removed. Values
    are compared by the one rule of :func:`evbook.verify.compare.differs` with `rtol` (numbers are not compared
    exactly because the file rounds them to :data:`DIGITS` digits)."""
    out = []
    for name in sorted(set(old.names) | set(new.names), key=lambda n: (n.lower(), n)):
        a, b = old.names.get(name), new.names.get(name)
        if a is None:
            out.append(f"{name}: added ({b.kind}, {b.value_text()} {b.unit}, {b.cell})".replace(" ,", ","))
            continue
        if b is None:
            out.append(f"{name}: removed (was {a.value_text()} {a.unit})".replace(" )", ")"))
            continue
        what = []
        if a.value.differs(b.value, rtol, ATOL):
            what.append(f"value {a.value_text()} → {b.value_text()}" + (f" {b.unit}" if b.unit else ""))
        for attr in ("kind", "unit", "cell", "typed"):
            if getattr(a, attr) != getattr(b, attr):
                what.append(f"{attr} {getattr(a, attr) or '(none)'} → {getattr(b, attr) or '(none)'}")
        if what:
            out.append(f"{name}: " + "; ".join(what))
    return out


def values_or_failed(source) -> Values | Failed:
    """:func:`values_of` for a worker of :func:`evbook.verify.processes.in_processes`: the results, or what
    went wrong."""
    try:
        return values_of(source)
    except EvbookError as exc:
        return Failed.of(exc)


def values_from(result: Values | Failed) -> Values:
    """The results of :func:`values_or_failed`; its error raised again."""
    if isinstance(result, Failed):
        raise result.error()
    return result


def check_snapshot(snapshot_path, source, rtol: float = 1e-9, fresh: Values | Failed | None = None) -> list[str]:
    """The differences between a committed snapshot and the fresh results of `source` (empty: up to date);
    ``fresh``: those results if already computed (:func:`values_or_failed`).

    A missing snapshot file is one difference (it has to be written)."""
    snapshot_path = Path(snapshot_path)
    if not snapshot_path.exists():
        return [f"{snapshot_path}: no snapshot (write it with evbook snapshot {source} -o {snapshot_path})"]
    committed = values_of(snapshot_path) if snapshot_path.suffix.lower() in SNAPSHOT_SUFFIXES else None
    if committed is None:
        raise SnapshotError(f"{snapshot_path}: a snapshot file ends in .tsv")
    return snapshot_differences(committed, values_of(source) if fresh is None else values_from(fresh), rtol)


def default_snapshot_path(source) -> Path:
    """``vehicle.values.tsv`` beside ``vehicle.yaml`` (or ``book.xlsx``)."""
    p = Path(source)
    return p.with_name(p.stem + ".values.tsv")


# --------------------------------------------------------------------------- git diff textconv
def textconv(path) -> str:
    """What ``git diff`` shows for a workbook: its snapshot; for a file that cannot be read, one line saying so.

    Never raises for a bad file (git aborts the diff when a textconv command fails).
    """
    try:
        return snapshot_text(values_of(path, data=_read_bytes(path)))
    except EvbookError as exc:
        return f"# evbook textconv: {' '.join(str(exc).split())}\n"
    except Exception as exc:          # any failure on a file from git: one line, never a traceback
        return f"# evbook textconv: {path}: cannot read the workbook ({type(exc).__name__}: " \
               f"{' '.join(str(exc).split())})\n"


def _read_bytes(path) -> bytes:
    """The file's bytes, within the limit of a workbook's size (checked before reading it all)."""
    with open_regular(Path(path), "workbook", MAX_XLSX_BYTES, error=UnreadableWorkbook) as fh:
        return fh.read(MAX_XLSX_BYTES + 1)
