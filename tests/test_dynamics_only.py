"""A dynamics-only study (issue 12, item 6): a motor and acceleration targets, no range inputs.

The range model (eqs. 6-16) needs battery.specific_energy, requirements.range,
requirements.range_speed and requirements.average_grade; nothing else does.
A file with a motor may leave all four out: the workbook builds, the sheets
and rows that need them say why in words, no cell is an error, the master
check is TRUE, and check / export / build --from / diff work.
"""

from __future__ import annotations


import shutil

import openpyxl
import pytest
import yaml
from click.testing import CliRunner

from evbook.cli import main
from evbook.io.loader import load
from evbook.model.acceleration import powertrain_of
from evbook.physics import powertrain as pt
from _time_oracle import simulate_zero_to_sixty
from evbook.model.steady_state import steady_state

from vehicles import ROOT, TEMPLATE
from evbook.model.vehicle_parameters import vehicle_of

RANGE_KEYS = (("battery", "specific_energy"), ("requirements", "range"), ("requirements", "range_speed"),
              ("requirements", "average_grade"))


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def dynamics_only(src, tmp_path, name="dyn.yaml", drop=RANGE_KEYS, **extra):
    d = yaml.safe_load(src.read_text())
    for section, key in drop:
        d[section].pop(key, None)
    d.pop("cycles", None)
    d["requirements"].pop("range_cycle", None)
    d.pop("studies", None)
    d.update(extra)
    out = tmp_path / name
    out.write_text(yaml.safe_dump(d, sort_keys=False, allow_unicode=True))
    return out


def _value(wb, name):
    sheet, ref = next(iter(wb.defined_names[name].destinations))
    return wb[sheet][ref.replace("$", "")].value


def _texts(ws):
    return [c for row in ws.iter_rows(values_only=True) for c in row if isinstance(c, str)]


ERRORS = ("#NAME?", "#REF!", "#VALUE!", "#DIV/0!", "#N/A", "#NUM!", "#NULL!")


@pytest.mark.slow
@pytest.mark.parametrize("template", ["bolt_ev", "ioniq5_awd", "f150"])
def test_a_dynamics_only_file_builds_and_says_what_it_cannot_show(tmp_path, template):
    src = dynamics_only(ROOT / "templates" / f"{template}.yaml", tmp_path)
    book = tmp_path / "dyn.xlsx"
    res = run("build", src, "-o", book)
    assert res.exit_code == 0, res.output
    inputs = load(src)
    assert not inputs.has_range and all(n not in inputs.items for n in
                                        ("battery_specific_energy", "requirements_range"))
    wv = openpyxl.load_workbook(book, data_only=True)
    wf = openpyxl.load_workbook(book)
    # no range name anywhere, no formula referring to one, no error among the cached values
    for name in ("range_trip_energy", "range_max_distance", "required_battery_mass", "battery_specific_energy",
                 "requirements_range"):
        assert name not in wv.defined_names, name
    for ws in wf.worksheets:
        for row in ws.iter_rows():
            for c in row:
                if isinstance(c.value, str) and c.value.startswith("="):
                    assert "requirements_range" not in c.value.replace("requirements_range_cycle", ""), c.coordinate
                    assert "battery_specific_energy" not in c.value, (ws.title, c.coordinate)
    for ws in wv.worksheets:
        assert not [c for c in _texts(ws) if c in ERRORS], ws.title
    assert _value(wv, "checks_master") is True
    # the sheets that need the range inputs say why
    why = "no range inputs"
    for sheet in ("SteadyState", "Requirements", "Sweeps", "Summary"):
        assert any(why in t for t in _texts(wv[sheet])), sheet
    # the dynamic results are there, from the same engines as with the range inputs
    expected = float(pt.acceleration_runs(vehicle_of(inputs.si), powertrain_of(inputs), 0.0, 26.8224).time)
    assert _value(wv, "zero_to_sixty_time") == pytest.approx(expected, rel=1e-12)
    if inputs.motor is not None:      # and an independent integrator in time (converged) to 1e-9 s
        assert expected == pytest.approx(simulate_zero_to_sixty(inputs.si, inputs.motor, rtol=1e-12,
                                                                atol=1e-12).time_to_60, abs=1e-9)
    # the cruise requirement (eq. 4) needs none of the range inputs: same value as the full file
    full = load(ROOT / "templates" / f"{template}.yaml")
    assert _value(wv, "cruise_motor_power") == pytest.approx(steady_state(full.si)["cruise_motor_power"], rel=1e-12)
    res = run("check", book)
    assert res.exit_code == 0, res.output
    # export gives the dynamics-only file back
    back = tmp_path / "back.yaml"
    assert run("export", book, "-o", back).exit_code == 0
    exported = yaml.safe_load(back.read_text())
    assert "specific_energy" not in exported["battery"] and "range" not in exported["requirements"]
    again = load(back)
    assert again.si == inputs.si and not again.has_range


@pytest.mark.slow
def test_dynamics_only_round_trip_after_an_edit(tmp_path):
    src = dynamics_only(ROOT / "templates" / "ioniq5_awd.yaml", tmp_path)
    book = tmp_path / "dyn.xlsx"
    assert run("build", src, "-o", book).exit_code == 0
    original = tmp_path / "original.xlsx"
    shutil.copyfile(book, original)
    wb = openpyxl.load_workbook(book)
    sheet, ref = next(iter(wb.defined_names["battery_mass"].destinations))
    row = int(ref.replace("$", "").lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ"))
    wb[sheet][f"C{row}"].value = 600
    wb.save(book)
    res = run("check", book)
    assert res.exit_code == 1 and "battery.mass  470 kg → 600 kg" in res.output and "stale:" in res.output
    rebuilt = tmp_path / "rebuilt.xlsx"
    res = run("build", "--from", book, "-o", rebuilt)
    assert res.exit_code == 0, res.output
    assert run("check", rebuilt).exit_code == 0
    res = run("diff", original, rebuilt)
    assert res.exit_code == 1 and "battery.mass" in res.output and "zero_to_sixty_time" in res.output
    d = yaml.safe_load(src.read_text())
    d["battery"]["mass"] = "600 kg"
    inputs = load(src)
    wr = openpyxl.load_workbook(rebuilt, data_only=True)
    heavier = dict(inputs.si, battery_mass=600.0)
    assert _value(wr, "zero_to_sixty_time") == pytest.approx(
        float(pt.acceleration_runs(vehicle_of(heavier), powertrain_of(inputs), 0.0, 26.8224).time), rel=1e-12)


@pytest.mark.parametrize("keep", [("requirements", "range"), ("battery", "specific_energy")])
def test_part_of_the_range_inputs_is_refused_in_one_line(tmp_path, keep):
    src = dynamics_only(ROOT / "templates" / "bolt_ev.yaml", tmp_path, drop=[k for k in RANGE_KEYS if k != keep])
    out = tmp_path / "x.xlsx"
    res = run("build", src, "-o", out)
    assert res.exit_code == 2
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.output
    assert "requirements.range_speed" in lines[0] and "range model" in lines[0]
    assert not out.exists()


def test_without_a_motor_the_range_inputs_stay_required(tmp_path):
    src = dynamics_only(TEMPLATE, tmp_path)
    d = yaml.safe_load(src.read_text())
    d.pop("motor")
    src.write_text(yaml.safe_dump(d, sort_keys=False))
    res = run("build", src, "-o", tmp_path / "x.xlsx")
    assert res.exit_code == 2 and "battery.specific_energy: missing required key" in res.output


def test_cycles_need_the_range_inputs(tmp_path):
    src = dynamics_only(ROOT / "templates" / "bolt_ev.yaml", tmp_path, cycles=["udds"])
    res = run("build", src, "-o", tmp_path / "x.xlsx")
    assert res.exit_code == 2 and "cycles" in res.output and "battery.specific_energy" in res.output


def test_studies_of_a_dynamics_only_file_leave_out_the_range_outputs(tmp_path):
    src = dynamics_only(ROOT / "templates" / "bolt_ev.yaml", tmp_path,
                        studies={"sensitivity": {"step": 0.1}})
    inputs = load(src)
    assert "range_max_distance" not in inputs.studies.sensitivity.outputs
    assert "zero_to_sixty_time" in inputs.studies.sensitivity.outputs
    out = tmp_path / "s.xlsx"
    res = run("build", src, "-o", out)
    assert res.exit_code == 0, res.output
    assert run("check", out).exit_code == 0
    bad = dynamics_only(ROOT / "templates" / "bolt_ev.yaml", tmp_path, name="bad.yaml",
                        studies={"sweeps": [{"output": "range_max_distance",
                                             "x": {"input": "battery.mass", "start": "300 kg", "stop": "500 kg",
                                                   "points": 3}}]})
    res = run("build", bad, "-o", tmp_path / "b.xlsx")
    assert res.exit_code == 2 and "range_max_distance" in res.output and "range model" in res.output


@pytest.mark.libreoffice
def test_libreoffice_recalculates_a_dynamics_only_workbook_clean(tmp_path):
    from _lo import require_libreoffice

    require_libreoffice()
    src = dynamics_only(ROOT / "templates" / "bolt_ev.yaml", tmp_path)
    book = tmp_path / "dyn.xlsx"
    assert run("build", src, "-o", book).exit_code == 0
    res = run("check", book, "--engine", "libreoffice")
    assert res.exit_code == 0, res.output


def test_results_kept_without_range_inputs_do_not_depend_on_them():
    """Every steady-state result a dynamics-only study keeps is the full model's value, whatever the range
    inputs are (two very different sets); exactly the range model's results are left out."""
    from evbook.physics.steady import RANGE_RESULTS

    full = load(ROOT / "templates" / "bolt_ev.yaml").si
    bare = {k: v for k, v in full.items() if k not in ("battery_specific_energy", "requirements_range",
                                                       "requirements_range_speed", "requirements_average_grade")}
    kept = steady_state(bare)
    other = dict(full, battery_specific_energy=2e6, requirements_range=7e5, requirements_range_speed=35.0,
                 requirements_average_grade=0.03)
    for si in (full, other):
        ref = steady_state(si)
        assert set(ref) - set(kept) == set(RANGE_RESULTS) & set(ref)
        assert {k: ref[k] for k in kept} == kept
    assert {"cruise_motor_power", "cruise_battery_power", "cruise_battery_current", "rolling_resistance"} <= set(kept)
