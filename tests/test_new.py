"""evbook new: a complete, valid, commented vehicle file from a donor, which evbook build takes at once."""

from __future__ import annotations

import csv
import re
from pathlib import Path

import jsonschema
import pytest
import yaml
from click.testing import CliRunner

from evbook.cli import main
from evbook.io.loader import load
from evbook.io.schema import json_schema
from evbook.workbook.build import build_workbook

ROOT = Path(__file__).resolve().parents[1]
DONOR = "toyota tacoma 2wd 4250"


def _epa_row(model: str, weight: str) -> dict:
    """The donor's row read straight from the shipped CSV (not through evbook.io.donor)."""
    with open(ROOT / "src" / "evbook" / "data" / "epa" / "22-tstcar.csv", encoding="utf-8-sig", newline="") as fh:
        rows = [r for r in csv.DictReader(fh)
                if r["Represented Test Veh Model"] == model and r["Equivalent Test Weight (lbs.)"] == weight]
    assert rows
    return rows[0]


@pytest.fixture(scope="module")
def tacoma(tmp_path_factory):
    out = tmp_path_factory.mktemp("new") / "tacoma.yaml"
    res = CliRunner().invoke(main, ["new", "--donor", DONOR, "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert "wrote" in res.output and "ASSUMPTION" in res.output
    return out


def test_the_new_file_carries_the_donors_measured_road_load(tacoma):
    data = yaml.safe_load(tacoma.read_text())
    row = _epa_row("TACOMA 2WD", "4250")
    rl = data["vehicle"]["road_load"]
    assert float(rl["a"].split()[0]) == pytest.approx(float(row["Target Coef A (lbf)"]), rel=1e-6)
    assert float(rl["b"].split()[0]) == pytest.approx(float(row["Target Coef B (lbf/mph)"]), rel=1e-5)
    assert float(rl["c"].split()[0]) == pytest.approx(float(row["Target Coef C (lbf/mph**2)"]), rel=1e-5)
    assert rl["test_mass"] == "4250 lb"
    # W0 = test weight - the candidate battery: 4250 lb - 1000 lb, by hand
    assert data["vehicle"]["mass"] == "3250 lb" and data["battery"]["mass"] == "1000 lb"
    assert data["vehicle"]["driven_axle"] == "rear"              # "2-Wheel Drive, Rear" in the list


def test_every_value_not_measured_on_the_donor_is_marked_an_assumption(tacoma):
    measured = {"a", "b", "c", "test_mass", "driven_axle", "road_load", "name", "notes", "cycles"}
    sections = {"vehicle", "environment", "battery", "drivetrain", "requirements", "motor"}
    checked = 0
    for line in tacoma.read_text().splitlines():
        m = re.match(r"^\s*([a-z_]+):\s*(\S.*)?$", line.split(" #")[0])
        if not m or m.group(1) in sections or m.group(1) in measured:
            continue
        if m.group(1) in ("speed_unit", "torque_unit"):
            continue                                              # units of the curve, marked on its line
        assert "ASSUMPTION" in line, line
        checked += 1
    assert checked >= 30


def test_the_new_file_validates_loads_and_builds(tacoma, tmp_path):
    text = tacoma.read_text()
    assert text.startswith("# yaml-language-server: $schema=")
    schema_ref = text.splitlines()[0].split("$schema=", 1)[1]
    assert Path(schema_ref).is_absolute() and Path(schema_ref).is_file()        # outside the checkout
    errors = list(jsonschema.Draft202012Validator(json_schema()).iter_errors(yaml.safe_load(text)))
    assert not errors, [e.message for e in errors]
    inputs = load(tacoma)
    assert inputs.si["vehicle_road_load_test_mass"] == pytest.approx(4250 * 0.45359237, rel=1e-12)
    report = build_workbook(tacoma, tmp_path / "tacoma.xlsx")
    assert (tmp_path / "tacoma.xlsx").stat().st_size > 10_000 and "cruise motor power" in report.summary()


def test_inside_the_checkout_the_schema_path_is_relative(tmp_path):
    out = ROOT / "output" / f"new-test-{tmp_path.name}.yaml"
    try:
        res = CliRunner().invoke(main, ["new", "--donor", DONOR, "-o", str(out)])
        assert res.exit_code == 0, res.output
        assert out.read_text().splitlines()[0] == "# yaml-language-server: $schema=../docs/evbook.schema.json"
    finally:
        out.unlink(missing_ok=True)


@pytest.mark.parametrize("args, code, words", [
    (["--donor", "toyota tacoma"], 2, "choose one with --pick N"),
    (["--donor", "no such car 1234"], 1, "no vehicle"),
    (["--donor", "toyota tacoma", "--pick", "99"], 2, "--pick 99"),
])
def test_a_search_that_names_no_single_donor_is_one_line(tmp_path, args, code, words):
    out = tmp_path / "x.yaml"
    res = CliRunner().invoke(main, ["new", *args, "-o", str(out)])
    assert res.exit_code == code
    assert res.output.count("\n") == 1 and res.output.startswith("evbook: error:") and words in res.output
    assert not out.exists()


def test_an_existing_file_is_not_replaced_without_force(tacoma, tmp_path):
    out = tmp_path / "mine.yaml"
    out.write_text("name: mine\n")
    res = CliRunner().invoke(main, ["new", "--donor", DONOR, "-o", str(out)])
    assert res.exit_code == 2 and "exists" in res.output and out.read_text() == "name: mine\n"
    res = CliRunner().invoke(main, ["new", "--donor", DONOR, "-o", str(out), "--force"])
    assert res.exit_code == 0 and out.read_text() == tacoma.read_text().replace(
        tacoma.read_text().splitlines()[0], out.read_text().splitlines()[0])
    bad = CliRunner().invoke(main, ["new", "--donor", DONOR, "-o", str(tmp_path / "x.txt")])
    assert bad.exit_code == 2 and ".yaml" in bad.output and not (tmp_path / "x.txt").exists()


@pytest.mark.parametrize("donor, pick, axle, assumed", [
    ("honda civic fwd 3375", "1", "front", False),            # "2-Wheel Drive, Front"
    ("tesla model y", "1", "rear", True),                     # "All Wheel Drive": one motor assumed on the rear
])
def test_the_driven_axle_follows_the_donors_drive(tmp_path, donor, pick, axle, assumed):
    out = tmp_path / "v.yaml"
    res = CliRunner().invoke(main, ["new", "--donor", donor, "--pick", pick, "-o", str(out)])
    assert res.exit_code == 0, res.output
    line = next(x for x in out.read_text().splitlines() if x.strip().startswith("driven_axle:"))
    assert line.split("#")[0].split(":")[1].strip() == axle
    assert ("ASSUMPTION" in line) == assumed
    load(out)                                                 # valid as written


def _console_blocks(text: str):
    """(command, expected output lines) of every ``$ command`` in the page's console blocks."""
    out = []
    for block in re.findall(r"```console\n(.*?)```", text, re.S):
        for line in block.splitlines():
            if line.startswith("$ "):
                out.append((line[2:], []))
            elif out:
                out[-1][1].append(line)
    return out


@pytest.mark.slow
def test_the_tutorials_commands_print_what_it_shows(tmp_path):
    """docs/tutorial.md: each command runs and prints the lines the page shows (``...``: lines left out; a
    line ending in ``...``: its start), with the edit of step 4 made as the page describes it."""
    import shlex
    import subprocess
    import sys

    steps = _console_blocks((ROOT / "docs" / "tutorial.md").read_text(encoding="utf-8"))
    assert [c.split()[1] for c, _ in steps] == ["donor", "new", "build", "build", "diff"]
    norm = lambda s: " ".join(s.split())                      # noqa: E731 - the page's columns are narrowed
    for command, expected in steps:
        if command.startswith("evbook build tacoma.yaml -o"):   # step 4: the donor's wheelbase, a larger pack
            path = tmp_path / "tacoma.yaml"
            text = re.sub(r"(?m)^  wheelbase: 126 in .*$", "  wheelbase: 127.4 in", path.read_text())
            text = re.sub(r"(?m)^  mass: 1000 lb .*$", "  mass: 1200 lb", text)
            path.write_text(text)
        res = subprocess.run([sys.executable, "-m", "evbook", *shlex.split(command)[1:]], cwd=tmp_path,
                             capture_output=True, text=True, timeout=300)
        assert res.returncode in (0, 1), f"{command}: {res.stderr}"
        got = [norm(x) for x in res.stdout.splitlines()]
        for line in expected:
            if line.strip() == "...":
                continue
            want = norm(line.removesuffix("..."))
            ok = any(g.startswith(want) for g in got) if line.endswith("...") else want in got
            assert ok, f"{command}: the tutorial shows {line!r}, evbook printed:\n{res.stdout}"
