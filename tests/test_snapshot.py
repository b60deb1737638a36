"""The text snapshot of a vehicle's results by defined name (evbook snapshot) and the git textconv (evbook textconv).

Expected values come from hand calculations of the F-150's inputs (the paper's eqs. 2-4), from independent builds
(the YAML built in memory vs the workbook evbook build writes vs that workbook saved by openpyxl without cached
values), and from the template's own text (its motor table has 9 rows).
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from evbook.cli import main
from evbook.verify.values import COLUMNS, parse_snapshot, snapshot_text, values_of

ROOT = Path(__file__).resolve().parents[1]
TEMPLATE = ROOT / "templates" / "f150.yaml"

# exact unit factors (NIST SP 811)
LB = 0.45359237            # kg
FT = 0.3048                # m
MPH = 0.44704              # m/s
SLUG = LB * 9.80665 / FT   # kg


@pytest.fixture(scope="module")
def f150_snapshot():
    return snapshot_text(values_of(TEMPLATE))


def _lines(text):
    rows = [line.split("\t") for line in text.splitlines() if line and not line.startswith("#")]
    assert tuple(rows[0]) == COLUMNS
    return {r[0]: dict(zip(COLUMNS, r)) for r in rows[1:]}


def test_f150_snapshot_is_a_few_hundred_sorted_lines_without_dates(f150_snapshot):
    lines = f150_snapshot.splitlines()
    assert 200 <= len(lines) <= 400, len(lines)
    names = [line.split("\t")[0] for line in lines if line and not line.startswith("#")][1:]
    assert names == sorted(names, key=lambda n: (n.lower(), n))
    assert "2026" not in f150_snapshot and "2020" not in f150_snapshot and str(ROOT) not in f150_snapshot
    assert all(line.count("\t") == len(COLUMNS) - 1 for line in lines if not line.startswith("#"))


def test_f150_snapshot_values_match_hand_calculations(f150_snapshot):
    rows = _lines(f150_snapshot)
    mass = rows["battery_mass"]
    assert (mass["kind"], mass["unit"], mass["cell"], mass["typed"]) == ("input", "kg", "Inputs!E25", "1000 lb")
    assert float(mass["value"]) == pytest.approx(1000 * LB, rel=1e-12)   # 12 significant digits in the file
    # eq. 4: P = (D_A + R_x) V at 80 mph, D_A = rho V^2 C_D A / 2 (eq. 2), R_x = f_r W g (eq. 3), no grade
    rho, area, v = 0.00236 * SLUG / FT ** 3, 34 * FT ** 2, 80 * MPH
    power = (0.5 * rho * v ** 2 * 0.45 * area + 0.015 * 5000 * LB * 9.80665) * v
    row = rows["cruise_motor_power"]
    assert (row["kind"], row["unit"], row["cell"]) == ("formula", "kW", "Requirements!E5")
    assert float(row["value"]) == pytest.approx(power / 1000, rel=1e-10)
    assert rows["zero_to_sixty_time"]["kind"] == "python" and rows["zero_to_sixty_time"]["unit"] == "s"
    assert rows["req_status_time"]["value"] == '"PASS"'     # 0-60 in about 8.6 s against the 10 s target
    # a range is one line: the motor table has 9 rows, 0 to 12000 rpm
    speed = rows["motor_speed"]
    assert speed["kind"] == "input" and speed["cell"] == "Inputs!E68:E76"
    fields = dict(p.split("=") for p in speed["value"].split())
    assert int(fields["n"]) == 9
    assert float(fields["first"]) == 0 and float(fields["max"]) == pytest.approx(12000 * 2 * 3.141592653589793 / 60)


@pytest.mark.slow
def test_yaml_workbook_and_openpyxl_save_give_the_same_snapshot(f150_snapshot, template_book, tmp_path):
    """Three independent sources: the YAML built in memory, the file evbook build wrote, and that file saved by
    openpyxl (which writes no cached values: every formula must be recomputed)."""
    import openpyxl

    assert snapshot_text(values_of(template_book)) == f150_snapshot
    saved = tmp_path / "saved.xlsx"
    wb = openpyxl.load_workbook(template_book)
    wb.save(saved)
    # the saved file really carries no cached values
    cached = openpyxl.load_workbook(saved, data_only=True, read_only=True)
    assert cached.defined_names["cruise_motor_power"] is not None
    sheet, ref = next(cached.defined_names["cruise_motor_power"].destinations)
    assert cached[sheet][ref.replace("$", "")].value is None
    cached.close()
    result = CliRunner().invoke(main, ["textconv", str(saved)])
    assert result.exit_code == 0
    assert result.output == f150_snapshot


@pytest.mark.slow
def test_snapshot_command_writes_and_checks(tmp_path):
    vehicle = tmp_path / "f150.yaml"
    shutil.copyfile(TEMPLATE, vehicle)
    run = CliRunner().invoke
    r = run(main, ["snapshot", str(vehicle)])
    assert r.exit_code == 0, r.output
    snap = tmp_path / "f150.values.tsv"
    assert snap.is_file() and r.output.startswith(f"wrote {snap}")
    r = run(main, ["snapshot", "--check", str(vehicle)])
    assert r.exit_code == 0 and "up to date" in r.output
    # a typed change makes the committed snapshot stale: one line per name that differs
    vehicle.write_text(vehicle.read_text().replace("  mass: 1000 lb", "  mass: 1500 lb"))
    r = run(main, ["snapshot", "--check", str(vehicle)])
    assert r.exit_code == 1
    lines = r.output.splitlines()
    assert lines[0].startswith(f"{snap}: STALE")
    mass = [line for line in lines if line.strip().startswith("battery_mass:")]
    assert len(mass) == 1
    assert f"453.59237 → {1500 * LB:.12g} kg" in mass[0] and "typed 1000 lb → 1500 lb" in mass[0]
    assert any(line.strip().startswith("total_mass:") for line in lines)
    assert snap.read_text().count("1000 lb") == 1          # --check wrote nothing
    r = run(main, ["snapshot", str(vehicle)])
    assert r.exit_code == 0
    assert run(main, ["snapshot", "--check", str(vehicle)]).exit_code == 0


def test_snapshot_bad_inputs_are_one_line_exit_2(tmp_path):
    run = CliRunner().invoke
    bad = tmp_path / "bad.values.tsv"
    bad.write_text("\t".join(COLUMNS) + "\nbattery_mass\tinput\tlots\tkg\tInputs!E25\t\n")
    vehicle = tmp_path / "v.yaml"
    shutil.copyfile(TEMPLATE, vehicle)
    r = run(main, ["snapshot", "--check", str(vehicle), "-o", str(bad)])
    assert r.exit_code == 2
    assert r.output.strip().count("\n") == 0 and "bad.values.tsv:2:" in r.output
    vehicle.write_text(vehicle.read_text().replace("frontal_area: 34 ft^2", "frontal_area: 34 kg"))
    r = run(main, ["snapshot", str(vehicle)])
    assert r.exit_code == 2 and "vehicle.frontal_area" in r.output and r.output.strip().count("\n") == 0
    assert not (tmp_path / "v.values.tsv").exists()


def test_textconv_of_a_broken_file_is_one_line_exit_0(tmp_path):
    broken = tmp_path / "broken.xlsx"
    broken.write_bytes(b"PK\x03\x04 not really a zip")
    for path in (broken, tmp_path / "missing.xlsx"):
        r = CliRunner().invoke(main, ["textconv", str(path)])
        assert r.exit_code == 0
        assert r.output.count("\n") == 1 and r.output.startswith("# evbook textconv: ")


def test_parse_snapshot_round_trips(f150_snapshot):
    assert snapshot_text(parse_snapshot(f150_snapshot)) == f150_snapshot


@pytest.mark.slow
def test_snapshot_never_replaces_a_file_that_is_not_a_snapshot(tmp_path):
    """-o onto a vehicle file or a workbook: one line, exit 2, the file untouched; onto a snapshot: replaced."""
    from evbook.cli import main

    vehicle = tmp_path / "v.yaml"
    vehicle.write_text((ROOT / "templates" / "f150.yaml").read_text())
    other = tmp_path / "other.yaml"
    other.write_text("name: not a snapshot\n")
    book = tmp_path / "book.xlsx"
    book.write_bytes(b"PK\x03\x04 binary")
    for target, before in ((other, other.read_bytes()), (book, book.read_bytes())):
        r = CliRunner().invoke(main, ["snapshot", str(vehicle), "-o", str(target)])
        assert r.exit_code == 2 and "not" in r.output and "snapshot" in r.output, r.output
        assert len(r.output.strip().splitlines()) == 1 and "Traceback" not in r.output
        assert target.read_bytes() == before
    snap = tmp_path / "v.values.tsv"
    snap.write_text("# evbook snapshot: an older one\nname\tkind\n")
    r = CliRunner().invoke(main, ["snapshot", str(vehicle), "-o", str(snap)])
    assert r.exit_code == 0 and snap.read_text().startswith("# evbook snapshot:") and "battery_mass" in snap.read_text()
