"""The command line: exit codes, one-line errors, nothing lost on failure."""

from __future__ import annotations

import hashlib

import pytest
from click.testing import CliRunner

from evbook.cli import main

from vehicles import TEMPLATE, variant, write_yaml


def run(*args):
    return CliRunner().invoke(main, list(map(str, args)))


def test_every_command_has_help():
    for name, cmd in main.commands.items():
        assert cmd.help, f"command {name} has no help text"
        result = run(name, "--help")
        assert result.exit_code == 0
        assert "Usage" in result.output


def test_build_template_writes_workbook_and_prints_paper_figures(tmp_path):
    out = tmp_path / "f150.xlsx"
    result = run("build", TEMPLATE, "-o", out)
    assert result.exit_code == 0, result.output
    assert out.stat().st_size > 10_000
    # the paper: > 52 kW (51.5 with exact conversions), ~69 kW, ~230 A
    assert "51.47 kW" in result.output
    assert "68.63 kW" in result.output


def test_default_output_is_output_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = run("build", TEMPLATE)
    assert result.exit_code == 0, result.output
    assert (tmp_path / "output" / "f150.xlsx").exists()


BAD = [
    ("vehicle__frontal_area", "34 kg", "vehicle.frontal_area"),
    ("vehicle__mass", "4000", "vehicle.mass"),
    ("vehicle__mass", "4000 lbz", "vehicle.mass"),
    ("battery__voltage", "0 V", "battery.voltage"),
    ("drivetrain__efficiency", 1.5, "drivetrain.efficiency"),
    ("vehicle__drag_coefficient", "high", "vehicle.drag_coefficient"),
    ("vehicle__driven_axle", "middle", "vehicle.driven_axle"),
    ("requirements__average_grade", "-10 deg", "requirements.average_grade"),   # road load < 0
    ("vehicle__cg_height", "4 m", "vehicle.cg_height"),    # rear drive: L = 3.2 m < mu h = 3.8 m
]


@pytest.mark.parametrize("key,value,named", BAD)
def test_bad_input_one_line_exit_2_and_existing_workbook_untouched(tmp_path, key, value, named):
    out = tmp_path / "book.xlsx"
    assert run("build", TEMPLATE, "-o", out).exit_code == 0
    before = hashlib.sha256(out.read_bytes()).hexdigest()
    bad = write_yaml(tmp_path / "bad.yaml", variant(**{key: value}))
    result = CliRunner().invoke(main, ["build", str(bad), "-o", str(out)])
    assert result.exit_code == 2
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert len(lines) == 1, result.output
    assert lines[0].startswith("evbook: error:")
    assert named in lines[0]
    assert "Traceback" not in result.output
    assert hashlib.sha256(out.read_bytes()).hexdigest() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml", "book.xlsx"]   # no temp file left


def test_malformed_yaml_and_missing_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nvehicle: [1,\n")
    result = run("build", bad, "-o", tmp_path / "x.xlsx")
    assert result.exit_code == 2 and "malformed YAML" in result.output
    assert not (tmp_path / "x.xlsx").exists()
    result = run("build", tmp_path / "nope.yaml")
    assert result.exit_code == 2 and "not found" in result.output


def test_infeasible_range_warns_and_still_builds(tmp_path):
    y = write_yaml(tmp_path / "far.yaml", variant(requirements__range="3000 mi"))
    result = run("build", y, "-o", tmp_path / "far.xlsx")
    assert result.exit_code == 0
    # eq. 14 by hand: eta*D_se/(g*f_r) = 0.75*0.5e6/(9.80665*0.015) m = 2549.2 km
    assert "warning" in result.output and "infeasible: range exceeds the 2549 km bound" in result.output


def test_output_must_be_xlsx(tmp_path):
    result = run("build", TEMPLATE, "-o", tmp_path / "book.xls")
    assert result.exit_code == 2 and ".xlsx" in result.output
