"""The derived pack configuration is minimal, and the pack's formulas agree with Python in every engine.

Minimal: one unit fewer in series or one string fewer in parallel than the configuration derived for a
template fails a named requirement, checked by building that configuration (its sheets' PASS/FAIL).
Engines: ``evbook check`` recomputes every formula with the ``formulas`` package, Gnumeric and LibreOffice
and compares with the cached values and with Python to 1e-9; LibreOffice over UNO types a new parallel
count as a user would, saves, and ``check`` and ``build --from`` follow it.
"""

from __future__ import annotations

import math

import pytest
import yaml
from click.testing import CliRunner
from openpyxl import load_workbook

from evbook.cli import main
from evbook.io.loader import loads
from evbook.model.pack import configuration
from evbook.model.pipeline import compute_models
from evbook.workbook.book_file import name_ref, open_workbook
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


@pytest.mark.slow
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
    # the rebuilt pack: 16 x 2 modules of 25.6 kg with 15 % packaging, as LibreOffice computed it live
    assert value_of(rebuilt, "battery_mass") == pytest.approx(32 * 25.6 * 1.15, rel=1e-12)


def test_the_counts_of_a_range_study_follow_eq_15_and_the_cruise_current_by_hand():
    """No motor (a range study), no controller window: the series count 96 is kept and P derived.

    Per cell (tests/test_pack.py's datasheet): m' = 48 g x 1.25 = 0.06 kg, usable energy 3.6 V x 3 A*h x 0.8,
    so D_se = 31104 J / 0.06 kg = 518.4 kJ/kg. The range needs the paper's eq. 15 mass, W_b,min / m' cells;
    the cruise needs a cell current 2p / (V_min + sqrt(V_min^2 - 4 R p)) <= 10 A, p = P_b / N, P_b = (D_A +
    f_r g (W0 + N m')) V / eta at 80 mph (eqs. 2-4).
    """
    from test_pack import PACK, pack_vehicle

    data = pack_vehicle()
    del data["motor"]
    inputs = loads(yaml.safe_dump(data, sort_keys=False), source="t.yaml")
    cfg = configuration(inputs, None)
    rho = 0.00236 * 14.59390293720636 / 0.3048 ** 3            # slug/ft^3 -> kg/m^3
    area, cd, fr, g, eta = 34 * 0.3048 ** 2, 0.45, 0.015, 9.80665, 0.75
    w0, d = 4000 * 0.45359237, 100 * 1609.344
    m_cell, dse = 0.048 * 1.25, 3.6 * 3 * 3600 * 0.8 / (0.048 * 1.25)
    drag_range = 0.5 * rho * (40 * 0.44704) ** 2 * cd * area
    w_min = d * (drag_range + g * fr * w0) / (eta * dse - d * g * fr)      # eq. 15, theta* = 0
    n_range = math.ceil(w_min / m_cell)
    v = 80 * 0.44704

    def cell_current(n):
        p = (0.5 * rho * v ** 2 * cd * area + fr * g * (w0 + n * m_cell)) * v / eta / n
        disc = 2.5 ** 2 - 4 * 0.02 * p          # below 0: beyond a cell's matched-load power V^2 / 4R
        return 2 * p / (2.5 + math.sqrt(disc)) if disc >= 0 else math.inf

    n_cruise = next(n for n in range(1, 100000) if cell_current(n) <= 10)
    needs = {nd.key: nd.cells for nd in cfg.needs}
    assert needs == {"range": n_range, "cruise_current": n_cruise}
    assert (cfg.series, cfg.parallel) == (PACK["series"], math.ceil(max(n_range, n_cruise) / 96))
