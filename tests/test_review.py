"""evbook review: the report in the order a reviewer reads it, its size bound, tolerances, --fail-on and JSON.

Expected values are hand calculations of the paper's eqs. 2-4 on the F-150's inputs (cruise power, and the
battery-power margin against the 140 kW candidate), the edit typed into the YAML, and an engineer's edit of a
workbook saved by openpyxl (no rebuild: the Python-computed verdicts must read STALE).
"""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from evbook.cli import main
from evbook.verify.review import (DEFAULT_MAX_BYTES, HEADLINE, SCHEMA_VERSION, Tolerances, exit_code, headline_group,
                                  render_json, render_markdown, review)
from evbook.verify.values import values_of

ROOT = Path(__file__).resolve().parents[1]
TEMPLATE = ROOT / "templates" / "f150.yaml"
LB, FT, MPH = 0.45359237, 0.3048, 0.44704
RHO = 0.00236 * LB * 9.80665 / FT / FT ** 3        # slug/ft^3 -> kg/m^3


def wheel_power(speed_mph: float, battery_lb: float) -> float:
    """eq. 4 on flat road: (D_A + R_x) V [W], D_A = rho V^2 C_D A / 2 (eq. 2), R_x = f_r W g (eq. 3)."""
    v = speed_mph * MPH
    return (0.5 * RHO * v ** 2 * 0.45 * 34 * FT ** 2 + 0.015 * (4000 + battery_lb) * LB * 9.80665) * v


def variant(tmp_path_factory, name, old, new):
    path = tmp_path_factory.mktemp(name) / "f150.yaml"
    text = TEMPLATE.read_text()
    assert old in text
    path.write_text(text.replace(old, new))
    return path


@pytest.fixture(scope="module")
def base():
    return values_of(TEMPLATE)


@pytest.fixture(scope="module")
def heavier(tmp_path_factory):
    return values_of(variant(tmp_path_factory, "mass", "  mass: 1000 lb", "  mass: 1500 lb"))


@pytest.fixture(scope="module")
def faster(tmp_path_factory):
    return values_of(variant(tmp_path_factory, "speed", "cruise_speed: 80 mph", "cruise_speed: 110 mph"))


@pytest.mark.slow
def test_every_headline_name_exists_in_the_templates(base, tmp_path_factory):
    """The headline set names what the workbooks define: each exact name in the F-150 (the continuous-duty
    and towing demands in the F-150 with its motor's ratings and a trailer, the pack's in the F-150 with Tesla
    modules, the mass budget's in the F-150 conversion), each pattern matched by the F-150
    (drive cycles) or the Ioniq 5 (acceleration targets, each axle's gear window); and its groups follow the
    README's order."""
    ioniq = values_of(ROOT / "templates" / "ioniq5_awd.yaml")
    ratings = "  continuous_power: 41 kW\n  continuous_torque: 150 N*m\n  peak_duration: 60 s\n"
    rated = variant(tmp_path_factory, "rated", "  torque_unit: N*m\n", "  torque_unit: N*m\n" + ratings)
    towing = ("  towing: {trailer_mass: 3000 lb, frontal_area_increment: 1 m^2, speed: 55 mph, grade: 3 %, "
              "range: 50 mi}\n")
    rated.write_text(rated.read_text().replace("  zero_to_sixty: 10 s\n", "  zero_to_sixty: 10 s\n" + towing))
    optional = values_of(rated)
    pack = values_of(ROOT / "templates" / "f150-tesla-modules.yaml")
    weight = values_of(ROOT / "templates" / "f150-conversion.yaml")
    for group, names in HEADLINE:
        for name in names:
            if re.fullmatch(r"[a-z0-9_]+", name):
                book = (optional if group.startswith("continuous") else pack if group.startswith("battery")
                        else weight if group.startswith("weight") else base)
                assert name in book.names, (group, name)
            else:
                assert any(re.fullmatch(name, n) for n in (*base.names, *ioniq.names)), (group, name)
    assert [g for g, _ in HEADLINE][0].startswith("steady state")
    assert headline_group("acceleration_0kmh_100kmh_time") == "acceleration targets"
    assert headline_group("req_status_acceleration_0kmh_100kmh_time") is None
    assert headline_group("cycle_range_margin") is None and headline_group("cycle_udds_range") is None
    assert headline_group("cycle_combined_range") == headline_group("cycle_combined_consumption") \
        == "drive cycles, combined"


def test_a_cycle_s_own_rows_are_detail_not_headline(base, heavier):
    """A heavier battery changes every cycle's consumption and range (the cycle integrals scale with the mass,
    eqs. 1-4 over the trace): each such row is reported among the other results, the combined consumption and
    range in the headline, so the headline stays the size of a design review's list however many cycles."""
    r = review(base, heavier)
    head, other = {c.name for c in r.headline}, {c.name for c in r.other}
    cycles = [n for n in base.names if re.fullmatch(r"cycle_[a-z0-9]+(_[a-z0-9]+)?_consumption", n)
              and n != "cycle_combined_consumption"]
    assert len(cycles) >= 4                                    # udds, hwfet, us06, wltc_3b in the F-150
    for name in cycles:
        assert name in other and name not in head
        assert name.replace("_consumption", "_range") in other
    assert {"cycle_combined_consumption", "cycle_combined_range"} <= head
    assert not any(n.startswith("cycle_") and n not in ("cycle_combined_consumption", "cycle_combined_range")
                   for n in head)


def test_battery_mass_change_reads_inputs_then_headline(base, heavier):
    r = review(base, heavier)
    assert r.verdicts == []
    assert [(t.key, t.old, t.new) for t in r.inputs] == [("battery.mass", "1000 lb", "1500 lb")]
    first = r.headline[0]
    assert first.name == "cruise_motor_power"
    assert first.relative() == pytest.approx(wheel_power(80, 1500) / wheel_power(80, 1000) - 1, rel=1e-9)
    assert all(headline_group(c.name) for c in r.headline)
    assert not any(headline_group(c.name) for c in r.other)
    # the eq. 15 minimum battery mass does not depend on the candidate's mass: not reported as changed
    assert "range_required_battery_mass" not in {c.name for c in r.headline}
    md = render_markdown(r)
    lines = md.splitlines()
    at = {key: next(i for i, line in enumerate(lines) if line.startswith(key))
          for key in ("**Verdicts", "**Inputs typed", "**Headline", "**Other")}
    assert at["**Verdicts"] < at["**Inputs typed"] < at["**Headline"] < at["**Other"]
    assert lines[at["**Inputs typed"] + 4].startswith("| `battery.mass` | `1000 lb` | `1500 lb` |")
    assert lines[at["**Headline"] + 4].startswith("| `cruise_motor_power` | 51.47141 kW | 52.66453 kW |")
    assert at["**Headline"] < 20
    assert len(md.encode()) < DEFAULT_MAX_BYTES
    assert exit_code(r) == 0 and exit_code(r, ("inputs",)) == 1 and exit_code(r, ("outputs",)) == 1


def test_cruise_speed_flips_verdicts_with_margins(base, faster):
    r = review(base, faster)
    flipped = {v.name: v for v in r.verdicts}
    power = flipped["req_status_battery_power"]
    assert (power.old, power.new, power.regression) == ("PASS", "FAIL", True)
    # margin = candidate 140 kW - P_wheel / eta
    assert power.margin_old == pytest.approx(140 - wheel_power(80, 1000) / 0.75 / 1000, rel=1e-9)
    assert power.margin_new == pytest.approx(140 - wheel_power(110, 1000) / 0.75 / 1000, rel=1e-9)
    assert power.margin_new < 0 < power.margin_old
    assert exit_code(r) == 1 and exit_code(r, ("never",)) == 0
    md = render_markdown(r).splitlines()
    first_row = next(line for line in md if line.startswith("| `"))
    assert first_row.startswith("| `req_status_") and "**FAIL**" in first_row


def test_a_workbook_edited_without_rebuild_turns_python_verdicts_stale(template_book, tmp_path):
    import openpyxl

    edited = tmp_path / "edited.xlsx"
    wb = openpyxl.load_workbook(template_book)
    ws = wb["Inputs"]
    assert ws["C25"].value == 1000 and ws["D25"].value == "lb"    # battery.mass as typed
    ws["C25"].value = 1500
    wb.save(edited)
    r = review(values_of(template_book), values_of(edited))
    stale = [v for v in r.verdicts if v.new == "STALE"]
    assert stale and all(v.old in ("PASS", "MET", "MISSED") and v.regression for v in stale)
    assert {v.old for v in stale if v.name == "cycle_us06_trace_status"} == {"MISSED"}    # us06 is missed at 1000 lb
    assert {"req_status_top_speed", "req_status_gear_ratio_min"} <= {v.name for v in stale}
    assert [(t.key, t.new) for t in r.inputs] == [("battery.mass", "1500 lb")]


def test_markdown_bound_keeps_whole_rows_and_says_what_it_left_out(base, heavier):
    r = review(base, heavier)
    md = render_markdown(r, max_bytes=2500)
    assert len(md.encode("utf-8")) <= 2500
    lines = md.splitlines()
    assert all(line.endswith("|") for line in lines if line.startswith("|"))
    assert "| `battery.mass` |" in md                      # the inputs come before any output
    assert "more outputs left out" in md and "more results left out" in md
    shown = sum(line.startswith("| `") for line in lines)
    assert shown < 1 + len(r.headline) + len(r.other)
    full = render_markdown(r, max_bytes=None)
    assert all(line in full.splitlines() for line in lines if line.startswith("| `"))


def test_tolerances_by_unit_and_name(base, heavier, tmp_path):
    tol = tmp_path / "tol.yaml"
    # cruise power moves by +1.19 kW; 2 kW absolute hides it, and the 0-60 time's 0.9 s stays
    tol.write_text("units:\n  kW: {abs: 2}\nnames:\n  zero_to_sixty_time: {abs: 0.5}\n")
    r = review(base, heavier, Tolerances.from_file(tol))
    names = {c.name for c in r.headline}
    assert "cruise_motor_power" not in names and "zero_to_sixty_time" in names
    assert "cruise_battery_current" in names           # in A: the default rel 1e-6
    t = Tolerances()
    t.add_option("zero_to_sixty_time=abs:1")
    assert "zero_to_sixty_time" not in {c.name for c in review(base, heavier, t).headline}


def test_json_report(base, faster):
    doc = json.loads(render_json(review(base, faster)))
    assert doc["schema_version"] == SCHEMA_VERSION == 1
    assert {"old", "new", "fail_on", "failed_on", "exit_code", "tolerances", "counts", "verdicts", "inputs",
            "headline", "other", "structure"} <= set(doc)
    assert doc["failed_on"] == ["regressions"] and doc["exit_code"] == 1
    v = next(v for v in doc["verdicts"] if v["name"] == "req_status_battery_power")
    assert v["old"] == "PASS" and v["new"] == "FAIL" and v["margin_unit"] == "kW"


@pytest.mark.slow
def test_review_command_exit_codes_and_bad_options(tmp_path):
    old = tmp_path / "a.yaml"
    new = tmp_path / "b.yaml"
    shutil.copyfile(TEMPLATE, old)
    new.write_text(TEMPLATE.read_text().replace("cruise_speed: 80 mph", "cruise_speed: 110 mph"))
    run = CliRunner().invoke
    md, js = tmp_path / "r.md", tmp_path / "r.json"
    r = run(main, ["review", str(old), str(new), "--markdown", str(md), "--json", str(js)])
    assert r.exit_code == 1, r.output
    assert md.read_text().startswith("## evbook review") and json.loads(js.read_text())["exit_code"] == 1
    assert run(main, ["review", str(old), str(new), "--fail-on", "inputs,never"]).exit_code == 1
    assert run(main, ["review", str(old), str(old)]).exit_code == 0
    for args, word in ((["--fail-on", "sometimes"], "--fail-on"), (["--tol", "x=abs:-1"], "abs"),
                       (["--tolerances", str(tmp_path / "none.yaml")], "none.yaml")):
        r = run(main, ["review", str(old), str(old), *args])
        assert r.exit_code == 2 and word in r.output and r.output.strip().count("\n") == 0, r.output


def test_a_committed_snapshot_reviews_like_the_vehicle(base, heavier):
    """Old side read from its snapshot text (12 digits) or computed: the same verdicts, inputs and headline."""
    from evbook.verify.values import parse_snapshot, snapshot_text

    from_text = review(parse_snapshot(snapshot_text(base)), heavier)
    computed = review(base, heavier)
    assert [c.name for c in from_text.headline] == [c.name for c in computed.headline]
    assert [(t.key, t.old, t.new) for t in from_text.inputs] == [("battery_mass", "1000 lb", "1500 lb")]
    assert from_text.verdicts == computed.verdicts == []


def test_a_verdict_that_stops_applying_is_no_regression(tmp_path):
    """An AWD vehicle whose axles get reduction gears of their own: the shared ratio's window turns n/a
    (neither met nor failed), which must not fail the default --fail-on regressions."""
    import yaml

    data = yaml.safe_load((ROOT / "templates" / "ioniq5_awd.yaml").read_text())
    old = tmp_path / "old.yaml"
    old.write_text(yaml.safe_dump(data, sort_keys=False))
    data["front_motor"]["gear_ratio"], data["rear_motor"]["gear_ratio"] = 9.0, 11.0
    new = tmp_path / "new.yaml"
    new.write_text(yaml.safe_dump(data, sort_keys=False))
    r = review(values_of(old), values_of(new))
    turned = {v.name: (v.old, v.new) for v in r.verdicts}
    assert turned["req_status_gear_ratio_min"] == ("PASS", "n/a")
    assert not any(v.regression for v in r.verdicts if v.new == "n/a")
    assert exit_code(r, ("regressions",)) == (1 if any(v.regression for v in r.verdicts) else 0)
