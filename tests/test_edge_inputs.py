"""Edge inputs typed in the workbook: words, never error values; the master check FALSE with its reason.

Each case is recalculated by both engines: the ``formulas`` package (in-process)
and LibreOffice, driven over UNO as a user would (open the workbook, type into
or clear the cell, recalculate; tests/_uno_edit.py). Every formula cell of
every sheet is inspected for an error value.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import openpyxl
import pytest

from _lo import require_libreoffice
from evbook.verify.engines import is_error

HERE = Path(__file__).resolve().parent

#: (case, defined name of the input, value typed in its unit as given, the check that must turn FALSE)
CASES = [
    ("descending trip, -5 deg average grade", "requirements_average_grade", -5.0,
     "Road load over the trip is positive (the range model applies)"),
    ("drivetrain efficiency 0", "drivetrain_efficiency", 0.0, "Input drivetrain.efficiency is valid"),
    ("efficiency 1.5, out of range", "drivetrain_efficiency", 1.5, "Input drivetrain.efficiency is valid"),
    ("battery voltage 0", "battery_voltage", 0.0, "Input battery.voltage is valid"),
    ("battery mass cleared", "battery_mass", None, "Input battery.mass is valid"),
    ("cruise speed 0", "requirements_cruise_speed", 0.0, "Input requirements.cruise_speed is valid"),
]


@pytest.fixture(scope="module")
def book(built_books):
    path = built_books["f150"][1]
    wb = openpyxl.load_workbook(path)

    def value_cell(name):
        sheet, ref = next(iter(wb.defined_names[name].destinations))
        return sheet, ref.replace("$", "").replace("E", "C")        # the user's cell beside the SI cell

    def named(name):
        sheet, ref = next(iter(wb.defined_names[name].destinations))
        return sheet, ref.replace("$", "")

    checks = {wb["Checks"].cell(r, 1).value: ("Checks", f"B{r}") for r in range(5, wb["Checks"].max_row + 1)}
    return path, value_cell, named, checks


@pytest.fixture(scope="module")
def formulas_model(f150_engine):
    """The session's formulas model of the same workbook, ``built_books["f150"]`` (calculate() leaves it as
    loaded, tests/test_engines.py::test_formulas_input_override)."""
    return f150_engine


@pytest.mark.parametrize("case, name, value, reason", CASES, ids=[c[0] for c in CASES])
def test_formulas_engine_no_error_cell_and_master_false(book, formulas_model, case, name, value, reason):
    path, value_cell, named, checks = book
    # a cleared cell is 0 in arithmetic (Excel, LibreOffice); the formulas package has no blank input
    typed = 0.0 if value is None else value
    res = formulas_model.calculate({value_cell(name): typed})
    errors = sorted(k for k, v in res.items() if is_error(v))
    assert errors == [], f"{case}: {len(errors)} error cells, first {errors[:5]}"
    assert res[named("checks_master")] is False, case
    assert res[checks[reason]] is False, f"{case}: the Checks sheet should say: {reason}"


def test_descending_trip_reads_in_words_not_negative_numbers(book, formulas_model):
    path, value_cell, named, _ = book
    res = formulas_model.calculate({value_cell("requirements_average_grade"): -5.0}, outputs=[named(n) for n in (
        "range_max_distance", "range_required_specific_energy", "req_status_max_distance", "req_status_battery_mass")])
    dist = res[named("range_max_distance")]
    dse = res[named("range_required_specific_energy")]
    assert isinstance(dist, str) and "unlimited" in dist and "descends" in dist
    assert isinstance(dse, str) and "none needed" in dse
    assert res[named("req_status_max_distance")] == "PASS"          # any battery goes on for ever
    assert res[named("req_status_battery_mass")] == "PASS"
    # and on the flat template it is the eq. 11 number, positive
    base = formulas_model.calculate()
    assert isinstance(base[named("range_max_distance")], float) and base[named("range_max_distance")] > 0


def _uno_python() -> str:
    py = "/usr/bin/python3"
    probe = subprocess.run([py, "-c", "import sys; sys.path.append('/usr/lib/libreoffice/program'); import uno"],
                           capture_output=True)
    if probe.returncode != 0:
        msg = "python3-uno is not installed (apt-get install python3-uno)"
        if os.environ.get("CI") == "true":
            pytest.fail(msg, pytrace=False)
        pytest.skip(msg)
    return py


@pytest.mark.libreoffice
def test_libreoffice_over_uno_no_error_cell_and_master_false(book, tmp_path):
    soffice = require_libreoffice()
    py = _uno_python()
    path, value_cell, named, checks = book
    jobs = [{"book": str(path), "soffice": soffice, "edits": [[*value_cell(name), value]],
             "names": ["checks_master"], "cells": [checks[reason]]} for _, name, value, reason in CASES]
    job = tmp_path / "jobs.json"
    job.write_text(json.dumps(jobs))
    out = subprocess.run([py, str(HERE / "_uno_edit.py"), str(job)], capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr[-2000:]
    results = json.loads(out.stdout)
    for (case, _, _, reason), res in zip(CASES, results):
        assert res["errors"] == [], f"{case}: {len(res['errors'])} error cells, first {res['errors'][:5]}"
        assert res["names"]["checks_master"] == {"text": "FALSE", "error": 0}, case
        assert res["cells"][0]["text"] == "FALSE", f"{case}: the Checks sheet should say: {reason}"


def test_master_check_formula_is_guarded_by_boolean_checks(book):
    path, _, named, checks = book
    wb = openpyxl.load_workbook(path)
    for label, (sheet, ref) in checks.items():
        if label is None:
            continue
        formula = wb[sheet][ref].value
        assert formula.startswith("=IFERROR(") and formula.endswith(",FALSE)"), (label, formula)
