"""xleval, the evaluator ``evbook check`` uses by default, against independent engines.

Its results are never compared with numbers of its own making: on every test
vehicle's workbook it must reproduce the cached values (evbook's Python model,
a separate implementation of the same equations), and on the test workbooks
and a workbook of Excel corner cases it must agree with LibreOffice.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest
import xlsxwriter

from evbook.verify import engines, xleval
from evbook.verify.engines import compare, is_error

from _xlsx import xleval_values

LO = pytest.mark.skipif(not engines.libreoffice_available(), reason="LibreOffice (soffice) not installed")

#: Formulas whose Excel semantics a hand-written evaluator could get wrong; LibreOffice decides.
CORNER_CASES = [
    "=-2^2", "=2^3^2", "=1+2*3-4/8", "=-(1+2)*3", "=10%", "=50%*2", "=2^-1", "=(-8)^(1/3)", "=0^0",
    "=1/0", "=SQRT(-1)", "=IFERROR(1/0,\"caught\")", "=IFERROR(SQRT(4),\"x\")",
    '="a"&1.5', '=+"5"&"x"', "=+A1*2", '="x"&(1+1)', '="a"&"b"&"c"', '=1&2', '="5"+1', '=" "+1', '="abc"*1',
    '="a"<"B"', '="b"="B"', '=1<"a"', '="a"<TRUE', '=TRUE>1', '=FALSE<TRUE', '=0.1+0.2=0.3', "=1=1.0000000000000002",
    "=E1=0", '=E1=""', "=E1+1", '=E1&"x"', "=ISNUMBER(E1)", "=N(E1)",
    '=ISNUMBER("1")', "=ISNUMBER(1)", "=ISNUMBER(TRUE)", '=N("7")', "=N(TRUE)", "=N(2.5)",
    '=IF(1,"y","n")', '=IF(0,"y","n")', '=IF(FALSE,"y")', '=IF("a","y","n")', '=IF(1/0,"y","n")',
    '=AND(TRUE,1)', '=AND(TRUE,0)', '=OR(FALSE,0)', '=AND("a",TRUE)', '=OR(A1:A4)', '=AND(A1:A4)', '=NOT(0)',
    "=MAX(A1:A4)", "=MAX(A1:A4,10)", "=MAX(B1:B3)", "=MIN(A1:A4)", "=SUM(A1:A4)",
    "=SUMPRODUCT(A1:A4,C1:C4)", "=SUMPRODUCT(A1:A3)", "=SUMPRODUCT(ABS(C1:C4-A1:A4))", "=SUMPRODUCT(A1:A2,A1:A3)",
    "=SUMPRODUCT(MAX(A1:A3*2,C1:C3))", "=SUMPRODUCT((C1:C4-1)^2)", "=SUMPRODUCT(SQRT(C1:C4))",
    "=ROUND(2.675,2)", "=ROUND(-2.5,0)", "=ROUND(1234.5678,-2)", "=ROUND(0.125,2)", "=INT(-1.5)", "=INT(2.9)",
    "=MOD(-3,2)", "=MOD(3,-2)", "=MOD(1,0)", "=ABS(-3)", "=ATAN(1)*4", "=SIN(PI()/6)", "=TAN(0.5)", "=COS(0)",
    '=TEXT(1234.5,"#,##0")', '=TEXT(1234567.891,"#,##0.00")', '=TEXT(2.5,"0")', '=TEXT(0.125,"0.00")',
    '=TEXT(-0.04,"0.0")', '=TEXT(0.256,"0%")', '=TEXT(0.2567,"0.0%")', '=TEXT(-1234.56,"#,##0.0")',
    '=TEXT("abc","0.0")', "=A1*TRUE", "=TRUE+TRUE", '=E1*"2"', "=SQRT(16)+LN(EXP(2))",
]


#: Where LibreOffice departs from Excel, xleval follows Excel's documented rule (and evbook's formulas avoid
#: the construct): LibreOffice has no boolean type (TRUE is the number 1), Excel orders numbers < text <
#: booleans and ignores booleans in a range given to MAX ("Logical values ... in the reference are ignored",
#: Microsoft's MAX page); Excel's POWER gives #NUM! for 0^0 and for a negative base with a fractional
#: exponent, LibreOffice 1 and the odd root.
EXCEL_NOT_LIBREOFFICE = {
    "=(-8)^(1/3)": "#NUM!", "=0^0": "#NUM!", '="a"<TRUE': True, "=TRUE>1": True, "=ISNUMBER(TRUE)": False,
    "=MAX(B1:B3)": 0.0,
}


def _corner_book(path: Path) -> dict:
    wb = xlsxwriter.Workbook(str(path))
    ws = wb.add_worksheet("Data")
    # A: numbers and a text, B: only text/booleans, C: numbers; E1 stays empty
    for r, v in enumerate([3.0, -1.5, "text", 7.25]):
        ws.write(r, 0, v)
    ws.write_string(0, 1, "x")
    ws.write_boolean(1, 1, True)
    ws.write_string(2, 1, "7")
    for r, v in enumerate([1.0, 4.0, 9.0, 2.0]):
        ws.write_number(r, 2, v)
    cells = {}
    for i, f in enumerate(CORNER_CASES):
        ws.write_formula(i, 6, f, None, 0)
        cells[("Data", f"G{i + 1}")] = f
    wb.close()
    return cells


def _xleval_of(path: Path) -> dict:
    return xleval_values(path)


@pytest.mark.slow
def test_xleval_reproduces_the_python_model_on_every_test_vehicle(built_books):
    """Every formula of every test workbook: xleval equals the cached value evbook's Python model wrote."""
    total = 0
    for key, (_, book) in built_books.items():
        values = _xleval_of(book)
        cached = engines.cached_values(book)
        assert set(values) == set(cached)
        assert compare(cached, values, rtol=1e-9) == [], key
        total += len(values)
    assert total > 5_000             # several thousand formulas: the check is not vacuous


@pytest.mark.parametrize("template", ["f150.yaml", "bolt_ev.yaml", "ioniq5_awd.yaml", "env200_van.yaml",
                                      "f150-epa.yaml"])
def test_xleval_reproduces_the_python_model_on_the_templates(template, template_books):
    book = template_books[template.removesuffix(".yaml")]         # built once for the run (tests/conftest.py)
    values = _xleval_of(book)
    assert compare(engines.cached_values(book), values, rtol=1e-9) == []


@pytest.mark.libreoffice
@LO
def test_xleval_agrees_with_libreoffice_on_excel_corner_cases(tmp_path):
    """Precedence, coercion, type order in comparisons, errors, arrays, ROUND/TEXT rounding: as LibreOffice."""
    path = tmp_path / "corner.xlsx"
    cells = _corner_book(path)
    lo = engines.recalculate_libreoffice(path)[path]
    mine = _xleval_of(path)
    disagree = []
    for cell, formula in cells.items():
        a, b = lo[cell], mine[cell]
        if formula in EXCEL_NOT_LIBREOFFICE:
            assert b == EXCEL_NOT_LIBREOFFICE[formula] and a != b, (formula, a, b)
            continue
        if is_error(a) or is_error(b):
            if not (is_error(a) and is_error(b)):
                disagree.append((formula, a, b))
        elif compare({cell: a}, {cell: b}, rtol=1e-12):
            disagree.append((formula, a, b))
    assert disagree == []
    # a few that LibreOffice and Excel document the same way, spelt out
    by_formula = {f: mine[c] for c, f in cells.items()}
    assert by_formula["=-2^2"] == 4.0                 # unary minus binds tighter than ^
    assert by_formula["=2^3^2"] == 64.0               # ^ is left associative
    assert by_formula["=ROUND(2.675,2)"] == 2.68      # half away from zero on the decimal form
    assert by_formula['=TEXT(1234.5,"#,##0")'] == "1,235"
    assert is_error(by_formula["=1/0"]) and by_formula["=1/0"] == "#DIV/0!"


@pytest.mark.libreoffice
@LO
def test_xleval_agrees_with_libreoffice_on_the_test_vehicles(built_books, libreoffice_books):
    books = [b for _, b in built_books.values()]
    lo = libreoffice_books                      # the run's one recalculation of these books (tests/conftest.py)
    for book in books:
        assert compare(lo[book], _xleval_of(book), rtol=1e-9) == [], book.name


def test_unsupported_functions_are_refused_not_guessed():
    with pytest.raises(xleval.Unsupported):
        xleval.evaluate_workbook({("S", "A1"): "=VLOOKUP(1,B1:C2,2)"}, {}, {})
    with pytest.raises(xleval.Unsupported):
        xleval.evaluate_workbook({("S", "A1"): '=TEXT(1,"yyyy-mm-dd")'}, {}, {})
    with pytest.raises(xleval.Unsupported):                      # a circular reference
        xleval.evaluate_workbook({("S", "A1"): "=A2+1", ("S", "A2"): "=A1"}, {}, {})


def test_filled_down_formulas_share_one_compiled_shape():
    formulas = {("S", f"B{r}"): f"=A{r}*2+$C$1" for r in range(1, 101)}
    constants = {("S", f"A{r}"): float(r) for r in range(1, 101)}
    constants[("S", "C1")] = 0.5
    xleval._compiled.clear()
    out = xleval.evaluate_workbook(formulas, constants, {})
    assert [out[("S", f"B{r}")] for r in (1, 50, 100)] == [2.5, 100.5, 200.5]
    assert len(xleval._compiled) == 1


def test_references_inside_text_and_names_with_digits_are_not_references():
    formulas = {("S", "A1"): '="B2 is not a cell"&cycle_t1', ("S", "A2"): "=cycle_t1*1E+3"}
    out = xleval.evaluate_workbook(formulas, {("S", "B1"): 2.0}, {"cycle_t1": ("S", "B1")})
    assert out[("S", "A1")] == "B2 is not a cell2"
    assert out[("S", "A2")] == 2000.0


def test_xleval_is_independent_of_the_model_it_checks():
    """xleval (its evaluator, its values and its functions) imports no evbook module but the comparison core's
    value types (which imports no evbook module at all): it cannot share the model's code."""
    def own(path):
        imported = set()
        for node in ast.walk(ast.parse(Path(path).read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom):
                imported.add(("." * node.level) + (node.module or ""))
            elif isinstance(node, ast.Import):
                imported.update(a.name for a in node.names)
        return {m for m in imported if m.startswith(".") or m.startswith("evbook")}

    here = Path(xleval.__file__)
    assert own(here) == {".compare", ".xleval_functions", ".xleval_values"}
    assert own(here.with_name("xleval_functions.py")) == {".compare", ".xleval_values"}
    assert own(here.with_name("xleval_values.py")) == {".compare"}
    assert own(here.with_name("compare.py")) == set()
