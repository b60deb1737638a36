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
from evbook.io.declaration import (AXLE_GEAR_KEYS, DATASHEET_KEYS, MOTOR_KEYS, PART_KEY, RATING_KEYS, TOP_LEVEL,
                                   file_keys, motor_block_keys)
from evbook.io.export import to_data
from evbook.io.fields import key_text
from evbook.io.loader import from_data
from evbook.io.schema import COMMITTED_PATH, json_schema, schema_text
from evbook.workbook.book_file import open_workbook
from evbook.workbook.readback import read_raw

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


def key_patterns(data, prefix="") -> set:
    """The keys of input-file data as dotted patterns, ``[]`` for each entry of a list of mappings (a list of
    plain values, such as a motor table's rows, is the value of its key)."""
    out = set()
    if isinstance(data, dict):
        for k, v in data.items():
            key = f"{prefix}.{k}" if prefix else str(k)
            out |= {key} | key_patterns(v, key)
    elif isinstance(data, list):
        for v in data:
            if isinstance(v, dict):
                out |= key_patterns(v, prefix + "[]")
    return out


def schema_patterns(node, prefix="") -> set:
    """The keys a JSON Schema describes, as :func:`key_patterns` (each form of a oneOf or anyOf; a list's items)."""
    out = set()
    for key, sub in node.get("properties", {}).items():
        path = f"{prefix}.{key}" if prefix else key
        out |= {path} | schema_patterns(sub, path)
    for alternative in node.get("oneOf", []) + node.get("anyOf", []):
        out |= schema_patterns(alternative, prefix)
    items = node.get("items")
    if isinstance(items, dict):
        out |= schema_patterns(items, prefix + "[]")
    return out


def _template(name):
    return yaml.safe_load((ROOT / "templates" / name).read_text(encoding="utf-8"))


def _table_motors_per_axle():
    """The Ioniq 5 with the F-150's motor table on each axle, each with its own gear and duty ratings."""
    data = _template("ioniq5_awd.yaml")
    table = _template("f150.yaml")["motor"]
    for block in ("front_motor", "rear_motor"):
        data[block] = {**table, "gear_ratio": 9, "gear_efficiency": 0.97, "continuous_power": "60 kW",
                       "continuous_torque": "150 N*m", "peak_duration": "30 s"}
    return data


def _as_motors_list(data):
    data = copy.deepcopy(data)
    data["motors"] = [{"axle": axle, **data.pop(f"{axle}_motor")} for axle in ("front", "rear")]
    return data


def _pack(kind, rates):
    """The Tesla-module pack as a pack of ``kind`` (cell or module), its currents given as C-rates or not, with
    every optional key of its unit."""
    data = _template("f150-tesla-modules.yaml")
    unit = data["battery"].pop("module")
    if rates:
        for which in ("continuous", "peak"):
            del unit[f"{which}_current"]
        unit.update(continuous_c_rate=1.9, peak_c_rate=5)
    data["battery"][kind] = {**unit, "volume": "13.6 L"}
    return data


def _more_keys():
    data = _template("f150.yaml")
    data["cycles"] = [*data["cycles"], {"name": "mine", "time_s": [0, 10, 20], "speed_mps": [0, 5, 0],
                                        "source": "a made-up trace"}]
    data["studies"]["sensitivity"]["inputs"] = ["battery.mass", "vehicle.mass"]
    return data


def _parts_by_name():
    """The Tesla-module F-150 with its module, its motor and its inverter named from the catalogue."""
    data = _template("f150-tesla-modules.yaml")
    data["battery"]["module"] = {"part": "tesla-model-s-5.3"}
    data["motor"] = {"part": "hpevs-ac-75", "efficiency": 0.9}
    data["inverter"] = {"part": "cascadia-pm100dx"}
    data["charger"] = {"part": "tesla-gen2-charger"}
    for key in ("controller_voltage_min", "controller_voltage_max"):
        del data["drivetrain"][key]
    return data


def _drive_units_by_name():
    """The Ioniq 5 with a catalogue drive unit on each axle (their own reductions)."""
    data = _template("ioniq5_awd.yaml")
    data["front_motor"], data["rear_motor"] = {"part": "nissan-leaf-em57-80kw"}, {"part": "tesla-ldu"}
    return data


#: Files that give, between them and the templates and test vehicles, every key the declaration has.
SYNTHETIC = {"table motors per axle": _table_motors_per_axle, "motors list, tables": lambda: _as_motors_list(
    _table_motors_per_axle()), "motors list, datasheets": lambda: _as_motors_list(_template("ioniq5_awd.yaml")),
    "inline cycle, sensitivity inputs": _more_keys, "parts by name": _parts_by_name,
    "drive units by name": _drive_units_by_name,
    "drive units by name, listed": lambda: _as_motors_list(_drive_units_by_name()),
    **{f"{kind}s by {'C-rate' if rates else 'current'}": (lambda kind=kind, rates=rates: _pack(kind, rates))
       for kind in ("cell", "module") for rates in (True, False)}}


def _every_file():
    files = {p.stem: yaml.safe_load(p.read_text(encoding="utf-8")) for p in TEMPLATES}
    files.update({f"v_{k}": variant(**v) for k, v in VEHICLES.items()})
    files.update({k: make() for k, make in SYNTHETIC.items()})
    return files


def test_the_schema_describes_the_declared_keys(validator):
    """The JSON Schema's properties are the declaration's keys, every form of every block."""
    assert schema_patterns(validator.schema) == file_keys()
    props = validator.schema["properties"]
    table, datasheet, part = (f["properties"] for f in props["motor"]["oneOf"])
    assert set(table) == set(motor_block_keys("motor", "table")) and set(datasheet) == set(
        motor_block_keys("motor", "datasheet"))
    assert set(part) == set(datasheet) | {PART_KEY}
    axle_table, axle_sheet, _ = (f["properties"] for f in props["front_motor"]["oneOf"])
    assert set(axle_table) == set(MOTOR_KEYS) | set(AXLE_GEAR_KEYS) | set(RATING_KEYS)
    assert set(axle_sheet) == set(DATASHEET_KEYS) | set(AXLE_GEAR_KEYS) | set(RATING_KEYS)
    assert set(props) == TOP_LEVEL


def test_the_comparison_sees_a_key_the_schema_leaves_out_or_adds(validator):
    """The key sets compared above differ when the schema misses a declared key or describes one more."""
    schema = copy.deepcopy(validator.schema)
    del schema["properties"]["battery"]["properties"]["module"]["properties"]["volume"]
    assert file_keys() - schema_patterns(schema) == {"battery.module.volume"}
    schema["properties"]["motor"]["oneOf"][1]["properties"]["peak_current"] = {}
    assert schema_patterns(schema) - file_keys() == {"motor.peak_current"}


def test_the_loader_accepts_every_declared_key():
    """Every declared key is in a file the loader accepts (the templates, the test vehicles and a few made here),
    and no file the loader accepts has an undeclared key."""
    seen = set()
    for name, data in _every_file().items():
        from_data(copy.deepcopy(data), source=name, base_dir=ROOT / "templates")
        seen |= key_patterns(data)
    assert seen == file_keys(), (sorted(file_keys() - seen), sorted(seen - file_keys()))


def _blocks():
    """Each block of the declaration (a key with keys below it), with a file that has it."""
    keys = file_keys()
    parents = {""} | {k.rsplit(".", 1)[0] for k in keys if "." in k}
    files = _every_file()
    out = []
    for block in sorted(parents):
        name = next((n for n, d in files.items()
                     if block == "" or any(k.startswith(block + ".") for k in key_patterns(d))), None)
        out.append((block, name))
    return out


def _probe(data, block):
    """``data`` with an undeclared key in the first instance of ``block``, and the probe's path as the loader
    names it."""
    data = copy.deepcopy(data)
    node, path = data, []
    for part in block.split(".") if block else []:
        entry = part.endswith("[]")
        part = part.removesuffix("[]")
        node = node[part]
        path.append(part)
        if entry:
            node = next(x for x in node if isinstance(x, dict))
            path.append(f"[{data_index(data, path, node)}]")
    node["zz_undeclared"] = "1 m"
    return data, key_text(tuple(path))


def data_index(data, path, node):
    parent = data
    for part in path:
        parent = parent[part] if not part.startswith("[") else parent[int(part[1:-1])]
    return next(i for i, x in enumerate(parent) if x is node)


@pytest.mark.parametrize("block, name", _blocks(), ids=lambda x: x or "top")
def test_the_loader_refuses_an_undeclared_key_in_every_block(block, name):
    """One line naming the block (and, but for an axis of a sweep, the key) for a key the declaration does not
    have, in every block of the file."""
    assert name is not None, f"no file gives {block}"
    data, path = _probe(_every_file()[name], block)
    with pytest.raises(InputError) as exc:
        from_data(data, source=name, base_dir=ROOT / "templates")
    assert exc.value.where in (key_text(tuple(path.split(".")) + ("zz_undeclared",)) if path else "zz_undeclared",
                             path), str(exc.value)


#: Templates whose workbooks are read back: a motor table and sweeps, the measured road load, a datasheet motor per
#: axle with acceleration targets, a pack of modules with a charger and a controller window, a mass budget.
READBACK = ("f150", "f150-epa", "ioniq5_awd", "f150-tesla-modules", "f150-conversion")


@pytest.fixture(scope="module")
def read_back(template_books):
    """The inputs read back from each READBACK template's workbook (built once for the run, tests/conftest.py)."""
    return {stem: read_raw(open_workbook(template_books[stem]), f"{stem}.xlsx")[0] for stem in READBACK}


@pytest.mark.parametrize("stem", READBACK)
def test_readback_and_export_give_the_files_keys(read_back, stem):
    """What readback reads from a workbook's cells and what export writes are the input file's keys, declared."""
    data = _template(f"{stem}.yaml")
    exported = key_patterns(to_data(from_data(copy.deepcopy(data), base_dir=ROOT / "templates")))
    assert key_patterns(read_back[stem]) == exported <= file_keys()
    assert key_patterns(data) <= exported                    # and the studies' keys with their defaults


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
