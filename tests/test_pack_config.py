"""The derived pack configuration is minimal, and the pack's formulas agree with Python in every engine.

Minimal: one unit fewer in series or one string fewer in parallel than the configuration derived for a
template fails a named requirement, checked by building that configuration (its sheets' PASS/FAIL).
Engines: ``evbook check`` recomputes every formula with the ``formulas`` package, Gnumeric and LibreOffice
and compares with the cached values and with Python to 1e-9; LibreOffice over UNO types a new parallel
count as a user would, saves, and ``check`` and ``build --from`` follow it.
"""

from __future__ import annotations

import pytest
import yaml
from click.testing import CliRunner
from openpyxl import load_workbook

from evbook.cli import main
from evbook.io.loader import load, loads
from evbook.model.pack import configuration
from evbook.model.pipeline import compute_models
from evbook.workbook.readback import name_ref, open_workbook
from vehicles import ROOT, write_yaml

TESLA = ROOT / "templates" / "f150-tesla-modules.yaml"
LEAF = ROOT / "templates" / "f150-leaf-modules.yaml"


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def lean(path) -> dict:
    """A template without its drive cycles and studies (faster builds; the pack is the same)."""
    data = yaml.safe_load(path.read_text())
    data.pop("cycles"), data.pop("studies")
    data["requirements"].pop("range_cycle")
    return data


def derived(data):
    inputs = loads(yaml.safe_dump(data, sort_keys=False), source="t.yaml")
    return configuration(inputs, compute_models(inputs).dynamic)


def value_of(book, name):
    wb = load_workbook(book, data_only=True)
    sheet, col, row, _ = name_ref(wb, name)
    return wb[sheet][f"{col}{row}"].value


def fails(tmp_path, data, series, parallel) -> list:
    """Build the configuration and return the requirements its sheets judge FAIL (pack_given_*_status)."""
    data = {**data, "battery": {**data["battery"], "series": series, "parallel": parallel}}
    src = write_yaml(tmp_path / f"c{series}x{parallel}.yaml", data)
    out = src.with_suffix(".xlsx")
    r = run("build", src, "-o", out)
    assert r.exit_code == 0, r.output
    wb = load_workbook(out, data_only=True)
    failed = []
    for name in wb.defined_names:
        if name.startswith("pack_given_") and name.endswith("_status"):
            sheet, ref = next(iter(wb.defined_names[name].destinations))
            if wb[sheet][ref.replace("$", "")].value == "FAIL":
                failed.append(name[len("pack_given_"):-len("_status")])
    return failed


@pytest.mark.parametrize("template", [TESLA, LEAF], ids=["tesla", "leaf"])
def test_the_derived_configuration_is_minimal(tmp_path, template):
    data = lean(template)
    cfg = derived(data)
    assert cfg.feasible, cfg.words
    s, p = cfg.series, cfg.parallel
    assert fails(tmp_path, data, s, p) == []                        # it meets every requirement
    if s > 1:
        assert fails(tmp_path, data, s - 1, p), f"{s - 1}S{p}P meets every requirement"
    if p > 1:
        assert fails(tmp_path, data, s, p - 1), f"{s}S{p - 1}P meets every requirement"


def test_one_module_fewer_in_series_names_the_window_for_the_tesla_pack(tmp_path):
    """17 modules: 17 x (16.8 V - 1200 A x 3.6 mohm) = 212.2 V >= 200 V at peak power; 16 give 199.7 V."""
    data = lean(TESLA)
    cfg = derived(data)
    assert (cfg.series, cfg.parallel) == (17, 1)
    assert 17 * (16.8 - 1200 * 3.6e-3) >= 200 > 16 * (16.8 - 1200 * 3.6e-3)
    assert 17 * 25.2 <= 450 < 18 * 25.2                              # and 18 would be above 450 V full
    assert fails(tmp_path, data, 16, 1) == ["window_empty"]


def test_a_requirement_no_configuration_meets_is_said_in_words():
    data = lean(TESLA)
    data["requirements"]["zero_to_sixty"] = "3 s"                   # beyond the tyres' grip (mu = 0.95)
    cfg = derived(data)
    assert not cfg.feasible and "0-60 mph within 3 s" in cfg.words


def test_without_a_controller_window_the_series_count_is_kept():
    data = lean(TESLA)
    for key in ("controller_voltage_min", "controller_voltage_max"):
        data["drivetrain"].pop(key)
    cfg = derived(data)
    assert cfg.series == 16 and cfg.feasible


@pytest.fixture(scope="module")
def tesla_book(tmp_path_factory):
    root = tmp_path_factory.mktemp("pack-engines")
    out = root / "tesla.xlsx"
    assert run("build", TESLA, "-o", out).exit_code == 0
    return out


@pytest.mark.formulas
def test_the_formulas_engine_agrees_with_python(tesla_book):
    r = run("check", tesla_book, "--engine", "formulas")
    assert r.exit_code == 0 and "OK" in r.output, r.output


@pytest.mark.gnumeric
def test_gnumeric_agrees_with_python(tesla_book):
    from _gnumeric import require_gnumeric

    require_gnumeric()
    r = run("check", tesla_book, "--engine", "gnumeric")
    assert r.exit_code == 0 and "OK" in r.output, r.output


@pytest.mark.libreoffice
def test_libreoffice_typed_parallel_count_is_live_checked_and_rebuilt(tesla_book, tmp_path):
    from _uno import start_uno_office

    sheet, col, row, _ = name_ref(open_workbook(tesla_book), "battery_series")
    _, _, prow, _ = name_ref(open_workbook(tesla_book), "battery_parallel")
    office = start_uno_office()
    try:
        edited = office.save_as(tesla_book, tmp_path / "edited.xlsx", [(sheet, f"C{prow}", 2)])
    finally:
        office.close()
    # LibreOffice recomputed the pack live: twice the capacity and mass of 16 modules
    assert value_of(edited, "pack_capacity") == pytest.approx(2 * 233 * 3600, rel=1e-12)
    assert value_of(edited, "battery_mass") == pytest.approx(32 * 25.6 * 1.15, rel=1e-12)
    r = run("check", edited)
    assert r.exit_code == 1 and "battery.parallel  1 → 2" in r.output and "stale" in r.output, r.output
    assert "problem" not in r.output
    rebuilt = tmp_path / "rebuilt.xlsx"
    assert run("build", "--from", edited, "-o", rebuilt).exit_code == 0
    assert run("check", rebuilt).exit_code == 0
    reference = tmp_path / "ref.xlsx"
    data = yaml.safe_load(TESLA.read_text())
    data["battery"]["parallel"] = 2
    assert run("build", write_yaml(tmp_path / "ref.yaml", data), "-o", reference).exit_code == 0
    r = run("diff", reference, rebuilt)
    assert r.exit_code == 0, r.output
    assert load(TESLA).si["battery_mass"] * 2 == pytest.approx(value_of(rebuilt, "battery_mass"), rel=1e-12)
