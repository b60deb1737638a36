"""The generated reference pages of docs/ equal what the code generates (python -m evbook reference --write)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from click.testing import CliRunner

from evbook.cli import main
from evbook.io.inputs import FIELDS, STUDY_FIELDS
from evbook.model.equations import OUTPUTS
from evbook.reference import cli_reference, input_reference, output_names

ROOT = Path(__file__).resolve().parents[1]
FIX = "regenerate with: python -m evbook reference --write (and review the change)"


def _committed(name: str) -> str:
    return (ROOT / "docs" / name).read_text(encoding="utf-8")


def test_input_reference_is_generated_from_the_schema():
    text = input_reference()
    assert _committed("input-reference.md") == text, FIX
    for f in FIELDS + STUDY_FIELDS:                 # every scalar key of the loader's schema has its row
        assert f"| `{f.key}` |" in text, f.key
    assert "| `vehicle.mass` | yes, unless `conversion` | mass | kg |" in text      # a mass budget sets it
    assert "| `requirements.grade` |  | angle | rad | `6 %` |" in text       # a default, as YAML writes it


@pytest.mark.slow
def test_output_names_are_the_built_workbooks_names():
    text = output_names()
    assert _committed("output-names.md") == text, FIX
    for o in OUTPUTS:                               # the Requirements sheet's contract, with its paper equation
        assert re.search(rf"\| `{o.name}` \| {re.escape(o.unit)} \| {re.escape(o.eq)} \| yes \| yes \|", text), o.name
    assert "| `peak_front_motor_torque` |" in text and "| `cycle_udds_range` |" in text
    assert "| `vehicle_mass` |" not in text         # inputs are in the input reference


def test_cli_reference_is_every_commands_help():
    text = cli_reference(main)
    assert _committed("cli-reference.md") == text, FIX
    for name, cmd in main.commands.items():
        assert (f"## evbook {name}\n" in text) != cmd.hidden, name
        if not cmd.hidden:
            help_text = CliRunner().invoke(main, [name, "--help"], terminal_width=100).output
            assert help_text.splitlines()[2].strip() in text, name        # its first help line


@pytest.mark.slow
def test_the_reference_command_says_when_pages_are_current():
    res = CliRunner().invoke(main, ["reference"])
    assert res.exit_code == 0, res.output
    assert "reference" not in CliRunner().invoke(main, ["--help"]).output     # hidden
