"""Tests of evbook.engines: recalculating workbooks with independent engines.

The workbooks are built here with xlsxwriter, their cached values computed by
hand in Python (:func:`expected_values`), and each engine must reproduce them.
"""

import math
import os
import shutil
import time
import warnings
from pathlib import Path

import pytest
import xlsxwriter

from _gnumeric import require_gnumeric
from _lo import require_libreoffice
from evbook.verify import engine_gnumeric, engine_libreoffice, engines
from evbook.verify.engines import (
    EngineError,
    EngineUnavailable,
    LibreOfficeError,
    Mismatch,
    UnsupportedWorkbook,
    cached_values,
    compare,
    defined_names,
    formula_cells,
    is_error,
    recalculate_formulas,
    recalculate_libreoffice,
)

INPUTS = {"mass": 2000.0, "cd": 0.3, "area": 2.5, "bound": 150000.0}
SPEEDS = [10.0, 20.5, 30.0, 40.25, 50.0]
ROAD = "Road Load"  # a sheet name with a space

#: (cell of sheet Calc, formula). Names: Mass, Cd, Area, Bound, Speeds.
FORMULAS = [
    ("B1", "=Mass*9.81"),
    ("B2", "=Cd*Inputs!C6"),
    ("B3", "=B1/1000"),
    ("B4", '=IF(Mass>3000,"too heavy",Mass/1000)'),
    ("B5", '=IF(Mass>1000,"heavy","light")'),
    ("B6", '="infeasible: range exceeds the "&TEXT(Bound/1000,"0")&" km bound"'),
    ("B7", "=MIN(Mass,B1)"),
    ("B8", "=MAX(Speeds)"),
    ("B9", "=SQRT(Mass)"),
    ("B10", "=SIN(Cd)"),
    ("B11", "=ATAN(Cd)"),
    ("B12", "=PI()*Cd"),
    ("B13", "=AND(Mass>0,Cd<1)"),
    ("B14", "=ISNUMBER(B4)"),
    ("B15", "=ISNUMBER(B5)"),
    ("B16", "=ROUND(B9,2)"),
    ("B17", "=SUM(Speeds)"),
    ("B18", "=INDEX(Speeds,3)"),
    ("B19", "=INDEX(Speeds,MATCH(40.25,Speeds,0))"),
    ("B20", f"='{ROAD}'!B1*2"),
    ("B21", '=IF(ISNUMBER(B4),"ok: "&TEXT(ROUND(B4,1),"0.0")&" t","bad")'),
    ("B22", "=MAX(0,MIN(1,Cd*2))"),
    ("B23", "=ATAN(B2/B3)"),
]
#: Formula on sheet "Road Load", referring back to Calc.
ROAD_FORMULA = ("B1", "=Calc!B3*Cd+Area")


def expected_values(mass, cd, area, bound, speeds):
    """The workbook's results, computed by hand in Python."""
    b1 = mass * 9.81
    b2 = cd * area
    b3 = b1 / 1000
    b4 = "too heavy" if mass > 3000 else mass / 1000
    b9 = math.sqrt(mass)
    road = b3 * cd + area
    calc = {
        "B1": b1,
        "B2": b2,
        "B3": b3,
        "B4": b4,
        "B5": "heavy" if mass > 1000 else "light",
        "B6": f"infeasible: range exceeds the {bound / 1000:.0f} km bound",
        "B7": min(mass, b1),
        "B8": max(speeds),
        "B9": b9,
        "B10": math.sin(cd),
        "B11": math.atan(cd),
        "B12": math.pi * cd,
        "B13": mass > 0 and cd < 1,
        "B14": not isinstance(b4, str),
        "B15": False,
        "B16": round(b9, 2),
        "B17": sum(speeds),
        "B18": speeds[2],
        "B19": speeds[speeds.index(40.25)],
        "B20": road * 2,
        "B21": "bad" if isinstance(b4, str) else f"ok: {b4:.1f} t",
        "B22": max(0.0, min(1.0, cd * 2)),
        "B23": math.atan(b2 / b3),
    }
    out = {("Calc", a): v for a, v in calc.items()}
    out[(ROAD, ROAD_FORMULA[0])] = road
    return out


EXPECTED = expected_values(speeds=SPEEDS, **INPUTS)


def build_book(path, cached=True):
    """Write the test workbook; `cached=False` leaves xlsxwriter's cached 0."""
    wb = xlsxwriter.Workbook(str(path))
    inputs = wb.add_worksheet("Inputs")
    calc = wb.add_worksheet("Calc")
    road = wb.add_worksheet(ROAD)
    for row, (name, key) in enumerate(
        [("Mass", "mass"), ("Cd", "cd"), ("Bound", "bound"), ("Area", "area")], start=3
    ):
        inputs.write_string(row - 1, 1, name)
        inputs.write_number(row - 1, 2, INPUTS[key])
    # Mass C3, Cd C4, Bound C5, Area C6; Speeds C8:C12.
    for i, v in enumerate(SPEEDS):
        inputs.write_number(7 + i, 2, v)
    names = {
        "Mass": "=Inputs!$C$3",
        "Cd": "=Inputs!$C$4",
        "Bound": "=Inputs!$C$5",
        "Area": "=Inputs!$C$6",
        "Speeds": "=Inputs!$C$8:$C$12",
    }
    for name, ref in names.items():
        assert wb.define_name(name, ref) == 0, name
    for cell, formula in FORMULAS:
        value = EXPECTED[("Calc", cell)] if cached else 0
        calc.write_formula(cell, formula, None, value)
    road.write_formula(
        ROAD_FORMULA[0], ROAD_FORMULA[1], None, EXPECTED[(ROAD, "B1")] if cached else 0
    )
    wb.close()
    return Path(path)


def build_errors(path):
    """A workbook with error cells, cached as the errors they are."""
    wb = xlsxwriter.Workbook(str(path))
    ws = wb.add_worksheet("S")
    ws.write_number("A1", 0.0)
    ws.write_formula("B1", "=1/0", None, "#DIV/0!")
    ws.write_formula("B2", "=B1+1", None, "#DIV/0!")
    ws.write_formula("B3", "=IFERROR(1/A1,-1)", None, -1)
    ws.write_formula("B4", '="#N/A"', None, "#N/A")  # text, not an error
    wb.close()
    return Path(path)


@pytest.fixture
def book(tmp_path):
    return build_book(tmp_path / "book.xlsx")


@pytest.fixture(autouse=True)
def _xlsxwriter_warnings_are_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)
        yield


# --------------------------------------------------------------------------
# Reading the workbook
# --------------------------------------------------------------------------


def test_formula_cells_lists_every_formula(book):
    cells = formula_cells(book)
    want = {("Calc", c): f for c, f in FORMULAS}
    want[(ROAD, ROAD_FORMULA[0])] = ROAD_FORMULA[1]
    assert cells == want


def test_cached_values_read_back_what_was_written(book):
    cached = cached_values(book)
    assert set(cached) == set(EXPECTED)
    assert compare(EXPECTED, cached, rtol=0, atol=0) == []
    assert cached[("Calc", "B13")] is True
    assert cached[("Calc", "B15")] is False
    assert isinstance(cached[("Calc", "B7")], float)


def test_cached_values_of_error_cells(tmp_path):
    cached = cached_values(build_errors(tmp_path / "e.xlsx"))
    assert is_error(cached[("S", "B1")]) and cached[("S", "B1")] == "#DIV/0!"
    assert cached[("S", "B3")] == -1.0
    # xlsxwriter stores a cached value spelled like an error code as an error,
    # even for a formula that returns that text; the engines get it right.
    assert is_error(cached[("S", "B4")])


def test_defined_names_resolve_to_cells_and_ranges(book):
    assert defined_names(book) == {
        "Mass": ("Inputs", "C3"),
        "Cd": ("Inputs", "C4"),
        "Bound": ("Inputs", "C5"),
        "Area": ("Inputs", "C6"),
        "Speeds": ("Inputs", "C8:C12"),
    }


def test_defined_names_local_scope(tmp_path):
    wb = xlsxwriter.Workbook(str(tmp_path / "n.xlsx"))
    ws = wb.add_worksheet("Road Load")
    ws.write_number("A1", 1.0)
    assert wb.define_name("Glob", "='Road Load'!$A$1") == 0
    assert wb.define_name("'Road Load'!Loc", "='Road Load'!$A$1") == 0
    assert wb.define_name("Const", "=0.5") == 0
    wb.close()
    path = tmp_path / "n.xlsx"
    assert defined_names(path) == {"Glob": ("Road Load", "A1")}
    assert defined_names(path, include_local=True) == {
        "Glob": ("Road Load", "A1"),
        "Road Load!Loc": ("Road Load", "A1"),
    }


# --------------------------------------------------------------------------
# The formulas engine
# --------------------------------------------------------------------------


def test_formulas_reproduces_the_cached_values(book):
    got = recalculate_formulas(book)
    assert set(got) == set(EXPECTED)  # formula cells only, no inputs
    assert compare(EXPECTED, got) == []
    assert compare(cached_values(book), got) == []
    assert got[("Calc", "B6")] == "infeasible: range exceeds the 150 km bound"
    assert got[("Calc", "B13")] is True
    assert all(type(v) in (float, str, bool) for v in got.values())


def test_formulas_input_override(book):
    model = engines.FormulasModel(book)
    heavy = model.calculate({("Inputs", "C3"): 3500.0})
    assert heavy[("Calc", "B4")] == "too heavy"  # IF now returns text
    assert heavy[("Calc", "B14")] is False
    assert heavy[("Calc", "B21")] == "bad"
    assert compare(expected_values(3500.0, 0.3, 2.5, 150000.0, SPEEDS), heavy) == []
    # An element of the range name Speeds, and a lower-case sheet name.
    speeds = SPEEDS[:2] + [35.0] + SPEEDS[3:]
    got = model.calculate({("inputs", "$C$10"): 35.0, ("Inputs", "C5"): 321000.0})
    assert got[("Calc", "B18")] == 35.0
    assert got[("Calc", "B6")] == "infeasible: range exceeds the 321 km bound"
    assert compare(expected_values(2000.0, 0.3, 2.5, 321000.0, speeds), got) == []
    # The model is unchanged by an override.
    assert compare(EXPECTED, model.calculate()) == []
    # Same through the one-call function.
    assert recalculate_formulas(book, inputs={("Inputs", "C3"): 3500.0}) == heavy


def test_formulas_outputs_compile_and_compute_only_their_precedents(book):
    """A model of a few cells holds those and the formula cells they depend on, with the values of the whole
    workbook's model (EXPECTED, by hand); an input none of them reads, or a cell the model lacks, is an error."""
    model = engines.FormulasModel(book, outputs=[(ROAD, "B1"), ("Calc", "$B$5")])
    # Road Load!B1 = Calc!B3*Cd+Area, Calc!B3 = B1/1000, Calc!B1 = Mass*9.81; B5 reads Mass only
    assert set(model.computed) == {(ROAD, "B1"), ("Calc", "B3"), ("Calc", "B1"), ("Calc", "B5")}
    got = model.calculate()
    assert set(got) == set(model.computed)
    assert compare({c: EXPECTED[c] for c in got}, got) == []
    heavy = model.calculate({("Inputs", "C3"): 3500.0})
    assert heavy[("Calc", "B5")] == "heavy" and heavy[("Calc", "B1")] == pytest.approx(3500.0 * 9.81)
    # Bound (Inputs!C5) is read by Calc!B6 only, not compiled here: typing it changes none of these cells
    assert model.calculate({("Inputs", "C5"): 1.0}) == got
    with pytest.raises(KeyError, match="Calc!B6"):
        model.calculate(outputs=[("Calc", "B6")])
    with pytest.raises(KeyError, match="Calc!A1"):
        engines.FormulasModel(book, outputs=[("Calc", "A1")])      # not a formula cell
    # outputs of calculate: the whole model stops once they are computed, with the same values
    full = engines.FormulasModel(book)
    part = full.calculate({("Inputs", "C4"): 0.5}, outputs=[("Calc", "B2")])
    assert part[("Calc", "B2")] == pytest.approx(0.5 * INPUTS["area"])
    assert ("Calc", "B6") not in part


def test_formulas_input_that_nothing_uses_is_an_error(book):
    with pytest.raises(KeyError, match="Inputs!Z99"):
        recalculate_formulas(book, inputs={("Inputs", "Z99"): 1.0})
    with pytest.raises(KeyError, match="no sheet"):
        recalculate_formulas(book, inputs={("Nope", "C3"): 1.0})


def test_formulas_any_file_name_and_folder(tmp_path, book):
    odd = tmp_path / "sub dir [v2]" / "F-150 (2021) book's [final].XLSX"
    odd.parent.mkdir()
    shutil.copyfile(book, odd)
    assert compare(EXPECTED, recalculate_formulas(odd)) == []


def test_formulas_error_cells(tmp_path):
    got = recalculate_formulas(build_errors(tmp_path / "e.xlsx"))
    assert is_error(got[("S", "B1")]) and got[("S", "B1")] == "#DIV/0!"
    assert is_error(got[("S", "B2")])
    assert got[("S", "B3")] == -1.0
    assert got[("S", "B4")] == "#N/A" and not is_error(got[("S", "B4")])
    assert repr(got[("S", "B1")]) == "EngineError('#DIV/0!')"


def test_formulas_rejects_sheet_names_with_apostrophes(tmp_path):
    wb = xlsxwriter.Workbook(str(tmp_path / "a.xlsx"))
    ws = wb.add_worksheet("Bob's")
    ws.write_number("A1", 1.0)
    ws.write_formula("B1", "=A1*2", None, 2.0)
    wb.close()
    with pytest.raises(UnsupportedWorkbook, match="apostrophe"):
        recalculate_formulas(tmp_path / "a.xlsx")


def test_formulas_unparsable_formula_names_the_cell(tmp_path):
    wb = xlsxwriter.Workbook(str(tmp_path / "p.xlsx"))
    ws = wb.add_worksheet("S")
    ws.write_formula("C2", "=2*1E6", None, 2e6)  # formulas needs 1E+6
    wb.close()
    with pytest.raises(UnsupportedWorkbook, match=r"S!C2"):
        recalculate_formulas(tmp_path / "p.xlsx")


def test_formulas_array_formula_cells(tmp_path):
    wb = xlsxwriter.Workbook(str(tmp_path / "arr.xlsx"))
    ws = wb.add_worksheet("S")
    for i, v in enumerate([1.0, 2.0, 3.0]):
        ws.write_number(i, 0, v)
    ws.write_array_formula("B1:B3", "{=A1:A3*2}", None, 2.0)
    wb.close()
    path = tmp_path / "arr.xlsx"
    assert set(formula_cells(path)) == {("S", "B1"), ("S", "B2"), ("S", "B3")}
    got = recalculate_formulas(path)
    assert got == {("S", "B1"): 2.0, ("S", "B2"): 4.0, ("S", "B3"): 6.0}


# --------------------------------------------------------------------------
# compare
# --------------------------------------------------------------------------


def test_compare_catches_a_mismatch():
    exp = {("Calc", "B1"): 100.0, ("Calc", "B2"): "ok", ("Calc", "B3"): True}
    assert compare(exp, dict(exp)) == []
    bad = dict(exp)
    bad[("Calc", "B1")] = 100.001
    (m,) = compare(exp, bad)
    assert isinstance(m, Mismatch)
    assert (m.sheet, m.cell, m.expected, m.actual) == ("Calc", "B1", 100.0, 100.001)
    assert str(m).startswith("Calc!B1: expected 100.0, got 100.001")
    assert "relative difference" in m.reason


def test_compare_tolerances_and_types():
    k = ("Road Load", "C7")
    assert compare({k: 1.0}, {k: 1.0 + 1e-12}) == []  # within rtol
    assert compare({k: 0.0}, {k: 5.551115123125783e-17}) == []  # within atol
    assert compare({k: 0.0}, {k: 1e-9}) != []
    assert compare({k: 2000}, {k: 2000.0}) == []  # int vs float
    assert compare({k: True}, {k: 1.0}) != []  # TRUE is not 1
    assert compare({k: "a"}, {k: "A"}) != []  # strings exactly
    assert compare({k: None}, {k: ""}) == []  # both empty
    assert compare({k: float("nan")}, {k: float("nan")}) != []
    (m,) = compare({k: 1.0}, {})
    assert m.reason == "missing" and m.actual is None
    assert m.ref == "'Road Load'!C7"


def test_compare_error_values_always_mismatch():
    k = ("S", "B1")
    (m,) = compare({k: EngineError("#DIV/0!")}, {k: EngineError("#DIV/0!")})
    assert m.reason == "error value"
    assert compare({k: 1.0}, {k: EngineError("#VALUE!")}) != []
    assert is_error(EngineError("#N/A")) and not is_error("#N/A")


# --------------------------------------------------------------------------
# LibreOffice
# --------------------------------------------------------------------------


def test_recalc_profile_matches_the_notes():
    notes = Path(__file__).resolve().parents[2] / "shared" / "notes" / "libreoffice-recalc.xcu"
    if not notes.is_file():
        pytest.skip(f"{notes} not found")
    assert engines.LIBREOFFICE_RECALC_XCU == notes.read_text(encoding="utf-8")


def test_missing_libreoffice_is_reported(monkeypatch, tmp_path, book):
    monkeypatch.setenv("EVBOOK_SOFFICE", str(tmp_path / "no-such-soffice"))
    assert engines.libreoffice_available() is False
    with pytest.raises(EngineUnavailable):
        engines.find_soffice()
    with pytest.raises(EngineUnavailable):
        recalculate_libreoffice([book])
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="required when CI=true"):
        require_libreoffice()
    monkeypatch.setenv("CI", "false")
    with pytest.raises(pytest.skip.Exception, match="not installed"):
        require_libreoffice()


def test_missing_libreoffice_not_on_path(monkeypatch, tmp_path):
    monkeypatch.delenv("EVBOOK_SOFFICE", raising=False)
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.setattr(engine_libreoffice, "SOFFICE_PLACES", ())
    assert engines.libreoffice_available() is False
    with pytest.raises(EngineUnavailable, match="libreoffice-calc-nogui"):
        engines.find_soffice()


@pytest.mark.libreoffice
def test_libreoffice_recalculates_instead_of_trusting_the_cache(tmp_path):
    require_libreoffice()
    # Cached values all 0: only a real recalculation gives the right results.
    stale = build_book(tmp_path / "stale.xlsx", cached=False)
    assert compare(EXPECTED, cached_values(stale)) != []
    got = recalculate_libreoffice(stale)[stale]
    assert set(got) == set(EXPECTED)
    assert compare(EXPECTED, got) == []


def test_missing_gnumeric_is_reported(monkeypatch, tmp_path, book):
    monkeypatch.setenv("EVBOOK_SSCONVERT", str(tmp_path / "no-such-ssconvert"))
    assert engines.gnumeric_available() is False
    with pytest.raises(EngineUnavailable):
        engines.recalculate_gnumeric([book])
    monkeypatch.delenv("EVBOOK_SSCONVERT")
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.setattr(engine_gnumeric, "SSCONVERT_PLACES", ())
    with pytest.raises(EngineUnavailable, match="apt-get install -y --no-install-recommends gnumeric"):
        engines.find_ssconvert()
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="required when CI=true"):
        require_gnumeric()
    monkeypatch.setenv("CI", "false")
    with pytest.raises(pytest.skip.Exception, match="not installed"):
        require_gnumeric()


@pytest.mark.gnumeric
def test_gnumeric_recalculates_instead_of_trusting_the_cache(tmp_path):
    require_gnumeric()
    # Cached values all 0: only a real recalculation gives the right results.
    stale = build_book(tmp_path / "stale.xlsx", cached=False)
    assert compare(EXPECTED, cached_values(stale)) != []
    got = engines.recalculate_gnumeric(stale)[stale]
    assert set(got) == set(EXPECTED)
    assert compare(EXPECTED, got) == []


@pytest.mark.libreoffice
def test_libreoffice_and_formulas_agree_on_several_files(tmp_path, book):
    require_libreoffice()
    other = tmp_path / "b"
    other.mkdir()
    twin = build_book(other / "book.xlsx", cached=False)  # same file name
    errs = build_errors(tmp_path / "errors.xlsx")
    paths = [book, str(errs), twin]
    results = recalculate_libreoffice(paths)
    assert list(results) == paths  # keyed by the items as given
    assert compare(EXPECTED, results[book]) == []
    assert compare(recalculate_formulas(book), results[book]) == []
    assert compare(EXPECTED, results[twin]) == []
    e = results[str(errs)]
    assert is_error(e[("S", "B1")]) and e[("S", "B1")] == "#DIV/0!"
    assert is_error(e[("S", "B2")])
    assert e[("S", "B3")] == -1.0
    assert e[("S", "B4")] == "#N/A" and not is_error(e[("S", "B4")])


@pytest.mark.libreoffice
def test_libreoffice_copies_keep_names_and_formulas(tmp_path, book):
    require_libreoffice()
    out = tmp_path / "out"
    (copy,) = engines.libreoffice_recalc_files([book], out)
    assert copy == out / "book.xlsx" and copy.is_file()
    assert defined_names(copy) == defined_names(book)
    assert set(formula_cells(copy)) == set(formula_cells(book))
    assert compare(EXPECTED, cached_values(copy)) == []
    with pytest.raises(ValueError, match="overwrite"):
        engines.libreoffice_recalc_files([book], book.parent)
    with pytest.raises(FileNotFoundError):
        engines.libreoffice_recalc_files([tmp_path / "missing.xlsx"], out)


@pytest.mark.libreoffice
def test_libreoffice_timeout_kills_soffice(tmp_path, book):
    require_libreoffice()
    start = time.monotonic()
    with pytest.raises(LibreOfficeError, match="did not finish"):
        recalculate_libreoffice([book], timeout=0.05)
    assert time.monotonic() - start < 30
    assert os.listdir(tmp_path) == ["book.xlsx"]


def test_check_with_gnumeric_missing_is_one_line(monkeypatch, tmp_path, template_book):
    from click.testing import CliRunner

    from evbook.cli import main

    monkeypatch.setenv("EVBOOK_SSCONVERT", str(tmp_path / "no-such-ssconvert"))
    result = CliRunner().invoke(main, ["check", str(template_book), "--engine", "gnumeric"])
    assert result.exit_code == 2, result.output
    assert result.output.startswith("evbook: error: --engine gnumeric: ") and result.output.count("\n") == 1
