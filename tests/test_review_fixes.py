"""Edits an engineer can make that must not go unnoticed, and nothing lost."""

from __future__ import annotations

import hashlib

import openpyxl
import pytest
from click.testing import CliRunner

from evbook.io import loader as inputs_mod
from evbook.cli import main
from evbook.verify.engines import defined_names
from evbook.errors import InputError
from vehicles import ROOT, TEMPLATE, template_data

import yaml


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def sha(p):
    return hashlib.sha256(p.read_bytes()).hexdigest()


def _row(path, name):
    sheet, ref = defined_names(path)[name]
    return sheet, int(ref.lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ"))


@pytest.fixture
def book(template_book):
    return template_book


@pytest.fixture(scope="module")
def engine(built_books, f150_engine):
    return built_books["f150"][1], f150_engine


def test_stale_results_say_stale_and_the_master_check_fails(engine):
    path, model = engine
    dn = defined_names(path)
    sheet, row = _row(path, "battery_mass")
    result = model.calculate({(sheet, f"C{row}"): 4000.0})
    assert result[dn["dynamic_results_stale"]] is True
    assert result[dn["zero_to_sixty_status"]] == "STALE"
    assert result[dn["checks_master"]] is False


def test_an_edited_unit_fails_the_master_check(engine):
    path, model = engine
    dn = defined_names(path)
    sheet, row = _row(path, "vehicle_frontal_area")
    result = model.calculate({(sheet, f"D{row}"): "m^2", (sheet, f"C{row}"): 3.1587})
    assert result[dn["checks_master"]] is False
    result = model.calculate({})
    assert result[dn["checks_master"]] is True


@pytest.mark.slow
def test_check_names_an_edited_unit_and_a_failing_workbook_check(book):
    sheet, row = _row(book, "vehicle_frontal_area")
    wb = openpyxl.load_workbook(book)
    wb[sheet][f"D{row}"] = "m^2"
    wb[sheet][f"C{row}"] = 3.1587
    wb.save(book)
    result = run("check", book)
    assert result.exit_code == 1
    assert "vehicle.frontal_area  34 ft^2 → 3.1587 m^2" in result.output
    problems = result.output.split("problem")[1]
    assert "check FALSE" in problems and "vehicle.frontal_area" in problems


def test_check_reports_the_workbooks_own_false_checks(book):
    sheet, row = _row(book, "requirements_average_grade")
    wb = openpyxl.load_workbook(book)
    wb[sheet][f"C{row}"] = -5
    wb.save(book)
    result = run("check", book)
    assert result.exit_code == 1
    assert "check FALSE" in result.output and "Road load over the trip is positive" in result.output


def test_same_inputs_other_content_is_backed_up(book):
    wb = openpyxl.load_workbook(book)
    wb.create_sheet("My notes")["A1"] = "do not lose me"
    wb.save(book)
    before = sha(book)
    result = run("build", TEMPLATE, "-o", book)
    assert result.exit_code == 0, result.output
    backup = book.with_name("f150.backup.xlsx")
    assert sha(backup) == before and "kept as" in result.output
    assert "My notes" in openpyxl.load_workbook(backup).sheetnames


def test_rebuild_from_a_book_onto_itself_keeps_a_backup(book, monkeypatch):
    monkeypatch.chdir(book.parent)
    (book.parent / "output").mkdir()
    target = book.parent / "output" / "f150.xlsx"
    book.rename(target)
    wb = openpyxl.load_workbook(target)
    wb.create_sheet("Extra")
    wb.save(target)
    before = sha(target)
    result = run("build", "--from", target)          # default output is the same file
    assert result.exit_code == 0, result.output
    assert sha(target.with_name("f150.backup.xlsx")) == before


def test_export_refuses_a_workbook_target(book):
    result = run("export", book, "-o", book, "--force")
    assert result.exit_code == 2 and ".yaml" in result.output
    assert openpyxl.load_workbook(book)            # still a workbook


def test_output_that_is_a_folder_is_one_line(tmp_path):
    (tmp_path / "dir.xlsx").mkdir()
    result = run("build", TEMPLATE, "-o", tmp_path / "dir.xlsx")
    assert result.exit_code == 2 and len(result.output.strip().splitlines()) == 1


@pytest.mark.parametrize("unit", ["Hz", "1/s", "1/min"])
def test_ambiguous_rotation_units_are_rejected(unit):
    data = template_data()
    data["motor"]["speed_unit"] = unit
    with pytest.raises(InputError) as exc:
        inputs_mod.loads(yaml.safe_dump(data), "f150.yaml")
    assert "motor.speed_unit" in str(exc.value) and "rpm" in str(exc.value)


def test_revolutions_per_second_is_two_pi_rad_per_s():
    data = template_data()
    data["motor"]["speed_unit"] = "revolution/s"
    inp = inputs_mod.loads(yaml.safe_dump(data), "f150.yaml")
    assert inp.motor.speed[1] == pytest.approx(1000 * 2 * 3.141592653589793)


def test_check_rejects_a_negative_rtol(book):
    assert run("check", book, "--rtol", "-1").exit_code == 2


def test_golden_zero_to_sixty_agrees_with_an_independent_integration():
    """The golden's 0-60 time against the paper-model quadrature written in tests/test_dynamics.py."""
    from test_dynamics import PaperModel

    inp = inputs_mod.load(TEMPLATE)
    expected = PaperModel(inp.si, inp.motor).quadrature()
    text = (ROOT / "tests" / "golden" / "f150.values.tsv").read_text()
    cell = next(ln for ln in text.splitlines() if ln.startswith("zero_to_sixty_time\t")).split("\t")[4]
    line = next(ln for ln in text.splitlines() if ln.startswith(f"{cell}\t"))       # the cell table: every digit
    assert float(line.split("\t")[-1]) == pytest.approx(expected, abs=2e-5)
