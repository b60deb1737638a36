"""Plain YAML scalars that YAML 1.1 reads as something else: text keys get the text, numbers refuse it.

The expected values are the texts as typed below (hand-written), never the loader's own output.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest
import yaml

from evbook.errors import InputError
from evbook.io import loader
from evbook.io.export import to_yaml

TEMPLATE = (Path(__file__).resolve().parents[1] / "templates" / "f150.yaml").read_text()
NAME_LINE = "name: Ford F-150 BEV conversion"
NOTES_LINE = next(line for line in TEMPLATE.splitlines() if line.startswith("notes:"))


def with_line(old: str, new: str) -> str:
    assert old in TEMPLATE, old
    return TEMPLATE.replace(old, new, 1)


# (what is typed after "name: " or "notes: ", the text it must be)
AS_TYPED = [
    ("2021-02-30", "2021-02-30"),            # no such day: PyYAML's timestamp constructor raised
    ("2021-03-04", "2021-03-04"),            # a date to YAML 1.1
    ("2001-12-14 21:59:43.10 -5", "2001-12-14 21:59:43.10 -5"),
    ("yes", "yes"), ("No", "No"), ("on", "on"), ("OFF", "OFF"), ("true", "true"),
    ("1:30", "1:30"), ("190:20:30.15", "190:20:30.15"),     # sexagesimal 90, 685230.15
    ("0x1F", "0x1F"), ("017", "017"), ("0b101", "0b101"), ("0o17", "0o17"), ("1_000", "1_000"),
    ("2021", "2021"), ("1.50", "1.50"), ("-0", "-0"), ("1.5e+3", "1.5e+3"),
    (".inf", ".inf"), ("-.Inf", "-.Inf"), (".NaN", ".NaN"), ("=", "="), ("<<", "<<"),
    ("'2021-03-04'", "2021-03-04"), ('"yes"', "yes"), ("'1:30'", "1:30"),
]


@pytest.mark.parametrize("typed,text", AS_TYPED)
@pytest.mark.parametrize("line,key", [(NAME_LINE, "name"), (NOTES_LINE, "notes")])
def test_a_text_key_gets_the_text_as_typed_and_export_gives_it_back(typed, text, line, key):
    inp = loader.loads(with_line(line, f"{key}: {typed}"), "t.yaml")
    got = getattr(inp, key)
    assert got == text and type(got) is str
    exported = to_yaml(inp)
    assert getattr(loader.loads(exported, "e.yaml"), key) == text          # evbook reads it back
    assert yaml.safe_load(exported)[key] == text                          # so does a YAML 1.1 reader


def test_a_description_and_a_sweep_name_get_the_text_as_typed():
    start = TEMPLATE.index("  description: >-\n")
    end = TEMPLATE.index("  speed_unit:", start)
    text = TEMPLATE[:start] + "  description: 2021-02-30\n" + TEMPLATE[end:]
    text = text.replace("    - name: 0-60 time over battery mass and gear ratio", "    - name: yes", 1)
    inp = loader.loads(text, "t.yaml")
    assert inp.motor.description == "2021-02-30"
    assert inp.studies.sweeps[0].name == "yes"


# (the template's line, what replaces it, the key and a word the one-line message must name)
REFUSED = [
    ("gear_ratio: 10", "gear_ratio: 1:30", "drivetrain.gear_ratio", "the number 90"),
    ("gear_ratio: 10", "gear_ratio: 0x0A", "drivetrain.gear_ratio", "the number 10"),
    ("gear_ratio: 10", "gear_ratio: 012", "drivetrain.gear_ratio", "the number 10"),     # octal to YAML 1.1
    ("gear_ratio: 10", "gear_ratio: 1_0", "drivetrain.gear_ratio", "the number 10"),
    ("gear_ratio: 10", "gear_ratio: on", "drivetrain.gear_ratio", "the boolean true"),
    ("gear_ratio: 10", "gear_ratio: 2021-03-04", "drivetrain.gear_ratio", "the date 2021-03-04"),
    ("gear_ratio: 10", "gear_ratio: 2021-02-30", "drivetrain.gear_ratio", "no such day"),
    ("gear_ratio: 10", "gear_ratio: .inf", "drivetrain.gear_ratio", "inf"),
    ("gear_ratio: 10", "gear_ratio: 0o12", "drivetrain.gear_ratio", "plain number"),
    ("gear_ratio: 10", "gear_ratio: '1_0'", "drivetrain.gear_ratio", "plain number"),  # quoted: still no number
    ("  mass: 1000 lb", "  mass: 2021-03-04", "battery.mass", "the date 2021-03-04"),
    ("    - [0, 350, 0.70]", "    - [0, 5:50, 0.70]", "motor.curve[0]", "the number 350"),
    ("name: Ford F-150 BEV conversion", "name: ~", "name", "no value"),
]


@pytest.mark.parametrize("old,new,key,word", REFUSED)
def test_a_number_given_what_yaml11_reads_otherwise_is_refused_in_one_line(old, new, key, word):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InputError) as exc:
            loader.loads(with_line(old, new), "t.yaml")
    message = str(exc.value)
    assert "\n" not in message and f": {key}: " in message and word in message


def test_decimal_numbers_are_numbers():
    inp = loader.loads(with_line("gear_ratio: 10", "gear_ratio: 1.25e+1"), "t.yaml")
    assert inp.items["drivetrain_gear_ratio"].value == 12.5
    inp = loader.loads(with_line("gear_ratio: 10", "gear_ratio: 1.25e1"), "t.yaml")   # text to YAML 1.1: decimal
    assert inp.items["drivetrain_gear_ratio"].value == 12.5
