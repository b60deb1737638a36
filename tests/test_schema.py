"""The JSON Schema of the input file (evbook schema): committed copy, templates, and rejections it shares
with the loader."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import jsonschema
import pytest
import yaml
from click.testing import CliRunner

from evbook.cli import main
from evbook.errors import InputError
from evbook.io.inputs import AXLE_GEAR_KEYS, MOTOR_KEYS, RATING_KEYS, STUDY_DEFAULTS, TOP_LEVEL
from evbook.io.loader import from_data
from evbook.io.powertrain_inputs import DATASHEET_KEYS, TARGET_KEYS
from evbook.io.schema import COMMITTED_PATH, json_schema, schema_text

from vehicles import VEHICLES, variant

ROOT = Path(__file__).resolve().parents[1]
TEMPLATES = sorted((ROOT / "templates").glob("*.yaml"))
MODELINE = "# yaml-language-server: $schema=../docs/evbook.schema.json"


@pytest.fixture(scope="module")
def validator():
    schema = json_schema()
    jsonschema.Draft202012Validator.check_schema(schema)        # a valid draft 2020-12 schema
    return jsonschema.Draft202012Validator(schema)


def test_schema_command_prints_the_committed_schema():
    out = CliRunner().invoke(main, ["schema"])
    assert out.exit_code == 0, out.output
    committed = (ROOT / COMMITTED_PATH).read_text(encoding="utf-8")
    assert out.output == committed == schema_text(), \
        "docs/evbook.schema.json is stale: python -m evbook schema > docs/evbook.schema.json"
    assert json.loads(committed)["$schema"] == "https://json-schema.org/draft/2020-12/schema"


def test_the_motor_forms_and_studies_have_the_loaders_keys(validator):
    props = validator.schema["properties"]
    table, datasheet = (f["properties"] for f in props["motor"]["oneOf"])
    assert set(table) == set(MOTOR_KEYS) | set(RATING_KEYS) and set(datasheet) == set(DATASHEET_KEYS) | set(RATING_KEYS)
    axle_table, axle_sheet = (f["properties"] for f in props["front_motor"]["oneOf"])
    assert set(axle_table) == set(MOTOR_KEYS) | set(AXLE_GEAR_KEYS) | set(RATING_KEYS)
    assert set(axle_sheet) == set(DATASHEET_KEYS) | set(AXLE_GEAR_KEYS) | set(RATING_KEYS)
    listed = {frozenset(f["properties"]) for f in props["motors"]["items"]["oneOf"]}
    assert listed == {frozenset(axle_table) | {"axle"}, frozenset(axle_sheet) | {"axle"}}
    studies = props["studies"]["properties"]
    for study, defaults in STUDY_DEFAULTS.items():
        assert set(studies[study]["properties"]) == set(defaults), study
    assert set(props["requirements"]["properties"]["acceleration"]["items"]["properties"]) == set(TARGET_KEYS)
    assert set(props) == TOP_LEVEL


def test_every_key_has_a_description_and_closed_objects(validator):
    """Walk the schema: every object forbids unknown keys, every scalar key says what it is."""
    def walk(node, path):
        if isinstance(node, dict):
            if node.get("type") == "object":
                assert node.get("additionalProperties") is False, f"{path}: open object"
                for key, sub in node.get("properties", {}).items():
                    assert sub.get("description") or sub.get("title"), f"{path}.{key}: no description"
            for k, v in node.items():
                walk(v, f"{path}/{k}")
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, f"{path}[{i}]")
    walk(validator.schema, "")
    mass = validator.schema["properties"]["vehicle"]["properties"]["mass"]
    assert mass["x-dimension"] == "mass" and mass["x-si-unit"] == "kg" and "4000 lb" in mass["examples"]
    axle = validator.schema["properties"]["vehicle"]["properties"]["driven_axle"]
    assert axle["enum"] == ["rear", "front", "all"]
    cycles = validator.schema["properties"]["cycles"]["items"]["anyOf"][0]["enum"]
    assert cycles == ["udds", "hwfet", "us06", "wltc_3b"]


@pytest.mark.parametrize("path", TEMPLATES, ids=lambda p: p.name)
def test_templates_validate_and_point_at_the_schema(validator, path):
    text = path.read_text(encoding="utf-8")
    assert text.splitlines()[0] == MODELINE
    errors = [f"{list(e.absolute_path)}: {e.message}" for e in validator.iter_errors(yaml.safe_load(text))]
    assert not errors, errors


@pytest.mark.parametrize("key", sorted(VEHICLES))
def test_test_vehicles_validate(validator, key):
    errors = [f"{list(e.absolute_path)}: {e.message}" for e in validator.iter_errors(variant(**VEHICLES[key]))]
    assert not errors, errors


def _misspelt(data, path, wrong):
    data = copy.deepcopy(data)
    node = data
    for k in path[:-1]:
        node = node[k]
    node[wrong] = node.pop(path[-1])
    return data


def _missing(data, path):
    data = copy.deepcopy(data)
    node = data
    for k in path[:-1]:
        node = node[k]
    del node[path[-1]]
    return data


AWD = ROOT / "templates" / "ioniq5_awd.yaml"
EPA = ROOT / "templates" / "f150-epa.yaml"
BOLT = ROOT / "templates" / "bolt_ev.yaml"

#: (template, key path, misspelling): each is a key a person types wrong
MISSPELT = [
    (None, ("battery",), "batery"),
    (None, ("vehicle", "mass"), "mas"),
    (None, ("battery", "max_power"), "maxpower"),
    (None, ("requirements", "zero_to_sixty"), "zero_to_60"),
    (None, ("studies", "fig2", "points"), "point"),
    (EPA, ("vehicle", "road_load", "test_mass"), "test_weight"),
    (BOLT, ("motor", "peak_torque"), "peak_torqe"),
    (AWD, ("front_motor", "max_speed"), "max_sped"),
]


@pytest.mark.parametrize("template, path, wrong", MISSPELT, ids=lambda x: str(x) if not isinstance(x, Path) else x.stem)
def test_a_misspelt_key_is_refused_by_schema_and_loader(validator, template, path, wrong):
    data = yaml.safe_load((template or ROOT / "templates" / "f150.yaml").read_text())
    bad = _misspelt(data, path, wrong)
    assert not list(validator.iter_errors(data))
    assert list(validator.iter_errors(bad)), f"the schema accepts {wrong}"
    with pytest.raises(InputError):
        from_data(bad)
    from_data(data)                                   # the file as it was loads


#: required keys, each in a file that has it
MISSING = [
    (None, ("name",)),
    (None, ("battery",)),
    (None, ("vehicle", "mass")),
    (None, ("vehicle", "drag_coefficient")),          # and no road_load instead
    (None, ("requirements", "cruise_speed")),
    (None, ("motor", "curve")),
    (EPA, ("vehicle", "road_load", "c")),
    (BOLT, ("motor", "max_speed")),
    (AWD, ("requirements", "acceleration", 0, "within")),
]


@pytest.mark.parametrize("template, path", MISSING, ids=lambda x: str(x) if not isinstance(x, Path) else x.stem)
def test_a_missing_required_key_is_refused_by_schema_and_loader(validator, template, path):
    data = yaml.safe_load((template or ROOT / "templates" / "f150.yaml").read_text())
    bad = _missing(data, path)
    assert list(validator.iter_errors(bad)), f"the schema accepts a file without {path}"
    with pytest.raises(InputError, match="missing required"):
        from_data(bad)


def test_wrong_value_forms_are_refused_by_the_schema(validator):
    data = variant()
    for path, value in [(("vehicle", "mass"), 4000),              # no unit
                        (("vehicle", "driven_axle"), "back"),      # not one of rear, front, all
                        (("vehicle", "drag_coefficient"), "0.45 m"),
                        (("cycles",), ["nedc"])]:                  # not a bundled cycle, not a CSV path
        bad = copy.deepcopy(data)
        node = bad
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value
        assert list(validator.iter_errors(bad)), path
        with pytest.raises(InputError):
            from_data(bad)
    both = copy.deepcopy(data)
    both["vehicle"]["road_load"] = {"a": "26 lbf", "b": "0.23 lbf/mph", "c": "0.033 lbf/mph^2", "test_mass": "5000 lb"}
    assert list(validator.iter_errors(both))                        # road_load and C_D, f_r together
