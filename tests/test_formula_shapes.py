"""Every formula evbook writes means the same in Excel, LibreOffice and Gnumeric: no shape that depends on an
application's array semantics (the rule: :mod:`evbook.workbook.array_rule`)."""

from __future__ import annotations

import pytest

from evbook.verify.engines import defined_names, formula_cells
from evbook.workbook.array_rule import array_shape_problems, multi_cell_names
from _xlsx import formulas_of


def _array_cells(path) -> set:
    """{(sheet, "A1")} of the array formulas of a workbook (openpyxl gives them as ArrayFormula objects)."""
    import openpyxl
    from openpyxl.worksheet.formula import ArrayFormula

    wb = openpyxl.load_workbook(path, read_only=True)
    try:
        return {(ws.title, c.coordinate) for ws in wb.worksheets for row in ws.iter_rows() for c in row
                if isinstance(getattr(c, "value", None), ArrayFormula)}
    finally:
        wb.close()


def _problems(path):
    formulas, arrays, names = formulas_of(path)
    ranges = multi_cell_names(names)
    out = []
    for (sheet, addr), text in formulas.items():
        problems = array_shape_problems(text, ranges, array=(sheet, addr) in arrays)
        if problems:
            out.append(f"{sheet}!{addr}: {'; '.join(dict.fromkeys(problems))}: {text[:140]}")
    return out


def test_one_read_of_the_xml_gives_what_openpyxl_reads(template_books):
    """The fast reader of the rule test against openpyxl's reading of the same file (formulas, arrays, names)."""
    book = template_books["ioniq5_awd"]
    formulas, arrays, names = formulas_of(book)
    assert formulas == formula_cells(book)
    assert arrays == _array_cells(book)
    assert multi_cell_names(names) == multi_cell_names({n: ref for n, (_, ref) in defined_names(book).items()})


@pytest.mark.slow
def test_every_formula_of_the_templates_and_test_vehicles_follows_the_array_rule(template_books, built_books):
    books = {**{f"template {k}": p for k, p in template_books.items()},
             **{f"vehicle {k}": x for k, (_, x) in built_books.items()}}
    found = {label: _problems(path) for label, path in books.items()}
    bad = {label: p for label, p in found.items() if p}
    assert not bad, "\n".join(f"{label}: {len(p)} formulas, e.g.\n  " + "\n  ".join(p[:3])
                              for label, p in bad.items())


@pytest.mark.parametrize("formula, ranges, words", [
    ("=SUMPRODUCT(ABS(a-b))", {"A", "B"}, "ABS inside SUMPRODUCT"),
    ("=IFERROR(SUMPRODUCT(MAX(x*y,z)),0)", {"X", "Y", "Z"}, "MAX inside SUMPRODUCT"),
    ("=SUMPRODUCT(IF(a>0,a,0))", {"A"}, "IF inside SUMPRODUCT"),
    ("=ABS(a)", {"A"}, "range a in ABS"),
    ("=MAX(a*2)", {"A"}, "range a in MAX"),
    ("=a+1", {"A"}, "range a outside any function"),
    ("=SUM(A1:A3*2)", set(), "range A1:A3 in SUM"),
    ("=MAX(p*2,q)/1000", {"P", "Q"}, "range p in MAX"),      # the peak power's shape, not as an array formula
])
def test_the_rule_names_each_forbidden_shape(formula, ranges, words):
    problems = array_shape_problems(formula, ranges)
    assert any(words in p for p in problems), problems


@pytest.mark.parametrize("formula", [
    "=SUMPRODUCT(t1-t0,v0+v1)/2000",
    "=SUMPRODUCT(a-b,(a-b>0)-(a-b<0))>1E-12*SUMPRODUCT(b,(b>0)-(b<0))",
    "=MAX(p)/1000", "=OR(E3:E9)", "=INDEX(a,MATCH(2,a,1))", "=SUM(Sheet1!A1:A3)",
    "=ABS(x-y)>1E-12*ABS(y)",                         # single cells: no range at all
])
def test_the_rule_accepts_the_portable_shapes(formula):
    assert array_shape_problems(formula, {"T0", "T1", "V0", "V1", "A", "B", "P"}) == []


def test_an_array_formula_may_evaluate_any_array_expression():
    assert array_shape_problems("=MAX(p*2,q)/1000", {"P", "Q"}, array=True) == []


def test_the_cycle_peak_power_is_an_array_formula(template_books):
    from evbook.verify.engines import defined_names as names_of

    book = template_books["f150"]
    arrays = _array_cells(book)
    names = names_of(book)
    for cycle in ("udds", "hwfet", "us06", "wltc_3b"):
        assert names[f"cycle_{cycle}_peak_power"] in arrays, cycle
