"""An evbook workbook as a file: opened within the stated limits, every cell read once (:class:`Snapshot`),
and what each defined name covers (:func:`name_area`), counted before any cell is read.

:mod:`evbook.workbook.readback` reads the inputs back through it; :mod:`evbook.verify` reads the computed cells.
"""

from __future__ import annotations

import os
import re
import zipfile
from pathlib import Path
from typing import NamedTuple


from ..errors import EvbookError, InternalError, UnreadableWorkbook
from ..io.xlsx_open import load_workbook, raised_by_parser
from ..io.limits import MAX_NAME_CELLS, MAX_XLSX_BYTES, LimitExceeded, check_xlsx
from ..io.safefile import open_regular, regular_file_problem
from .addresses import SHEET_INPUTS, letter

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
            wb = Snapshot(load_workbook(io.BytesIO(data), data_only=data_only, read_only=True), data=data)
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
    check_name_cells(wb, path)
    return wb


class _SnapCell:
    __slots__ = ("coordinate", "value", "data_type", "cached")

    def __init__(self, coordinate, value, data_type, cached=None):
        self.coordinate, self.value, self.data_type = coordinate, value, data_type
        self.cached = cached          # a formula cell's cached (value, data_type), when read in one pass


_MAIN = "{http://schemas.openxmlformats.org/spreadsheetml/2006/main}"
_REL = "{http://schemas.openxmlformats.org/officeDocument/2006/relationships}"
_PKG_REL = "{http://schemas.openxmlformats.org/package/2006/relationships}"


def _part(base: str, target: str) -> str:
    """The zip member a relationship's target names, relative to the part folder ``base`` (``xl``)."""
    import posixpath

    if target.startswith("/"):
        return target.lstrip("/")
    return posixpath.normpath(posixpath.join(base, target))


_CELL_TAG, _ROW_TAG, _V_TAG, _F_TAG, _IS_TAG = (f"{_MAIN}{t}" for t in ("c", "row", "v", "f", "is"))
_PLAIN_ADDRESS = re.compile(r"^([A-Z]{1,3})([1-9][0-9]*)$")


def read_package(data: bytes, titles: list, epoch) -> dict:
    """``{title: (cells, last row, last column)}`` of the worksheets `titles`, every cell read in one pass over
    the package's XML: ``cells`` is ``{"A1": _SnapCell}`` of the non-empty cells, each with its value and data
    type as openpyxl's read-only mode gives them (a formula as its text, ``data_type`` ``f``; a number as int
    or float, or a date under a date format; shared strings; ...) and a formula cell's cached value
    (:attr:`_SnapCell.cached`) as its ``data_only`` read does. Public parts of openpyxl only (its string table,
    style sheet, formula translator and formula types); raises on a package it cannot read (a damaged file,
    or one laid out otherwise: the caller lets openpyxl read it then)."""
    import io
    import xml.etree.ElementTree as ET

    from openpyxl.packaging.manifest import Manifest
    from openpyxl.reader.strings import read_string_table
    from openpyxl.styles.stylesheet import Stylesheet
    from openpyxl.xml.constants import SHARED_STRINGS

    out: dict = {}
    with zipfile.ZipFile(io.BytesIO(data)) as zf:
        strings: list = []
        shared = Manifest.from_tree(ET.fromstring(zf.read("[Content_Types].xml"))).find(SHARED_STRINGS)
        if shared is not None:               # as openpyxl finds the string table: by content type
            with zf.open(shared.PartName[1:]) as src:
                strings = read_string_table(src)
        try:
            styles = Stylesheet.from_tree(ET.fromstring(zf.read("xl/styles.xml")))
            dates = (styles.date_formats, styles.timedelta_formats)
        except KeyError:                     # no style sheet: openpyxl's defaults, no date format
            dates = (set(), set())
        rels = {r.get("Id"): (r.get("Type", ""), r.get("Target", ""))
                for r in ET.fromstring(zf.read("xl/_rels/workbook.xml.rels")).iter(f"{_PKG_REL}Relationship")}
        parts = {}
        for sheet in ET.fromstring(zf.read("xl/workbook.xml")).iter(f"{_MAIN}sheet"):
            kind, target = rels.get(sheet.get(f"{_REL}id"), ("", ""))
            if kind.endswith("/worksheet"):
                parts[sheet.get("name")] = _part("xl", target)
        for title in titles:
            with zf.open(parts[title]) as src:
                out[title] = _read_sheet(src, strings, dates, epoch)
    return out


def _read_sheet(src, strings: list, dates: tuple, epoch) -> tuple:
    """(cells, last row, last column) of one worksheet's XML; see :func:`read_package`. Rows and cells as
    openpyxl's read-only mode yields them: a row numbered at or below one before it is skipped, within a row
    a cell right of the row's last cell is dropped and a later cell of the same column replaces an earlier."""
    import xml.etree.ElementTree as ET

    from openpyxl.utils.cell import column_index_from_string, coordinate_to_tuple, get_column_letter

    cells, max_row, max_col = {}, 0, 0
    shared_formulas: dict = {}
    row_counter, next_row = 0, 1
    columns: dict = {}
    for _, element in ET.iterparse(src):
        if element.tag != _ROW_TAG:
            continue
        r = element.get("r")
        if r is not None:
            try:
                row_counter = int(r)
            except ValueError:
                value = float(r)
                if not value.is_integer():
                    raise ValueError(f"{r} is not a valid row number") from None
                row_counter = int(value)
        else:
            row_counter += 1
        col_counter, row, ordered = 0, [], True
        for c in element:
            coordinate = c.get("r")
            if coordinate:
                m = _PLAIN_ADDRESS.match(coordinate)
                if m:
                    letters = m.group(1)
                    column = columns.get(letters) or columns.setdefault(letters, column_index_from_string(letters))
                    cell_row = int(m.group(2))
                else:
                    cell_row, column = coordinate_to_tuple(coordinate)
                    coordinate = f"{get_column_letter(column)}{cell_row}"
            else:
                cell_row, column = row_counter, col_counter + 1
                coordinate = f"{get_column_letter(column)}{cell_row}"
            ordered = ordered and column > col_counter
            col_counter = column
            row.append((cell_row, column, coordinate, _snap_cell(c, coordinate, strings, dates, epoch,
                                                                  shared_formulas)))
        if row_counter < next_row:
            element.clear()
            continue
        next_row = row_counter + 1
        if not ordered:              # as openpyxl places them: by column, up to the last cell's, the later kept
            last, kept = row[-1][1], {}
            for cell in row:
                if 1 <= cell[1] <= last:
                    kept[cell[1]] = cell
            row = [kept[column] for column in sorted(kept)]
        for cell_row, column, coordinate, snap in row:
            if snap is not None:
                cells[coordinate] = snap
                if cell_row > max_row:
                    max_row = cell_row
                if column > max_col:
                    max_col = column
        element.clear()
    return cells, max_row, max_col


def _snap_cell(c, coordinate: str, strings: list, dates: tuple, epoch, shared_formulas: dict):
    """The :class:`_SnapCell` of a ``<c>`` element (None when it holds nothing), as openpyxl's read-only mode
    reads it, with a formula's cached value."""
    data_type = c.get("t", "n")
    style_id = c.get("s", 0)
    if style_id:
        style_id = int(style_id)
    value = None if data_type == "inlineStr" else (c.findtext(_V_TAG, None) or None)
    formula = c.find(_F_TAG)
    if formula is not None:
        return _SnapCell(coordinate, _formula(formula, coordinate, shared_formulas), "f", _cached(c, strings))
    if value is not None:
        if data_type == "n":
            value = _number(value)
            if style_id in dates[0]:
                data_type, value = _date(value, style_id in dates[1], epoch, coordinate)
        elif data_type == "s":
            value = strings[int(value)]
        elif data_type == "b":
            value = bool(int(value))
        elif data_type == "str":
            data_type = "s"
        elif data_type == "d":
            from openpyxl.utils.datetime import from_ISO8601

            value = from_ISO8601(value)
    elif data_type == "inlineStr":
        child = c.find(_IS_TAG)
        if child is not None:
            from openpyxl.cell.text import Text

            data_type, value = "s", Text.from_tree(child).content
    return None if value is None else _SnapCell(coordinate, value, data_type)


def _number(text: str):
    """A number cell's value as openpyxl reads its text: an int without a point or an exponent, else a float."""
    return float(text) if ("." in text or "E" in text or "e" in text) else int(text)


def _date(value, timedelta: bool, epoch, coordinate: str) -> tuple:
    """(data type, value) of a number under a date format: a date, time or duration, or an error when out of
    the range of dates (openpyxl's warning and ``#VALUE!``)."""
    import warnings

    from openpyxl.utils.datetime import from_excel

    try:
        return "d", from_excel(value, epoch, timedelta=timedelta)
    except (OverflowError, ValueError):
        warnings.warn(f"Cell {coordinate} is marked as a date but the serial value {value} is outside the limits "
                      "for dates. The cell will be treated as an error.", stacklevel=2)
        return "e", "#VALUE!"


def _formula(f, coordinate: str, shared_formulas: dict):
    """The value openpyxl gives a formula cell: its text (``=...``), an array or data-table formula; a shared
    formula's other cells translated from its first."""
    from openpyxl.formula.translate import Translator
    from openpyxl.worksheet.formula import ArrayFormula, DataTableFormula

    kind = f.get("t")
    value = "=" + (f.text if f.text is not None else "")
    if kind == "array":
        return ArrayFormula(ref=f.get("ref"), text=value)
    if kind == "shared":
        index = f.get("si")
        if index in shared_formulas:
            return shared_formulas[index].translate_formula(coordinate)
        if value != "=":
            shared_formulas[index] = Translator(value, coordinate)
    elif kind == "dataTable":
        return DataTableFormula(**f.attrib)
    return value


def _texts(element) -> str:
    """The text of a string item (``<is>``): its ``<t>``, or its rich-text runs' ``<t>`` joined."""
    from openpyxl.cell.text import Text

    return Text.from_tree(element).content


def _cached(c, strings: list) -> tuple:
    kind, v = c.get("t", "n"), c.find(_V_TAG)
    if kind == "inlineStr":
        inline = c.find(_IS_TAG)
        return (_texts(inline) if inline is not None else None), "s"
    return _cached_value(kind, v.text if v is not None else None, strings)


def _cached_value(kind: str, text, strings: list) -> tuple:
    """(value, data type) of a formula's cached value: its ``t`` attribute and the text of its ``<v>``."""
    if text is None:
        return None, "n"
    if kind == "s":
        return strings[int(text)], "s"
    if kind == "b":
        return bool(int(text)), "b"
    if kind == "e":
        return text, "e"
    if kind in ("str", "d"):
        return text, "s"
    return (float(text) if any(ch in text for ch in ".eE") else int(text)), "n"


class _SnapSheet:
    """One sheet of a :class:`Snapshot`: its non-empty cells by coordinate."""

    _EMPTY = _SnapCell(None, None, "n")

    def __init__(self, title: str, cells: dict, max_row: int, max_col: int, defined_names=None):
        self.title, self.cells, self.max_row, self.max_column = title, cells, max_row, max_col
        #: the names scoped to this sheet (openpyxl's ``ws.defined_names``)
        self.defined_names = defined_names if defined_names is not None else {}

    def __getitem__(self, coordinate: str):
        return self.cells.get(coordinate.replace("$", "").upper(), self._EMPTY)

    def iter_rows(self, min_row=1, max_row=None, values_only=False):
        from openpyxl.utils.cell import get_column_letter

        last = self.max_row if max_row is None else max_row
        cols = [get_column_letter(c) for c in range(1, self.max_column + 1)]
        for r in range(min_row, last + 1):
            row = [self.cells.get(f"{col}{r}", _SnapCell(f"{col}{r}", None, "n")) for col in cols]
            yield tuple(c.value for c in row) if values_only else tuple(row)


def _openpyxl_cells(ws) -> tuple:
    """(cells, last row, last column) of an openpyxl read-only sheet, through its own reader (no cached values
    of formulas)."""
    from openpyxl.cell.read_only import EmptyCell

    ws.reset_dimensions()
    cells, max_row, max_col = {}, 0, 0
    for row in ws.iter_rows():
        for c in row:
            if isinstance(c, EmptyCell) or c.value is None:
                continue
            coord = c.coordinate
            cells[coord] = _SnapCell(coord, c.value, c.data_type)
            max_row, max_col = max(max_row, c.row), max(max_col, c.column)
    return cells, max_row, max_col


class Snapshot:
    """Every cell of a workbook read once (openpyxl read-only mode), with its defined names (the
    workbook's, and each sheet's own in ``ws.defined_names``); read only."""

    def __init__(self, ro_wb, data: bytes | None = None):
        self.defined_names = ro_wb.defined_names
        self.epoch = ro_wb.epoch
        self.sheetnames = list(ro_wb.sheetnames)
        self._sheets = {}
        #: True when every formula cell also holds its cached value (:attr:`_SnapCell.cached`): ``ro_wb``
        #: was opened with ``data_only=False`` and the file's bytes given, whose cells are then read in one pass
        #: over the package's XML (:func:`read_package`: formulas, values and cached values together), and
        #: ``evbook check`` need not load the file a second time
        self.has_cached_values = data is not None and not ro_wb.data_only
        try:
            sheets = None
            if self.has_cached_values:
                try:
                    sheets = read_package(data, [ws.title for ws in ro_wb.worksheets], ro_wb.epoch)
                except (KeyError, IndexError, ValueError, TypeError, AttributeError, SyntaxError, OverflowError,
                        OSError, zipfile.BadZipFile):
                    # a damaged package (ParseError is a SyntaxError) or one laid out otherwise: openpyxl's own
                    # read of it decides what it holds, and how it fails
                    self.has_cached_values = False
            for ws in ro_wb.worksheets:
                cells, max_row, max_col = sheets[ws.title] if sheets is not None else _openpyxl_cells(ws)
                self._sheets[ws.title] = _SnapSheet(ws.title, cells, max_row, max_col,
                                                    getattr(ws, "defined_names", None))
        finally:
            ro_wb.close()

    @classmethod
    def of_book(cls, book) -> Snapshot:
        """The Snapshot of a workbook rendered in memory (:func:`evbook.workbook.writer.render`, also with
        ``package=False``): every cell as reading the file xlsxwriter would write from it gives it, without
        writing or reading that file (:func:`book_cells`); the defined names as the file lists them."""
        from openpyxl.utils.datetime import CALENDAR_WINDOWS_1900
        from openpyxl.workbook.defined_name import DefinedName, DefinedNameDict

        out = cls.__new__(cls)
        out.epoch = CALENDAR_WINDOWS_1900
        out.has_cached_values = True
        out.defined_names = DefinedNameDict()
        # in the order xlsxwriter writes them (its sort key: the name, then the reference, lower case)
        for name, index, formula, hidden in sorted(book.wb.defined_names, key=lambda n: n[0].replace(
                "_xlnm.", "").lower() + "::" + n[2].lstrip("'").lower()):
            if index == -1:
                out.defined_names[name] = DefinedName(name, attr_text=formula, hidden=True if hidden else None)
        sheets = book.wb.worksheets()
        out.sheetnames = [ws.name for ws in sheets]
        out._sheets = {}
        for ws in sheets:
            cells, max_row, max_col = book_cells(book, ws)
            out._sheets[ws.name] = _SnapSheet(ws.name, cells, max_row, max_col)
        return out

    def __getitem__(self, sheet: str) -> _SnapSheet:
        return self._sheets[sheet]

    def __contains__(self, sheet: str) -> bool:
        return sheet in self._sheets

    @property
    def worksheets(self):
        return [self._sheets[n] for n in self.sheetnames if n in self._sheets]     # not a chartsheet


def book_cells(book, ws) -> tuple:
    """(cells, last row, last column) of one sheet of a rendered workbook, ``cells`` ``{"A1": _SnapCell}`` as
    :func:`read_package` reads them from the file xlsxwriter writes (xlsxwriter 3: ``worksheet._write_cell``):
    a number as its text ``%.16G`` reads back (an int without a point or an exponent), a string through the
    shared string table (control characters as ``_xHHHH_``, line ends as XML reads them, openpyxl's ``x005F_``
    removed), a formula as ``=`` and its text, its cached value as the text xlsxwriter writes for it."""
    from openpyxl.utils.datetime import CALENDAR_WINDOWS_1900
    from openpyxl.worksheet.formula import ArrayFormula
    from xlsxwriter.utility import xl_rowcol_to_cell

    table = book.wb.str_table        # after close() the strings are in string_array, by index
    strings = dict(enumerate(table.string_array or [])) or {i: text for text, i in table.string_table.items()}
    cells, max_row, max_col, dates = {}, 0, 0, {}
    for r in sorted(ws.table):
        row = ws.table[r]
        for c in sorted(row):
            cell = row[c]
            kind = type(cell).__name__
            coordinate = xl_rowcol_to_cell(r, c)
            if kind in ("Number", "Datetime"):
                value, data_type = _number(f"{cell.number:.16G}"), "n"
                fmt = _cell_format(ws, r, c, cell)
                if fmt not in dates:
                    dates[fmt] = _date_kind(fmt)
                if dates[fmt] is not None:
                    data_type, value = _date(value, dates[fmt], CALENDAR_WINDOWS_1900, coordinate)
                snap = _SnapCell(coordinate, value, data_type)
            elif kind in ("String", "RichString"):
                snap = _SnapCell(coordinate, _read_back(strings[cell.string], kind == "RichString"), "s")
            elif kind == "Formula":
                snap = _SnapCell(coordinate, "=" + _xml_text(cell.formula), "f", _book_cached(cell.value))
            elif kind == "ArrayFormula":
                snap = _SnapCell(coordinate, ArrayFormula(ref=cell.range, text="=" + _xml_text(cell.formula)), "f",
                                 _book_cached(cell.value))
            elif kind == "Boolean":
                snap = _SnapCell(coordinate, bool(int(cell.boolean)), "b")
            elif kind == "Error":
                snap = _SnapCell(coordinate, _xml_text(cell.error), "e")
            else:                    # a blank cell (formats only): no value
                continue
            cells[coordinate] = snap
            max_row, max_col = max(max_row, r + 1), max(max_col, c + 1)
    return cells, max_row, max_col


def _cell_format(ws, row: int, col: int, cell):
    """The format xlsxwriter gives a cell: its own, else its row's, else its column's (or None)."""
    if cell.format:
        return cell.format
    info = getattr(ws, "row_info", {}).get(row)
    if info is not None and getattr(info, "row_format", None):
        return info.row_format
    info = getattr(ws, "col_info", {}).get(col)
    return getattr(info, "column_format", None) if info is not None else None


def _date_kind(fmt):
    """None when a number under `fmt` reads as a number; else whether it reads as a duration (True) or a date."""
    from openpyxl.styles.numbers import builtin_format_code, is_date_format, is_timedelta_format

    code = getattr(fmt, "num_format", 0) if fmt is not None else 0
    if isinstance(code, int):
        code = builtin_format_code(code)
    if not code or not is_date_format(code):
        return None
    return bool(is_timedelta_format(code))


def _xml_text(text: str) -> str:
    """`text` as an XML parser reads it back: line ends (``\\r\\n``, ``\\r``) become ``\\n``."""
    return text.replace("\r\n", "\n").replace("\r", "\n") if "\r" in text else text


def _read_back(text: str, rich: bool) -> str:
    """A shared string as openpyxl reads it from the table xlsxwriter writes."""
    from xlsxwriter.xmlwriter import re_control_chars_1, re_control_chars_2

    if rich:                         # the runs' XML as written: their text joined
        import xml.etree.ElementTree as ET

        return _texts(ET.fromstring(f'<si xmlns="{_MAIN[1:-1]}">{text}</si>')).replace("x005F_", "")
    text = re_control_chars_2.sub(lambda m: f"_x{ord(m.group(1)):04X}_", re_control_chars_1.sub(r"_x005F\1", text))
    return _xml_text(text).replace("x005F_", "")


def _book_cached(value) -> tuple:
    """(value, data type) of a formula's cached value as read from the file: the ``t`` and ``<v>`` xlsxwriter
    writes for `value`."""
    from xlsxwriter.worksheet import FORMULA_ERROR_CODES

    if isinstance(value, bool):
        kind, text = "b", str(int(value))
    elif isinstance(value, str):
        kind = "n" if value == "" else "e" if value in FORMULA_ERROR_CODES else "str"
        text = _xml_text(value) or None
    else:
        kind, text = "n", f"{value}"
    try:
        return _cached_value(kind, text, [])
    except ValueError:               # a value the file's reader refuses (None): no cached value
        return None, "n"


#: Rows and columns of a worksheet (Excel 2007 and later).
SHEET_ROWS, SHEET_COLUMNS = 1_048_576, 16_384


class Area(NamedTuple):
    """The cells a reference covers, up to the last used row and column of its sheet (1-based)."""

    sheet: str
    first_col: int
    first_row: int
    last_col: int
    last_row: int
    text: str              # the reference as defined, e.g. ``$E$1:$E$1048576``
    whole_column: bool     # it runs from row 1 to the sheet's last row (``E:E``, ``E1:E1048576``)
    cut: bool              # it reached past the used range and was cut there

    @property
    def cells(self) -> int:
        return (self.last_col - self.first_col + 1) * (self.last_row - self.first_row + 1)

    def __str__(self):
        return f"{self.sheet}!{self.text}"


def used_extent(wb, sheet: str) -> tuple[int, int]:
    """(last row, last column) holding a cell of ``sheet`` (a Snapshot's or openpyxl's sheet)."""
    ws = wb[sheet]
    return max(ws.max_row or 0, 0), max(ws.max_column or 0, 0)


def ref_area(sheet: str, ref: str, used: tuple[int, int]) -> Area | None:
    """The :class:`Area` of an A1 reference (``C8``, ``C8:C20``, ``C:C``, ``5:5``) in a sheet whose cells
    end at ``used`` (last row, last column); None if it is no reference (``#REF!``, empty).

    Cells beyond the last used row or column are empty, and Excel treats a whole-column reference as
    its used part: the area is cut there (at least one cell remains), so what a name covers is counted
    before anything is read.
    """
    from openpyxl.utils.cell import range_boundaries

    text = (ref or "").strip()
    if not text:
        return None
    try:
        c1, r1, c2, r2 = range_boundaries(text.replace("$", ""))
    except (ValueError, TypeError, KeyError):
        return None
    if 0 in (c1, r1, c2, r2) or (c1 is None) != (c2 is None) or (r1 is None) != (r2 is None) or \
            c1 is r1 is None:                   # row 0, half a whole-column reference, or nothing
        return None
    c1, r1 = 1 if c1 is None else c1, 1 if r1 is None else r1
    c2, r2 = SHEET_COLUMNS if c2 is None else c2, SHEET_ROWS if r2 is None else r2
    if not (1 <= c1 <= c2 <= SHEET_COLUMNS and 1 <= r1 <= r2 <= SHEET_ROWS):
        return None
    whole = r1 == 1 and r2 == SHEET_ROWS
    last_row, last_col = max(used[0], r1), max(used[1], c1)
    cut = r2 > last_row or c2 > last_col
    return Area(sheet, c1, r1, min(c2, last_col), min(r2, last_row), text, whole, cut)


def name_area(wb, name) -> Area | None:
    """The :class:`Area` of a workbook-level defined name: one reference to one sheet; None if the name is
    missing, a formula or a constant, ``#REF!``, a union of references, or on a sheet that is not there."""
    if name not in wb.defined_names:
        return None
    try:
        dests = list(wb.defined_names[name].destinations)
    except Exception:
        return None
    if len(dests) != 1:
        return None
    sheet, ref = dests[0]
    if sheet not in wb.sheetnames:
        return None
    return ref_area(sheet, ref, used_extent(wb, sheet))


def name_ref(wb, name):
    """``(sheet, first_col, first_row, last_row)`` of a defined name (its first column; a whole column
    cut at the sheet's last used row), or None if missing/broken (also a whole row: no column)."""
    area = name_area(wb, name)
    if area is None or not any(ch.isalpha() for ch in area.text):
        return None
    return area.sheet, letter(area.first_col - 1), area.first_row, area.last_row


def check_name_cells(wb, path):
    """Refuse a workbook whose defined names together cover more than :data:`MAX_NAME_CELLS` cells.

    Counted from each reference and the used range of its sheet, before any cell is read: a name that
    Excel's Name Manager points at whole columns of a sheet used down to its last row would otherwise
    make every reader materialise a million cells per name.
    """
    total = 0
    names = list(wb.defined_names.items())
    for ws in getattr(wb, "worksheets", ()):
        names += list(getattr(ws, "defined_names", {}).items())
    used: dict = {}
    for name, dn in names:
        try:
            dests = list(dn.destinations)
        except Exception:
            continue
        for sheet, ref in dests:
            if sheet not in wb.sheetnames:
                continue
            if sheet not in used:
                used[sheet] = used_extent(wb, sheet)
            area = ref_area(sheet, ref, used[sheet])
            if area is None:
                continue
            total += area.cells
            if total > MAX_NAME_CELLS:
                raise LimitExceeded(f"{path}: defined name {name} covers {area} ({area.cells:,} cells up to the last "
                                    f"used cell of {sheet}); the defined names cover more than {MAX_NAME_CELLS:,} "
                                    "cells, the limit of a workbook (point the name at the cells it is for)")
    return total
