"""Read the inputs back from an evbook workbook.

An engineer edits the yellow cells of the Inputs sheet (value and, for a
rebuild, unit). :func:`read_inputs` finds every input by its defined name
(the SI cell), reads the value and unit as typed from the same row (the
columns of :data:`evbook.workbook.layout.INPUTS`), and validates them with the same loader as a YAML file, so a bad cell
gets the same one-line error, naming the cell and the YAML key.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import numpy as np

from ..errors import EvbookError, InputError, InternalError, UnreadableWorkbook
from ..io.xlsx_open import load_workbook, raised_by_parser
from ..io.limits import MAX_XLSX_BYTES, LimitExceeded, check_xlsx
from ..io.safefile import open_regular, regular_file_problem
from ..io import inputs as inputs_mod
from ..io.cycle_data import BUNDLED
from ..io.inputs import format_number
from ..io.loader import from_data
from .layout import CYCLES, INPUTS, MOTOR_TABLE, SHEET_CYCLES, SHEET_INPUTS, cell, letter
from .sheets.studies import read_definitions

_CELL = re.compile(r"^\$?([A-Z]+)\$?(\d+)(?::\$?([A-Z]+)\$?(\d+))?$")


def open_workbook(path, data_only=False, data: bytes | None = None, snapshot: bool = False):
    """Open an .xlsx with openpyxl, or raise UnreadableWorkbook with one clear line.

    ``snapshot=True``: read every cell once in openpyxl's read-only mode (about
    four times faster than a normal load: no charts, images or styles are
    parsed) into a :class:`Snapshot`, which answers what the readers here
    use (sheet names, defined names, ``wb[sheet]["A1"].value``,
    ``iter_rows``); it cannot be saved.

    The file must be a regular file within the stated limits, checked from its
    zip directory before openpyxl parses anything
    (:func:`evbook.io.limits.check_xlsx`). ``data``: the file's bytes, if
    already read (then ``path`` only names it). Never save a workbook opened
    with ``data_only=True``: its formulas are gone.
    """
    import io

    path = Path(path)
    if data is None:
        if not os.path.lexists(path):
            raise UnreadableWorkbook(f"{path}: no such file")
        if path.is_dir():
            raise UnreadableWorkbook(f"{path}: is a folder, not a workbook")
        problem = regular_file_problem(path)
        if problem:
            raise UnreadableWorkbook(f"{path}: {problem}")
        with open_regular(path, "workbook", MAX_XLSX_BYTES, error=UnreadableWorkbook) as fh:
            data = fh.read(MAX_XLSX_BYTES + 1)
    check_xlsx(path, data)
    try:
        if snapshot:
            wb = Snapshot(load_workbook(io.BytesIO(data), data_only=data_only, read_only=True))
        else:
            wb = load_workbook(io.BytesIO(data), data_only=data_only)
    except MemoryError:
        raise LimitExceeded(f"{path}: the workbook does not fit in memory") from None
    except EvbookError:
        raise
    except Exception as exc:  # openpyxl raises many kinds for damaged files
        if not raised_by_parser(exc):      # evbook's own code failed on what openpyxl read: a bug
            detail = " ".join(str(exc).split())
            raise InternalError(f"{path}: internal error of evbook while reading the workbook "
                                f"({type(exc).__name__}: {detail}); please report it with the file") from exc
        raise UnreadableWorkbook(f"{path}: cannot read the workbook ({type(exc).__name__}: {exc})".splitlines()[0]) \
            from None
    if "checks_master" not in wb.defined_names or SHEET_INPUTS not in wb.sheetnames:
        raise UnreadableWorkbook(f"{path}: not an evbook workbook (no Inputs sheet or checks_master name)")
    return wb


class _SnapCell:
    __slots__ = ("coordinate", "value", "data_type", "cached")

    def __init__(self, coordinate, value, data_type, cached=None):
        self.coordinate, self.value, self.data_type = coordinate, value, data_type
        self.cached = cached          # a formula cell's cached (value, data_type), when read in one pass


def _both_parser():
    """openpyxl's sheet parser, made to keep a formula cell's cached value beside its formula.

    openpyxl reads either the formulas or the cached values of a workbook (``data_only``); this parser
    parses each formula cell a second time as ``data_only`` would, so one pass over the XML gives both.
    """
    from openpyxl.worksheet._reader import WorkSheetParser

    class BothParser(WorkSheetParser):
        def parse_cell(self, element):
            cell = super().parse_cell(element)
            if cell["data_type"] == "f":
                counter, self.data_only = self.col_counter, True
                try:
                    cached = super().parse_cell(element)
                finally:
                    self.data_only, self.col_counter = False, counter
                cell["cached"] = (cached["value"], cached["data_type"])
            return cell

    return BothParser


def _read_sheet_once(ro_wb, ws, parser_class):
    """{coordinate: _SnapCell} of a read-only sheet, formulas with their cached values (one parse)."""
    from openpyxl.utils.cell import get_column_letter

    cells, max_row, max_col = {}, 0, 0
    with ro_wb._archive.open(ws._worksheet_path) as src:
        parser = parser_class(src, ws._shared_strings, data_only=False, epoch=ro_wb.epoch,
                              date_formats=ro_wb._date_formats, timedelta_formats=ro_wb._timedelta_formats)
        for _, row in parser.parse():
            for c in row:
                if c["value"] is None:
                    continue
                coord = f"{get_column_letter(c['column'])}{c['row']}"
                cells[coord] = _SnapCell(coord, c["value"], c["data_type"], c.get("cached"))
                max_row, max_col = max(max_row, c["row"]), max(max_col, c["column"])
    return cells, max_row, max_col


class _SnapSheet:
    """One sheet of a :class:`Snapshot`: its non-empty cells by coordinate."""

    _EMPTY = _SnapCell(None, None, "n")

    def __init__(self, title: str, cells: dict, max_row: int, max_col: int):
        self.title, self.cells, self.max_row, self.max_column = title, cells, max_row, max_col

    def __getitem__(self, coordinate: str):
        return self.cells.get(coordinate.replace("$", "").upper(), self._EMPTY)

    def iter_rows(self, min_row=1, max_row=None, values_only=False):
        from openpyxl.utils.cell import get_column_letter

        last = self.max_row if max_row is None else max_row
        cols = [get_column_letter(c) for c in range(1, self.max_column + 1)]
        for r in range(min_row, last + 1):
            row = [self.cells.get(f"{col}{r}", _SnapCell(f"{col}{r}", None, "n")) for col in cols]
            yield tuple(c.value for c in row) if values_only else tuple(row)


class Snapshot:
    """Every cell of a workbook read once (openpyxl read-only mode), with its defined names; read only."""

    def __init__(self, ro_wb):
        from openpyxl.cell.read_only import EmptyCell

        self.defined_names = ro_wb.defined_names
        self.epoch = ro_wb.epoch
        self.sheetnames = list(ro_wb.sheetnames)
        self._sheets = {}
        #: True when every formula cell also holds its cached value (:attr:`_SnapCell.cached`): the sheets
        #: were parsed once for both (``ro_wb`` opened with ``data_only=False``), and ``evbook check``
        #: need not read the file a second time
        self.has_cached_values = False
        try:
            parser_class = None
            if not ro_wb.data_only:
                try:
                    parser_class = _both_parser()
                except ImportError:                        # another openpyxl: read as openpyxl does
                    parser_class = None
            for ws in ro_wb.worksheets:
                if parser_class is not None:
                    try:
                        cells, max_row, max_col = _read_sheet_once(ro_wb, ws, parser_class)
                    except AttributeError:                 # another openpyxl's internals: read as it does
                        parser_class = None
                if parser_class is None:
                    cells, max_row, max_col = {}, 0, 0
                    for row in ws.iter_rows():
                        for c in row:
                            if isinstance(c, EmptyCell) or c.value is None:
                                continue
                            cells[c.coordinate] = _SnapCell(c.coordinate, c.value, c.data_type)
                            max_row, max_col = max(max_row, c.row), max(max_col, c.column)
                self._sheets[ws.title] = _SnapSheet(ws.title, cells, max_row, max_col)
            self.has_cached_values = parser_class is not None
        finally:
            ro_wb.close()

    def __getitem__(self, sheet: str) -> _SnapSheet:
        return self._sheets[sheet]

    def __contains__(self, sheet: str) -> bool:
        return sheet in self._sheets

    @property
    def worksheets(self):
        return [self._sheets[n] for n in self.sheetnames]


def name_ref(wb, name):
    """``(sheet, first_col, first_row, last_row)`` of a defined name, or None if missing/broken."""
    if name not in wb.defined_names:
        return None
    try:
        dests = list(wb.defined_names[name].destinations)
    except Exception:
        return None
    if len(dests) != 1:
        return None
    sheet, ref = dests[0]
    m = _CELL.match(ref or "")
    if sheet not in wb.sheetnames or not m:
        return None
    col, row, _, row2 = m.groups()
    return sheet, col, int(row), int(row2 or row)



def read_raw(wb, source: str):
    """The workbook's inputs as input-file data, and {key path: cell} for messages.

    Returns ``(data, cells)``; ``data`` has the shape of a parsed YAML file.
    """
    cells: dict = {}
    data: dict = {}

    value_col, unit_col = letter(INPUTS.value), letter(INPUTS.unit)

    def text_of(name):
        ref = name_ref(wb, name)
        if ref is None:
            return None
        sheet, col, row, _ = ref
        return wb[sheet][f"{col}{row}"].value

    data["name"] = text_of("evbook_name")
    ref = name_ref(wb, "evbook_name")
    if ref is not None:
        cells[("name",)] = f"{ref[0]}!{ref[1]}{ref[2]}"
    notes = text_of("evbook_notes")
    if notes is not None:
        data["notes"] = notes
    fields = list(inputs_mod.FIELDS) + list(inputs_mod.STUDY_FIELDS)
    for f in fields:
        ref = name_ref(wb, f.name)
        if ref is None:
            if f.required and f.path[0] != "studies":
                raise InputError(f.key, f"defined name {f.name} is missing or broken", source=source)
            continue
        sheet, _, row, _ = ref
        value = wb[sheet][f"{value_col}{row}"].value
        unit = wb[sheet][f"{unit_col}{row}"].value
        where = f"{sheet}!{value_col}{row}"
        cells[f.path] = where
        if value is None or (isinstance(value, str) and not value.strip()):
            raise InputError(f.key, "the input cell is empty", line=where, source=source)
        node = data
        for part in f.path[:-1]:
            node = node.setdefault(part, {})
        if f.dimension in ("number", "count", "choice"):
            node[f.path[-1]] = value
        else:
            node[f.path[-1]] = f"{format_number(value)} {unit or ''}".strip() if not isinstance(value, bool) else value
    ranges = []
    k = 1
    while (ref := name_ref(wb, f"studies_fig2_range_{k}")) is not None:
        sheet, _, row, _ = ref
        value, unit = wb[sheet][f"{value_col}{row}"].value, wb[sheet][f"{unit_col}{row}"].value
        cells[("studies", "fig2", "ranges", f"[{k - 1}]")] = f"{sheet}!{value_col}{row}"
        if value is None:
            raise InputError(f"studies.fig2.ranges[{k - 1}]", "the input cell is empty", line=f"{sheet}!{value_col}{row}",
                             source=source)
        ranges.append(f"{format_number(value)} {unit or ''}".strip())
        k += 1
    if ranges:
        data.setdefault("studies", {}).setdefault("fig2", {})["ranges"] = ranges
    def value_of(name):
        ref = name_ref(wb, name)
        if ref is None:
            return None
        sheet, col, row, _ = ref
        return wb[sheet][f"{value_col}{row}"].value, wb[sheet][f"{unit_col}{row}"].value

    extra = read_definitions(wb, value_of)
    if extra:
        data.setdefault("studies", {}).update(extra)
    motor = _read_motor(wb, cells)
    if motor is not None:
        data["motor"] = motor
    spec = text_of("powertrain_spec")
    if spec is not None:                        # issue-12 blocks, kept as text (sheets/acceleration.py)
        try:
            blocks = json.loads(spec)
        except (TypeError, ValueError):
            raise InputError("powertrain_spec", "the cell is not the text evbook wrote (JSON of the motor "
                                                "and acceleration blocks); rebuild from the YAML file",
                             source=source) from None
        for key, block in blocks.items():
            if key == "acceleration":
                data.setdefault("requirements", {})["acceleration"] = block
            else:
                data[key] = block
    cycles, range_cycle = _read_cycles(wb, text_of)
    if cycles:
        data["cycles"] = cycles
        cells[("cycles",)] = f"{SHEET_CYCLES}!{cell(CYCLES.list_row, CYCLES.list_col)}"
    if range_cycle:
        data.setdefault("requirements", {})["range_cycle"] = range_cycle
        cells[("requirements", "range_cycle")] = f"{SHEET_CYCLES}!{cell(CYCLES.list_row, CYCLES.range_cycle_col)}"
    return data, cells


def _read_cycles(wb, text_of):
    """The cycles: list (bundled names; other traces inline, from the data columns) and the range cycle."""
    listed = text_of("cycles_list")
    if not listed:
        return [], None
    out = []
    for cid in [x.strip() for x in str(listed).split(",") if x.strip()]:
        spec = text_of(f"cycle_{cid}_spec")
        if spec in BUNDLED and spec == cid:
            out.append(spec)
            continue
        columns = []
        for suffix in ("t", "v"):            # samples 0..n-2 (name *0) and 1..n-1 (name *1)
            ref0, ref1 = name_ref(wb, f"cycle_{cid}_{suffix}0"), name_ref(wb, f"cycle_{cid}_{suffix}1")
            if ref0 is None or ref1 is None:
                raise InputError("cycles", f"defined names cycle_{cid}_{suffix}0/1 are missing or broken")
            sheet, col, first, _ = ref0
            columns.append([wb[sheet][f"{col}{r}"].value for r in range(first, ref1[3] + 1)])
        out.append({"name": cid, "time_s": columns[0], "speed_mps": columns[1], "source": spec or "inline"})
    return out, (text_of("cycles_range_cycle") or None)


def _read_motor(wb, cells):
    refs = [name_ref(wb, n) for n in ("motor_speed", "motor_torque", "motor_efficiency")]
    if all(r is None for r in refs):
        return None
    if any(r is None for r in refs):
        raise InputError("motor.curve", "the defined names motor_speed, motor_torque, motor_efficiency are "
                                        "missing or broken")
    sheet, _, first, last = refs[0]
    ws = wb[sheet]
    rows = []
    speed, torque, eff = (letter(c) for c in (MOTOR_TABLE.speed, MOTOR_TABLE.torque, MOTOR_TABLE.efficiency))
    for i, row in enumerate(range(first, last + 1)):
        rows.append([ws[f"{speed}{row}"].value, ws[f"{torque}{row}"].value, ws[f"{eff}{row}"].value])
        cells[("motor", "curve", f"[{i}]")] = f"{sheet}!{speed}{row}:{eff}{row}"
    cells[("motor", "curve")] = f"{sheet}!{speed}{first}:{eff}{last}"
    motor = {}
    desc_ref = name_ref(wb, "motor_description")
    if desc_ref is not None:
        motor["description"] = wb[desc_ref[0]][f"{desc_ref[1]}{desc_ref[2]}"].value
    for key in ("speed_unit", "torque_unit"):
        ref = name_ref(wb, f"motor_{key}")
        if ref is None:
            raise InputError(f"motor.{key}", f"defined name motor_{key} is missing or broken")
        motor[key] = wb[ref[0]][f"{ref[1]}{ref[2]}"].value
        cells[("motor", key)] = f"{ref[0]}!{ref[1]}{ref[2]}"
    motor["curve"] = rows
    return motor


def read_inputs(path, wb=None, data: bytes | None = None) -> inputs_mod.Inputs:
    """Validated inputs of an evbook workbook, as they now stand in its cells.

    Raises
    ------
    UnreadableWorkbook
        The file is not a readable evbook workbook.
    InputError
        An input cell holds text or an invalid value (named by cell and key).
    """
    path = Path(path)
    if wb is None:
        wb = open_workbook(path, data=data, snapshot=True)      # read-only, one pass: no charts, no styles
    raw, cells = read_raw(wb, path.name)
    return from_data(raw, cells, source=path.name)


def input_differences(a: inputs_mod.Inputs, b: inputs_mod.Inputs) -> list:
    """Keys whose values or units differ between two sets of inputs (as typed)."""
    out = []
    if a.name != b.name:
        out.append("name")
    if (a.notes or None) != (b.notes or None):
        out.append("notes")
    ta = {it.field.key: (it.value, it.unit) for it in a.all_items()}
    tb = {it.field.key: (it.value, it.unit) for it in b.all_items()}
    for key in list(ta) + [k for k in tb if k not in ta]:
        if ta.get(key) != tb.get(key):
            out.append(key)
    if [c.name for c in a.cycles] != [c.name for c in b.cycles] or not all(
            np.array_equal(x.time, y.time) and np.array_equal(x.speed, y.speed) for x, y in zip(a.cycles, b.cycles)):
        out.append("cycles")
    if a.range_cycle != b.range_cycle:
        out.append("requirements.range_cycle")
    ma, mb = a.motor, b.motor
    if (ma is None) != (mb is None):
        out.append("motor")
    elif ma is not None:
        for attr in ("speed_unit", "torque_unit", "rows", "description"):
            if getattr(ma, attr) != getattr(mb, attr):
                out.append(f"motor.{'curve' if attr == 'rows' else attr}")
    pa, pb = a.powertrain_blocks, b.powertrain_blocks          # issue-12 blocks, as given
    for key in sorted(set(pa) | set(pb)):
        if json.dumps(pa.get(key), sort_keys=True) != json.dumps(pb.get(key), sort_keys=True):
            out.append("requirements.acceleration" if key == "acceleration" else key)
    return out
