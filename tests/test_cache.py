"""evbook's optional cache (evbook.verify.cache): off unless asked for, a hit equal to a fresh computation, a key that
every typed value, every drive-cycle sample and evbook's code reach, a folder others can write refused.

The expected results come from the same computation with the cache off (the product's own path, run anew),
never from the cache's entries."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
import yaml

from evbook.verify import cache
from evbook.errors import EvbookError
from evbook.io.loader import from_data, load
from evbook.io.typed_inputs import flatten
from evbook.verify import values as values_mod
from evbook.verify.values import snapshot_text, values_of
from vehicles import ROOT, TEMPLATE


@pytest.fixture
def cache_on(tmp_path, monkeypatch):
    """The cache on, in a folder of its own; yields that folder."""
    folder = tmp_path / "cache"
    monkeypatch.setenv(cache.ENVIRONMENT, str(folder))
    return folder


@pytest.fixture
def computations(monkeypatch):
    """Counts how often the named results of a vehicle are computed (not read from the cache)."""
    count = []
    real = values_mod._values_of_workbook

    def counted(path, wb):
        count.append(path)
        return real(path, wb)

    monkeypatch.setattr(values_mod, "_values_of_workbook", counted)
    return count


@pytest.mark.parametrize("setting", [None, "", "0", "off", "No", "false"])
def test_off_unless_asked_computes_every_time_and_writes_nothing(tmp_path, monkeypatch, setting):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    if setting is None:
        monkeypatch.delenv(cache.ENVIRONMENT, raising=False)
    else:
        monkeypatch.setenv(cache.ENVIRONMENT, setting)
    inp = load(TEMPLATE)
    calls = []
    for _ in range(2):
        assert cache.cached("values", inp, lambda: calls.append(1) or len(calls)) == len(calls)
    assert len(calls) == 2
    assert cache.cache_folder() is None
    assert not (tmp_path / "xdg" / "evbook").exists() and not (tmp_path / "home" / ".cache" / "evbook").exists()


def test_on_names_the_user_cache_folder(tmp_path, monkeypatch):
    monkeypatch.setenv(cache.ENVIRONMENT, "1")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache.cache_folder() == tmp_path / "xdg" / "evbook"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert cache.cache_folder() == tmp_path / "home" / ".cache" / "evbook"


def test_a_hit_equals_a_fresh_computation_and_names_the_file_asked_for(cache_on, computations, tmp_path,
                                                                      monkeypatch):
    first = values_of(TEMPLATE)
    assert len(computations) == 1 and len(cache.entries(cache_on)) == 1
    # the same vehicle under another folder (a review's base tree): read from the cache, labelled as asked
    other = tmp_path / "base" / TEMPLATE.name
    other.parent.mkdir()
    other.write_bytes(TEMPLATE.read_bytes())
    again = values_of(other)
    assert len(computations) == 1
    assert again.label == str(other) and first.label == str(TEMPLATE)
    monkeypatch.setenv(cache.ENVIRONMENT, "off")
    fresh = values_of(other)
    assert len(computations) == 2
    assert snapshot_text(again) == snapshot_text(fresh)
    assert again.typed == fresh.typed and again.typed_cells == fresh.typed_cells


def test_an_edited_input_or_drive_cycle_file_is_computed_anew(cache_on, computations, tmp_path, monkeypatch):
    data = yaml.safe_load(TEMPLATE.read_text())
    data["cycles"] = ["udds", "mine.csv"]
    vehicle = tmp_path / "v.yaml"
    vehicle.write_text(yaml.safe_dump(data))
    csv = tmp_path / "mine.csv"
    csv.write_text("time [s], speed [km/h]\n0,0\n10,30\n20,50\n30,0\n")
    values_of(vehicle)
    csv.write_text("time [s], speed [km/h]\n0,0\n10,40\n20,50\n30,0\n")       # 30 -> 40 km/h at 10 s
    by_cache = values_of(vehicle)
    data["battery"]["mass"] = "1200 lb"
    vehicle.write_text(yaml.safe_dump(data))
    heavier = values_of(vehicle)
    assert len(computations) == 3 and len(cache.entries(cache_on)) == 3
    monkeypatch.setenv(cache.ENVIRONMENT, "0")
    assert snapshot_text(heavier) == snapshot_text(values_of(vehicle))
    data["battery"]["mass"] = "1000 lb"
    vehicle.write_text(yaml.safe_dump(data))
    assert snapshot_text(by_cache) == snapshot_text(values_of(vehicle))


def _bumped(value):
    """Another value of a typed leaf: a number (alone, with its unit, or in a table row) 1 % larger, a text with
    a word more; None for what is neither."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return value * 1.01 if value else 0.01
    if isinstance(value, list):
        row = [_bumped(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else v for v in value]
        return row if row != value else None
    if not isinstance(value, str):
        return None
    head, _, unit = value.partition(" ")
    try:
        number = float(head)
    except ValueError:
        return value + " (edited)"
    return f"{number * 1.01 if number else 0.01!r} {unit}".strip()


def _set(data, dotted, value):
    node, parts = data, dotted.replace("[", ".[").split(".")
    for part in parts[:-1]:
        node = node[int(part[1:-1])] if part.startswith("[") else node[part]
    last = parts[-1]
    if last.startswith("["):
        node[int(last[1:-1])] = value
    else:
        node[last] = value


@pytest.mark.parametrize("template", ["f150", "f150-tesla-modules", "f150-conversion", "ioniq5_awd",
                                      "vw-beetle-hyper9-tesla"])
def test_every_typed_value_of_a_template_and_its_name_reach_the_key(template):
    """Each value of the file (a number with its unit, a ratio, a motor table's row, a text) changed, and the
    file's name, give another key: an input the key left out would let a changed vehicle read the old one's
    results."""
    path = ROOT / "templates" / f"{template}.yaml"
    data = yaml.safe_load(path.read_text())
    base = cache.key("values", from_data(data, source=path.name, base_dir=path.parent))
    assert cache.key("values", from_data(data, source="renamed.yaml", base_dir=path.parent)) != base
    changed = set()
    for dotted, value in flatten(data).items():
        bumped = _bumped(value)
        if bumped is None:
            continue
        edited = yaml.safe_load(path.read_text())
        _set(edited, dotted, bumped)
        try:
            inp = from_data(edited, source=path.name, base_dir=path.parent)
        except EvbookError:              # beyond a bound, or a text that names nothing: not a vehicle
            continue
        assert cache.key("values", inp) != base, dotted
        changed.add(_kind(value))
    rows = any(isinstance(v, list) and _bumped(v) is not None for v in flatten(data).values())
    assert changed == {"number", "text"} | ({"row"} if rows else set())


def _kind(value) -> str:
    if isinstance(value, list):
        return "row"
    if isinstance(value, str) and _bumped(value).endswith(" (edited)"):
        return "text"
    return "number"


def test_a_catalogue_part_and_its_values_typed_in_get_two_keys():
    """They build other cells (the Inputs sheet's source column names the part) though their build records are
    equal: the key is of the inputs whole, not of the record."""
    from evbook.io.export import to_data, to_yaml

    path = ROOT / "templates" / "vw-beetle-hyper9-tesla.yaml"
    by_part = load(path)
    typed = from_data(yaml.safe_load(to_yaml(by_part)), source=path.name, base_dir=path.parent)
    assert to_data(typed) == to_data(by_part)
    assert cache.key("cells", typed) != cache.key("cells", by_part)


def test_a_negative_zero_is_another_key():
    data = yaml.safe_load(TEMPLATE.read_text())
    base = cache.key("values", from_data(data, source=TEMPLATE.name))
    data["environment"]["grade"] = "-0 deg"
    assert data != yaml.safe_load(TEMPLATE.read_text())
    assert cache.key("values", from_data(data, source=TEMPLATE.name)) != base


def test_the_code_digest_follows_every_file_of_the_package(tmp_path):
    import shutil

    import evbook

    copy = tmp_path / "evbook"
    shutil.copytree(os.path.dirname(evbook.__file__), copy, ignore=shutil.ignore_patterns("__pycache__"))
    first = cache.code_digest(copy)
    assert cache.code_digest(copy) == first
    catalogue = sorted((copy / "data" / "parts").rglob("*.*"))[0]
    catalogue.write_bytes(catalogue.read_bytes() + b"\n")
    second = cache.code_digest(copy)
    (copy / "physics" / "steady.py").write_text((copy / "physics" / "steady.py").read_text() + "\n# edited\n")
    assert len({first, second, cache.code_digest(copy)}) == 3


def test_the_key_follows_evbooks_code_and_the_kind(monkeypatch):
    inp = load(TEMPLATE)
    before = cache.key("values", inp)
    assert cache.key("cells", inp) != before
    monkeypatch.setattr(cache, "_code_digest", ["another evbook"])
    assert cache.key("values", inp) != before


def test_a_damaged_entry_is_computed_anew_and_replaced(cache_on):
    inp = load(TEMPLATE)
    assert cache.cached("values", inp, lambda: "first") == "first"
    entry, = cache.entries(cache_on)
    entry.write_bytes(entry.read_bytes()[:20])           # cut short, as by a full disk
    assert cache.cached("values", inp, lambda: "again") == "again"
    assert cache.cached("values", inp, lambda: "never") == "again"


def test_the_least_recently_used_entries_go_beyond_the_limit(cache_on, monkeypatch):
    monkeypatch.setattr(cache, "MAX_ENTRIES", 2)
    inp = load(TEMPLATE)
    for kind in ("a", "b", "c"):
        cache.cached(kind, inp, lambda kind=kind: kind)
    assert sorted(p.name.split("-")[0] for p in cache.entries(cache_on)) == ["b", "c"]
    assert cache.cached("b", inp, lambda: "computed") == "b"     # read: now the most recently used
    cache.cached("d", inp, lambda: "d")
    assert sorted(p.name.split("-")[0] for p in cache.entries(cache_on)) == ["b", "d"]


def _evbook(args, env, cwd):
    return subprocess.run([sys.executable, "-m", "evbook", *args], capture_output=True, text=True, cwd=cwd,
                          env={**os.environ, **env})


def test_a_folder_others_can_write_stops_the_command_in_one_line(tmp_path):
    folder = tmp_path / "shared"
    folder.mkdir()
    folder.chmod(0o777)
    done = _evbook(["snapshot", str(TEMPLATE), "-o", "-"], {cache.ENVIRONMENT: str(folder)}, tmp_path)
    assert done.returncode != 0 and done.stdout == ""
    assert done.stderr.count("\n") == 1 and done.stderr.startswith(f"evbook: error: {cache.ENVIRONMENT}={folder}: ")
    assert "writable by you alone" in done.stderr and list(folder.iterdir()) == []


def test_the_cache_command_tells_where_and_how_much_and_clears(tmp_path):
    off = _evbook(["cache"], {cache.ENVIRONMENT: "off"}, tmp_path)
    assert off.returncode == 0 and off.stdout.startswith("cache: off")
    env = {cache.ENVIRONMENT: str(tmp_path / "c")}
    snap = _evbook(["snapshot", str(TEMPLATE), "-o", str(tmp_path / "s.tsv")], env, tmp_path)
    assert snap.returncode == 0, snap.stderr
    shown = _evbook(["cache"], env, tmp_path)
    assert shown.returncode == 0 and f"{tmp_path / 'c'}: 1 entries" in shown.stdout
    cleared = _evbook(["cache", "--clear"], env, tmp_path)
    assert cleared.returncode == 0 and "removed 1 entries" in cleared.stdout
    assert cache.entries(tmp_path / "c") == []


@pytest.mark.slow
def test_check_of_an_edited_workbook_reports_the_same_with_the_cache(template_book, cache_on, monkeypatch):
    """A typed edit: the check renders the build of record and the inputs as they stand, both kept; the report
    with the cache (missing, then hit) is the report without."""
    import openpyxl

    from evbook.verify.check import check_workbook

    cell = values_of(template_book).typed_cells["battery.mass"].split("!")[1]
    wb = openpyxl.load_workbook(template_book)
    wb["Inputs"][cell] = 1500
    wb.save(template_book)
    monkeypatch.setenv(cache.ENVIRONMENT, "off")
    expected = check_workbook(template_book).text()
    assert "1000 lb → 1500" in expected and "stale:" in expected
    monkeypatch.setenv(cache.ENVIRONMENT, str(cache_on))
    assert check_workbook(template_book).text() == expected
    assert len(cache.entries(cache_on)) == 2
    assert check_workbook(template_book).text() == expected
