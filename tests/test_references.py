"""The cells a formula refers to, as ``evbook check`` finds them to skip what depends on an edited cell: read from
the formula's shape (xleval's references, the shape's names), against an independent reading of every formula of
every template and test vehicle with the formula tokenizer (openpyxl's, through evbook's token normaliser)."""

from __future__ import annotations

import pytest
from openpyxl.utils.cell import get_column_letter, range_boundaries

from evbook.verify.cells import formula_cells
from evbook.verify.check import _dependents_of, _referenced_cells
from evbook.verify.engines import defined_names
from evbook.verify.xleval import shape_of
from evbook.workbook.formula_meaning import formula_tokens


def _by_tokens(text: str, sheet: str, names: dict) -> set:
    """The reference reading of the tokenizer: every name token's cells, every cell of each reference token (a
    range above 5,000 cells, a whole column or row left out)."""
    out = set()
    for t in formula_tokens(text, sheet):
        if t.kind == "name":
            out.update(names.get(t.value, ()))
        elif t.kind == "ref":
            sh, _, ref = t.value.rpartition("!")
            try:
                c1, r1, c2, r2 = range_boundaries(ref)
            except ValueError:
                continue
            if None in (c1, r1, c2, r2) or (r2 - r1 + 1) * (c2 - c1 + 1) > 5000:
                continue
            out.update((sh or sheet.upper(), f"{get_column_letter(c)}{r}")
                       for r in range(r1, r2 + 1) for c in range(c1, c2 + 1))
    return out


def _resolved(path) -> dict:
    out = {}
    for name, (sheet, ref) in defined_names(path).items():
        c1, r1, c2, r2 = range_boundaries(ref.replace("$", ""))
        out[name.lower()] = [(sheet.upper(), f"{get_column_letter(c)}{r}")
                             for r in range(r1, r2 + 1) for c in range(c1, c2 + 1)]
    return out


@pytest.mark.slow
def test_every_formula_shape_refers_to_the_cells_the_tokenizer_reads(template_books):
    """Of every template (every powertrain, pack and mass budget), the first three formulas of each shape on each
    sheet (the shape's reading is what is shared; the tokenizer takes about a millisecond a formula)."""
    books = list(template_books.values())
    checked, shapes = 0, 0
    for book in books:
        names = _resolved(book)
        seen: dict = {}
        for (sheet, cell), text in formula_cells(book).items():
            key = (sheet, shape_of(text)[0])
            seen[key] = seen.get(key, 0) + 1
            if seen[key] > 3:
                continue
            assert _referenced_cells(text, sheet, names) == _by_tokens(text, sheet, names), (book.name, cell, text)
            checked += 1
        shapes += len(seen)
    assert checked > 3_000 and shapes > 1_000


def test_quoted_sheets_strings_and_functions_are_not_names():
    names = {"mass": [("INPUTS", "C3")], "sum": [("X", "A1")], "inputs": [("X", "A2")], "true": [("X", "A3")]}
    for text in ("='Road Load'!B1*2+mass", '=IF(mass>1,"mass","sum")&SUM(C1:C3)', "=Inputs!mass*'It''s'!$A$1",
                 "=TRUE+1E+6*$B$2", "=_xlfn.IFS(mass>1,D4)"):
        assert _referenced_cells(text, "Calc", names) == _by_tokens(text, "Calc", names), text
    assert _referenced_cells("='Road Load'!B1*2+mass", "Calc", names) == {("ROAD LOAD", "B1"), ("INPUTS", "C3")}


def test_what_depends_on_an_edited_cell_follows_the_formulas_through_names():
    formulas = {("S", "B1"): "=mass*2", ("S", "B2"): "=B1+1", ("S", "B3"): "=C9", ("T", "A1"): "=S!B2"}
    names = {"mass": "'S'!$A$1"}
    assert _dependents_of({("S", "A1")}, formulas, names) == {("S", "B1"), ("S", "B2"), ("T", "A1")}
    assert _dependents_of({("S", "Z9")}, formulas, names) == set()
