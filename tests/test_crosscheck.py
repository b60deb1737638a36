"""Independent engines recompute every formula and must agree with Python.

The workbook caches the Python model's value in every formula cell. Here the
`formulas` package (in-process) and LibreOffice (headless, in CI) recompute
the formulas from the inputs; both must reproduce the cached values to 1e-9
relative, with no error cell, for the F-150 and several other vehicles. Then
inputs are edited as an engineer would in Excel and the recalculated results
must equal the Python model run on the edited inputs.
"""

from __future__ import annotations

import shutil

import openpyxl
import pytest

from _lo import require_libreoffice
from evbook.io import loader as inputs_mod
from evbook.workbook.build import build_workbook
from evbook.model.dynamic import DYNAMIC_INPUTS
from evbook.verify.engines import (cached_values, compare, defined_names, is_error,
                            recalculate_formulas, recalculate_libreoffice)
from evbook.workbook.cell_values import shown

from vehicles import VEHICLES, variant, write_yaml
from evbook.model.steady_state import steady_state

RTOL = 1e-9   # the agreement tolerance: both engines carry ~15 significant digits


def _assert_agree(expected, actual, label):
    errors = [k for k, v in actual.items() if is_error(v)]
    assert not errors, f"{label}: error cells {errors[:5]}"
    mismatches = compare(expected, actual, rtol=RTOL)
    assert not mismatches, f"{label}: {len(mismatches)} mismatches, first: " + "; ".join(map(str, mismatches[:5]))


@pytest.mark.parametrize("key", list(VEHICLES))
def test_formulas_engine_reproduces_every_cached_value(built_books, key, request):
    path = built_books[key][1]
    cached = cached_values(path)
    assert len(cached) > 400
    # the F-150's model is compiled once for the session (the same as recalculate_formulas(path))
    got = request.getfixturevalue("f150_engine").calculate() if key == "f150" else recalculate_formulas(path)
    _assert_agree(cached, got, key)


@pytest.mark.libreoffice
def test_libreoffice_reproduces_every_cached_value(built_books, libreoffice_books):
    recalculated = libreoffice_books            # one soffice call for the run (tests/conftest.py)
    for key, (_, path) in built_books.items():
        _assert_agree(cached_values(path), recalculated[path], key)


# --- editing inputs as an engineer would ---------------------------------------------------------
EDITS = [
    # (YAML key, new text in the same unit as the template, value typed into the Inputs cell)
    ("battery__mass", "1500 lb", 1500.0),
    ("requirements__cruise_speed", "70 mph", 70.0),
    ("environment__air_density", "0.0022 slug/ft^3", 0.0022),
    ("requirements__range", "3000 mi", 3000.0),          # now beyond the eq. 14 bound
    ("requirements__average_grade", "1 deg", 1.0),
    ("drivetrain__efficiency", 0.9, 0.9),
]


def _expected_named(path, results, names):
    """{(sheet, cell): what the cell shows for the Python value} for the defined names that are model results.

    The model has numbers only (NaN where a quantity does not exist, e.g. the eq. 15 mass beyond the
    eq. 14 bound); the cell shows its formula's words there (evbook.workbook.cell_values).
    """
    dn = defined_names(path)
    return {dn[n]: shown(n, results) for n in names if n in dn}


def _result_names(results):
    return [k for k in results if not k.startswith(("cand_", "margin_", "status_", "target_"))]


@pytest.fixture(scope="module")
def f150_model(f150_engine):
    return f150_engine


@pytest.mark.parametrize("key,text,typed", EDITS, ids=[e[0] for e in EDITS])
def test_edit_an_input_and_recalculate_with_formulas(built_books, f150_model, tmp_path, key, text, typed):
    path = built_books["f150"][1]
    name = key.replace("__", "_")
    sheet, si_cell = defined_names(path)[name]
    user_cell = "C" + si_cell.lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ")
    # the Python model on the edited input file, an independent path to the same numbers
    edited = inputs_mod.load(write_yaml(tmp_path / "edited.yaml", variant(**{key: text})))
    results = steady_state(edited.si)
    expected = _expected_named(path, results, _result_names(results))
    assert len(expected) > 20
    # the engine stops once those cells are computed (the whole workbook: test_formulas_engine_reproduces_...)
    actual = f150_model.calculate({(sheet, user_cell): typed}, outputs=list(expected))
    _assert_agree(expected, actual, f"{key} -> {text}")


@pytest.mark.libreoffice
def test_edit_inputs_and_recalculate_with_libreoffice(built_books, tmp_path):
    require_libreoffice()
    src = built_books["f150"][1]
    dn = defined_names(src)
    edited_books, expectations = [], []
    for i, (key, text, typed) in enumerate(EDITS):
        name = key.replace("__", "_")
        sheet, si_cell = dn[name]
        row = int(si_cell.lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ"))
        book = tmp_path / f"edited_{i}.xlsx"
        shutil.copy(src, book)
        wb = openpyxl.load_workbook(book)          # formulas kept; cached values dropped on save
        wb[sheet][f"C{row}"].value = typed
        wb.save(book)
        edited = inputs_mod.load(write_yaml(tmp_path / f"edited_{i}.yaml", variant(**{key: text})))
        results = steady_state(edited.si)
        edited_books.append(book)
        expected = _expected_named(src, results, _result_names(results))
        # the live staleness flag: TRUE exactly when a 0-60 input was edited
        expected[dn["dynamic_results_stale"]] = name in DYNAMIC_INPUTS
        expectations.append(expected)
    recalculated = recalculate_libreoffice(edited_books, outdir=tmp_path / "lo")
    for book, expected, edit in zip(edited_books, expectations, EDITS):
        _assert_agree(expected, recalculated[book], f"{edit[0]} -> {edit[1]}")


def test_output_names_follow_an_edit_to_infeasible(built_books, f150_model):
    """3000 mi is beyond the 2549 km bound: the cell says so in words, no error, no number."""
    path = built_books["f150"][1]
    dn = defined_names(path)
    sheet, si_cell = dn["requirements_range"]
    row = si_cell.lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ")
    actual = f150_model.calculate({(sheet, f"C{row}"): 3000.0}, outputs=[
        dn[n] for n in ("range_required_battery_mass", "range_feasible", "checks_master")])
    assert actual[dn["range_required_battery_mass"]] == "infeasible: range exceeds the 2549 km bound"
    assert actual[dn["range_feasible"]] is False
    assert actual[dn["checks_master"]] is True


def test_a_second_build_of_an_edited_vehicle_agrees(tmp_path):
    """A vehicle in other units (kg, km/h, W*h/kg) builds and cross-checks too."""
    y = write_yaml(tmp_path / "v.yaml", variant(battery__mass="700 kg", battery__specific_energy="150 W*h/kg",
                                                requirements__cruise_speed="120 km/h"))
    x = tmp_path / "v.xlsx"
    build_workbook(y, x)
    _assert_agree(cached_values(x), recalculate_formulas(x), "v")
