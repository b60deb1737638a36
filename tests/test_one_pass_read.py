"""The one-pass reader of a workbook (evbook.workbook.book_file.Snapshot): every cell's value and type as
openpyxl's own read-only reader gives them, and each formula's cached value as its data_only read does, on the
F-150 as evbook writes it, as Excel re-serialises it (shared formulas, inline strings, 15-digit values, ...), as
openpyxl saves it (no cached values), and on sheets whose XML openpyxl reads in its own way (cells out of order,
repeated, without an address; rows out of order; dates; inline and rich text)."""

from __future__ import annotations

import io
import zipfile

import pytest
import xlsxwriter
from openpyxl.utils.cell import coordinate_to_tuple

from _excel_emul import TRANSFORMS, excel_resave, openpyxl_resave
from evbook.io.xlsx_open import load_workbook
from evbook.workbook.book_file import Snapshot
from vehicles import TEMPLATE


def _plain(v):
    """A cell's value to compare: an array or data-table formula by its attributes."""
    if type(v).__name__ in ("ArrayFormula", "DataTableFormula"):
        return (type(v).__name__, dict(v))
    return v


def _openpyxl(data: bytes) -> dict:
    """{sheet: [(coordinate, value, type)]} of every non-empty cell, read by openpyxl (read-only, formulas)."""
    from openpyxl.cell.read_only import EmptyCell

    wb = load_workbook(io.BytesIO(data), read_only=True)
    out = {}
    for ws in wb.worksheets:
        ws.reset_dimensions()
        out[ws.title] = [(c.coordinate, _plain(c.value), c.data_type) for row in ws.iter_rows() for c in row
                         if not isinstance(c, EmptyCell) and c.value is not None]
    wb.close()
    return out


def _cached(data: bytes) -> dict:
    """{sheet: {coordinate: (value, type)}} of the formula cells, by openpyxl's data_only read."""
    from openpyxl.cell.read_only import EmptyCell

    formulas = {s: {c for c, _, t in cells if t == "f"} for s, cells in _openpyxl(data).items()}
    wb = load_workbook(io.BytesIO(data), read_only=True, data_only=True)
    out = {}
    for ws in wb.worksheets:
        ws.reset_dimensions()
        out[ws.title] = {c.coordinate: (c.value, "e" if c.data_type == "e" else c.data_type)
                         for row in ws.iter_rows() for c in row
                         if not isinstance(c, EmptyCell) and c.coordinate in formulas[ws.title]}
    wb.close()
    return out


def _one_pass(data: bytes) -> Snapshot:
    wb = Snapshot(load_workbook(io.BytesIO(data), read_only=True), data=data)
    assert wb.has_cached_values          # read in one pass, not by openpyxl's reader
    return wb


def assert_same_as_openpyxl(data: bytes, cached: bool = True) -> int:
    wb, expected = _one_pass(data), _openpyxl(data)
    n = 0
    for title, cells in expected.items():
        ws = wb[title]
        got = [(c.coordinate, _plain(c.value), c.data_type) for c in ws.cells.values()]
        assert got == cells, title
        rows_cols = [coordinate_to_tuple(c) for c, *_ in cells]
        assert (ws.max_row, ws.max_column) == (max([r for r, _ in rows_cols], default=0),
                                               max([c for _, c in rows_cols], default=0))
        n += len(got)
    if cached:
        for title, values in _cached(data).items():
            for coord, (value, _kind) in values.items():
                got_value, _ = wb[title][coord].cached
                if value is None:
                    assert got_value is None, (title, coord)
                    continue
                assert got_value == value and type(got_value) is type(value), (title, coord, got_value, value)
    return n


@pytest.fixture(scope="module")
def f150(_template_book):
    """The F-150 template's workbook, built once for the run (tests/conftest.py); read only."""
    return _template_book


def test_the_f150_as_evbook_writes_it(f150):
    assert assert_same_as_openpyxl(f150.read_bytes()) > 20000


@pytest.mark.parametrize("transform", [*TRANSFORMS, "all"])
def test_the_f150_as_excel_saves_it(f150, tmp_path, transform):
    book = excel_resave(f150, tmp_path / "excel.xlsx", TRANSFORMS if transform == "all" else (transform,))
    assert assert_same_as_openpyxl(book.read_bytes()) > 20000


def test_the_f150_as_openpyxl_saves_it(f150, tmp_path):
    book = openpyxl_resave(f150, tmp_path / "openpyxl.xlsx")
    assert assert_same_as_openpyxl(book.read_bytes(), cached=False) > 20000


def _with_sheet_xml(sheet_data: str, styles: bool = True) -> bytes:
    """A workbook of one sheet ``S`` whose ``<sheetData>`` is `sheet_data` (style 1: a date, 2: a duration)."""
    buf = io.BytesIO()
    wb = xlsxwriter.Workbook(buf, {"in_memory": True})
    ws = wb.add_worksheet("S")
    ws.write_number("A1", 1)
    ws.write_number("A2", 2, wb.add_format({"num_format": "yyyy-mm-dd"}))
    ws.write_number("A3", 3, wb.add_format({"num_format": "[h]:mm:ss"}))
    ws.write_string("A4", "shared")
    wb.close()
    out = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(buf.getvalue())) as src, zipfile.ZipFile(out, "w") as dst:
        for info in src.infolist():
            body = src.read(info.filename)
            if info.filename == "xl/worksheets/sheet1.xml":
                text = body.decode()
                start, end = text.index("<sheetData>"), text.index("</sheetData>") + len("</sheetData>")
                body = (text[:start] + f"<sheetData>{sheet_data}</sheetData>" + text[end:]).encode()
            dst.writestr(info, body)
    return out.getvalue()


SHEETS = {
    "cells out of order and repeated": '<row r="1"><c r="C1"><v>3</v></c><c r="A1"><v>1</v></c><c r="B1"><v>2</v>'
                                       '</c><c r="B1" t="s"><v>0</v></c></row>',
    "a later empty cell of the same column": '<row r="1"><c r="A1"><v>1</v></c><c r="A1"/><c r="B1"><v>2</v></c></row>',
    "cells and rows without an address": '<row><c><v>1</v></c><c t="b"><v>1</v></c></row><row><c t="str"><v>x</v>'
                                         '</c></row><row r="5"><c><v>5</v></c><c r="D5"><v>4</v></c><c><v>6</v></c>'
                                         '</row>',
    "rows out of order": '<row r="3"><c r="A3"><v>3</v></c></row><row r="2"><c r="A2"><v>2</v></c></row>'
                         '<row r="3"><c r="B3"><v>9</v></c></row><row r="4.0"><c r="A4"><v>4</v></c></row>',
    "a cell of another row": '<row r="1"><c r="A7"><v>7</v></c></row><row r="2"><c r="A2"><v>2</v></c></row>',
    "an address with a leading zero": '<row r="1"><c r="B1"><v>1</v></c><c r="C01"><v>2</v></c></row>',
    "dates, durations, errors, types": '<row r="1"><c r="A1" s="1"><v>45000.5</v></c><c r="B1" s="2"><v>1.25</v>'
                                       '</c><c r="C1" s="1"><v>0.25</v></c><c r="D1" t="e"><v>#N/A</v></c>'
                                       '<c r="E1" t="d"><v>2024-01-02T03:04:05</v></c><c r="F1"><v>1E3</v></c>'
                                       '<c r="G1"><v>-0</v></c><c r="H1" t="b"><v>0</v></c><c r="I1" s=""><v>2</v>'
                                       '</c></row>',
    "inline and rich text": '<row r="1"><c r="A1" t="inlineStr"><is><t>plain</t></is></c><c r="B1" t="inlineStr">'
                            '<is><r><t>ri</t></r><r><rPr><b/></rPr><t>ch</t></r></is></c><c r="C1" t="inlineStr"/>'
                            '<c r="D1" t="s"><v>0</v></c></row>',
    "formulas: shared, array, empty, cached": '<row r="1"><c r="A1"><f t="shared" ref="A1:A3" si="0">B1*2</f><v>2</v>'
                                              '</c><c r="B1"><f t="array" ref="B1:B2">{1;2}</f><v>1</v></c>'
                                              '<c r="C1" t="str"><f>"a"&amp;"b"</f><v>ab</v></c><c r="D1" t="e"><f>1/0'
                                              '</f><v>#DIV/0!</v></c><c r="E1" t="b"><f>TRUE</f><v>1</v></c>'
                                              '<c r="F1"><f></f></c><c r="G1" t="s"><f>A4</f><v>0</v></c></row>'
                                              '<row r="2"><c r="A2"><f t="shared" si="0"/><v>4</v></c></row>'
                                              '<row r="3"><c r="A3"><f t="shared" si="0"/></c></row>',
}


@pytest.mark.parametrize("case", SHEETS)
def test_sheets_openpyxl_reads_in_its_own_way(case):
    assert assert_same_as_openpyxl(_with_sheet_xml(SHEETS[case])) > 0


def test_a_cell_openpyxl_cannot_read_fails_as_in_openpyxl():
    data = _with_sheet_xml('<row r="1"><c r="$B$1"><v>1</v></c></row>')
    with pytest.raises(ValueError) as theirs:
        _openpyxl(data)
    with pytest.raises(ValueError) as ours:
        Snapshot(load_workbook(io.BytesIO(data), read_only=True), data=data)
    assert str(ours.value) == str(theirs.value)


def test_a_package_the_one_pass_cannot_read_is_read_by_openpyxl(monkeypatch):
    """A package laid out otherwise (another path of the workbook part, say): openpyxl's reader reads it, and the
    cached values come from its data_only read (verify.cells.read_cells)."""
    from evbook.workbook import book_file

    data = _with_sheet_xml(SHEETS["cells out of order and repeated"])

    def laid_out_otherwise(*args):
        raise KeyError("xl/workbook.xml")

    monkeypatch.setattr(book_file, "read_package", laid_out_otherwise)
    wb = Snapshot(load_workbook(io.BytesIO(data), read_only=True), data=data)
    assert not wb.has_cached_values
    assert [(c.coordinate, c.value, c.data_type) for c in wb["S"].cells.values()] == _openpyxl(data)["S"]


# --------------------------------------------------------------------------
# A rendered workbook read as its file reads (what evbook snapshot reads for a vehicle file)
# --------------------------------------------------------------------------


def _cells(wb: Snapshot) -> dict:
    return {title: [(c.coordinate, _plain(c.value), type(c.value), c.data_type, c.cached)
                    for c in wb[title].cells.values()] + [(wb[title].max_row, wb[title].max_column)]
            for title in wb.sheetnames}


@pytest.mark.parametrize("template", ["f150", "f150-tesla-modules", "env200-leaf-modules", "text"])
def test_a_rendered_book_reads_as_its_file(tmp_path, template):
    """Snapshot.of_book gives, cell by cell (value, its Python type, data type, cached value), sheet by sheet
    and name by name, what the one pass reads from the file xlsxwriter writes from the same book."""
    import yaml

    from evbook.io.loader import load
    from evbook.model.pipeline import compute_models
    from evbook.workbook.writer import render

    path = TEMPLATE.parent / f"{template}.yaml"
    if template == "text":       # the texts XML and openpyxl's string table treat in their own ways
        data = yaml.safe_load(TEMPLATE.read_text())
        data["name"] = 'F-150 & <b> "q" \u00e9\u4e2d x005F_ trailing '
        data["notes"] = "notes with x005F_ and \u00e9\u4e2d & <b>\nsecond line"
        path = tmp_path / "text.yaml"
        path.write_text(yaml.safe_dump(data, allow_unicode=True))
    inputs = load(path)
    models = compute_models(inputs)
    data, _ = render(inputs, models)
    _, book = render(inputs, models, package=False, layout=False)
    from_file, from_book = _one_pass(data), Snapshot.of_book(book)
    assert from_book.sheetnames == from_file.sheetnames
    assert [(n, d.attr_text, d.hidden) for n, d in from_book.defined_names.items()] == \
           [(n, d.attr_text, d.hidden) for n, d in from_file.defined_names.items()]
    assert _cells(from_book) == _cells(from_file)
