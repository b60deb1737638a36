"""Test helper: what an .xlsx file holds, read from its XML parts (public file format, no library internals)."""

from __future__ import annotations

import posixpath
import zipfile
import xml.etree.ElementTree as ET

NS = {
    "m": "http://schemas.openxmlformats.org/spreadsheetml/2006/main",
    "r": "http://schemas.openxmlformats.org/officeDocument/2006/relationships",
    "rel": "http://schemas.openxmlformats.org/package/2006/relationships",
    "xdr": "http://schemas.openxmlformats.org/drawingml/2006/spreadsheetDrawing",
    "c": "http://schemas.openxmlformats.org/drawingml/2006/chart",
}
R_ID = "{%s}id" % NS["r"]


def _rels(z, part):
    folder, name = posixpath.split(part)
    path = posixpath.join(folder, "_rels", name + ".rels")
    if path not in z.namelist():
        return {}
    root = ET.fromstring(z.read(path))
    return {r.get("Id"): posixpath.normpath(posixpath.join(folder, r.get("Target")))
            for r in root.findall("rel:Relationship", NS)}


def charts_on_sheet(path, sheet: str) -> int:
    """Number of charts drawn on ``sheet`` of the workbook at ``path``."""
    with zipfile.ZipFile(path) as z:
        book = ET.fromstring(z.read("xl/workbook.xml"))
        book_rels = _rels(z, "xl/workbook.xml")
        part = next(book_rels[s.get(R_ID)] for s in book.find("m:sheets", NS) if s.get("name") == sheet)
        sheet_rels = _rels(z, part)
        count = 0
        for drawing in ET.fromstring(z.read(part)).findall("m:drawing", NS):
            dpart = sheet_rels[drawing.get(R_ID)]
            count += len(ET.fromstring(z.read(dpart)).findall(".//c:chart", NS))
        return count


def named_values(path) -> dict:
    """The cached value of every single-cell defined name of the workbook at ``path`` (openpyxl, data only)."""
    import openpyxl

    from evbook.verify.engines import defined_names

    wb = openpyxl.load_workbook(path, data_only=True)
    return {n: wb[s][c.replace("$", "")].value for n, (s, c) in defined_names(path).items() if ":" not in c}


def formulas_of(path):
    """What a rule over formula texts needs, from one read of the file's XML parts (a tenth of openpyxl's time):
    ``({(sheet, "A1"): "=text"}, {(sheet, "A1") of the array formulas}, {name: "'Sheet'!$A$1:$A$9"})``.
    xlsxwriter writes each formula in full in its cell (no shared formulas), text XML-unescaped by ElementTree."""
    with zipfile.ZipFile(path) as z:
        book = ET.fromstring(z.read("xl/workbook.xml"))
        book_rels = _rels(z, "xl/workbook.xml")
        formulas, arrays = {}, set()
        for s in book.find("m:sheets", NS):
            sheet = s.get("name")
            root = ET.fromstring(z.read(book_rels[s.get(R_ID)]))
            for c in root.iter(f"{{{NS['m']}}}c"):
                f = c.find("m:f", NS)
                if f is not None and f.text:
                    formulas[(sheet, c.get("r"))] = "=" + f.text
                    if f.get("t") == "array":
                        arrays.add((sheet, c.get("r")))
        names = {d.get("name"): d.text for d in book.iter(f"{{{NS['m']}}}definedName")
                 if d.get("localSheetId") is None and not d.get("name", "").startswith("_xlnm.")}
    return formulas, arrays, names
