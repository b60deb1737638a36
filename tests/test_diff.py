"""evbook.verify.diff: comparing the computed cells of two workbooks; the F-150 golden snapshot.

The golden file tests/golden/f150.values.tsv (a snapshot with its cell table) is only read here, never
written. After a reviewed change of the model or the layout, regenerate it with

    evbook diff --write-golden tests/golden/f150.values.tsv templates/f150.yaml
"""

from __future__ import annotations

import json
import math
import zipfile
from pathlib import Path

import openpyxl
import pytest
import xlsxwriter

from evbook import errors
from evbook.verify import engines
from evbook.workbook.build import build_workbook
from evbook.verify.engines import defined_names
from evbook.verify.diff import (
    Computed,
    SnapshotError,
    UnreadableWorkbook,
    Value,
    compare_computed,
    computed_of,
    diff_snapshot,
    read_computed,
    run_diff,
    snapshot,
)
from evbook.verify.values import parse_snapshot, snapshot_differences, values_of
from click.testing import CliRunner

from evbook.cli import main as cli_main
from evbook.errors import EvbookError
from evbook.workbook.book import COLOURS
from vehicles import TEMPLATE, variant, write_yaml

GOLDEN = Path(__file__).resolve().parent / "golden" / "f150.values.tsv"
REGENERATE = "evbook diff --write-golden tests/golden/f150.values.tsv templates/f150.yaml"


@pytest.fixture(scope="module")
def books(tmp_path_factory):
    """F-150 built twice, with a heavier battery, and without the motor (no dynamic sheets)."""
    root = tmp_path_factory.mktemp("diff")
    out = {}
    for key in ("f150", "f150_again"):
        out[key] = build_workbook(TEMPLATE, root / f"{key}.xlsx").output
    for key, changes in {"heavy_battery": {"battery__mass": "1100 lb"},
                         "no_motor": {"motor": None}}.items():
        y = write_yaml(root / f"{key}.yaml", variant(**changes))
        out[key] = build_workbook(y, root / f"{key}.xlsx").output
    return out


#: Each module workbook's computed cells, read once (reading is most of a diff's time; the comparison and the
#: report are what these tests vary; run_diff and the command line read the files themselves in the tests
#: below that call them).
_COMPUTED: dict = {}


def _diff(a, b, rtol=1e-9):
    """The Diff of two of the module's workbooks, from their computed cells read once."""
    for path in (a, b):
        if path not in _COMPUTED:
            _COMPUTED[path] = read_computed(path)
    return compare_computed(_COMPUTED[a], _COMPUTED[b], rtol)


def _json_diff(a, b, rtol=1e-9):
    d = _diff(a, b, rtol)
    return json.loads(d.render("json")), d.exit_code


def _by_key(doc):
    return {ch["key"]: ch for ch in doc["changes"]}


def _name_value(path, name):
    """A defined name's cached value, read with openpyxl alone (not evbook.diff)."""
    wb = openpyxl.load_workbook(path, data_only=True)
    try:
        (sheet, ref), = list(wb.defined_names[name].destinations)
        return wb[sheet][ref.replace("$", "")].value
    finally:
        wb.close()


def _golden_entries():
    """{("name", name): (kind, cell)} and {("cell", "Sheet!A1"): (kind, value text)} of the golden file, parsed
    here by hand: the named results' table, then, after its column line, the cell table."""
    out, table = {}, None
    for line in GOLDEN.read_text(encoding="utf-8").splitlines():
        if not line or line.startswith("#"):
            continue
        fields = line.split("\t")
        if fields[0] in ("name", "cell") and fields[1] == "kind":
            table = fields[0]
        elif table == "name":
            out[("name", fields[0])] = (fields[1], fields[4])
        else:
            out[("cell", fields[0])] = (fields[1], fields[2])
    return out


# --------------------------------------------------------------------------
# Two real workbooks
# --------------------------------------------------------------------------


def test_identical_builds_have_no_changes(books):
    text, code = run_diff(books["f150"], books["f150_again"])
    assert code == 0
    assert "no changes" in text


def test_battery_mass_change_is_reported_with_its_relative_change(books):
    doc, code = _json_diff(books["f150"], books["heavy_battery"])
    assert code == 1 and doc["changed"]
    changes = _by_key(doc)
    # battery_mass is the input itself: 1000 lb -> 1100 lb, +10 % by hand
    assert changes["battery_mass"]["change"] == "changed"
    assert changes["battery_mass"]["relative_change"] == pytest.approx(0.1, rel=1e-12)  # float rounding only
    cmp_ = changes["cruise_motor_power"]
    old = _name_value(books["f150"], "cruise_motor_power")
    new = _name_value(books["heavy_battery"], "cruise_motor_power")
    assert (cmp_["old"], cmp_["new"]) == (old, new)
    assert cmp_["relative_change"] == pytest.approx((new - old) / abs(old), rel=1e-12)  # same formula, rounding
    assert 0 < cmp_["relative_change"] < 0.1      # more mass, more rolling resistance; drag dominates


def test_changes_below_rtol_are_ignored(books):
    doc, _ = _json_diff(books["f150"], books["heavy_battery"])
    rel = _by_key(doc)["cruise_motor_power"]["relative_change"]
    doc2, code = _json_diff(books["f150"], books["heavy_battery"], rtol=1.5 * rel)
    changes = _by_key(doc2)
    assert code == 1
    assert "cruise_motor_power" not in changes
    assert "battery_mass" in changes                # +10 % is above the tolerance
    assert all(ch["relative_change"] is None or abs(ch["relative_change"]) > 1.5 * rel
               for ch in doc2["changes"])


def test_infinite_rtol_hides_every_numeric_change(books):
    doc, _ = _json_diff(books["f150"], books["heavy_battery"], rtol=math.inf)
    assert all(ch["old_type"] != "number" or ch["new_type"] != "number" for ch in doc["changes"])


def test_removed_dynamic_sheets_are_reported(books):
    doc, code = _json_diff(books["f150"], books["no_motor"])
    assert code == 1
    changes = _by_key(doc)
    for name in ("zero_to_sixty_time", "peak_motor_power", "motor_speed[0]", "motor_speed[8]"):
        assert changes[name]["change"] == "removed", name
        assert changes[name]["new_type"] is None
    removed_cells = {ch["sheet"] for ch in doc["changes"] if ch["what"] == "cell" and ch["change"] == "removed"}
    assert {"Dynamic", "Trace"} <= removed_cells
    assert changes["Dynamic!B8"]["old_source"] == "python"       # the 0-60 time
    text, _ = run_diff(books["f150"], books["no_motor"])
    assert "removed" in text and "zero_to_sixty_time" in text


def test_added_is_the_reverse_of_removed(books):
    doc, _ = _json_diff(books["no_motor"], books["f150"])
    changes = _by_key(doc)
    assert changes["zero_to_sixty_time"]["change"] == "added"
    assert changes["Trace!A7"]["change"] == "added"
    assert changes["Trace!A7"]["new_source"] == "python"


def test_formula_cells_and_values_match_engines(books):
    # evbook.diff reads with openpyxl read_only; engines reads in normal mode
    path = books["f150"]
    cells = read_computed(path).cells
    formulas = {k: v for k, (src, v) in cells.items() if src == "formula"}
    assert set(formulas) == set(engines.formula_cells(path))
    cached = engines.cached_values(path)
    plain = {k: (v.value if v.type != "empty" else None) for k, v in formulas.items()}
    assert engines.compare(cached, plain, rtol=0, atol=0) == []


def test_python_cells_are_those_the_build_recorded_not_their_colour(books, tmp_path):
    from evbook.workbook.build_record import read_record

    path = books["f150"]
    wb = openpyxl.load_workbook(path)
    record = read_record(wb)
    expected = {(s, a) for s, addrs in record.python.items() for a in addrs}
    got = {k for k, (src, _) in read_computed(path).cells.items() if src == "python"}
    assert got == expected
    assert {"Dynamic", "Trace", "Requirements", "Studies", "Sensitivity"} <= {s for s, _ in got}
    # the Dynamic summary is Python-computed (eqs. 17-23 run in Python), the SteadyState values are formulas
    dn = defined_names(path)
    assert dn["zero_to_sixty_time"] in got and dn["cruise_drag_force"] not in got
    # a user recolours a Python cell white and a formula cell lilac: nothing changes
    from openpyxl.styles import PatternFill

    sheet, cell = dn["zero_to_sixty_time"]
    wb[sheet][cell].fill = PatternFill("solid", fgColor="FFFFFF")
    sheet2, cell2 = dn["cruise_drag_force"]
    wb[sheet2][cell2].fill = PatternFill("solid", fgColor=COLOURS["python_fill"].lstrip("#"))
    wb.save(tmp_path / "recoloured.xlsx")
    wb.close()
    recoloured = read_computed(tmp_path / "recoloured.xlsx").cells
    assert recoloured[(sheet, cell)][0] == "python" and recoloured[(sheet2, cell2)][0] == "formula"


def test_all_formats_parse(books):
    a, b = books["f150"], books["heavy_battery"]
    text, code = run_diff(a, b, fmt="text")
    assert code == 1 and "cruise_motor_power" in text and "relative change" in text
    d = _diff(a, b)
    assert d.render("text") == text                 # the same report from the cells read once
    md = d.render("markdown")
    lines = md.splitlines()
    assert "| name or cell | change | old | new | relative change |" in lines
    header = lines.index("| name or cell | change | old | new | relative change |")
    assert lines[header + 1].startswith("|---")
    assert all(line.count(" | ") >= 4 for line in lines[header + 2:])
    doc = json.loads(d.render("json"))
    assert sum(doc["counts"].values()) == len(doc["changes"]) > 0
    assert doc["counts"]["changed"] > 0
    assert doc["compared"]["names"] > 100 and doc["compared"]["cells"] > 3000


def test_max_rows_shortens_the_tables_only(books):
    d = _diff(books["f150"], books["heavy_battery"])
    full = json.loads(d.render("json", 2))
    text, code = d.render("text", 2), d.exit_code
    assert code == 1
    assert f"... and {len(full['changes']) - 2} more changes" in text
    assert f"{len(full['changes'])} changes" in text            # the summary still counts all
    md = d.render("markdown", 2).splitlines()
    table = md[md.index("| name or cell | change | old | new | relative change |"):]
    assert sum(line.startswith("| `") for line in table) == 2
    assert len(full["changes"]) > 1000                          # json lists everything


def test_unknown_format_is_an_error(books):
    with pytest.raises(EvbookError, match="format"):
        run_diff(books["f150"], books["f150_again"], fmt="html")


# --------------------------------------------------------------------------
# Unreadable inputs
# --------------------------------------------------------------------------


def _zip(path, members):
    with zipfile.ZipFile(path, "w") as zf:
        for name, data in members.items():
            zf.writestr(name, data)
    return path


def _bad_inputs(tmp_path, good: Path):
    text = tmp_path / "notes.xlsx"
    text.write_text("not a workbook\n")
    truncated = tmp_path / "truncated.xlsx"
    truncated.write_bytes(good.read_bytes()[:20000])
    foreign = tmp_path / "foreign.xlsx"
    wb = openpyxl.Workbook()
    wb.active["A1"] = "=1+1"
    wb.save(foreign)
    return {
        "missing": (tmp_path / "missing.xlsx", "no such file"),
        "directory": (tmp_path, "not a file"),
        "text": (text, "not an xlsx workbook"),
        "truncated": (truncated, "not an xlsx workbook"),
        "zip": (_zip(tmp_path / "other.xlsx", {"readme.txt": "hello"}), "not an xlsx workbook"),
        "broken_xml": (_zip(tmp_path / "broken.xlsx", {"[Content_Types].xml": "<Types", "xl/workbook.xml": "<"}),
                       "cannot read the workbook"),
        "foreign": (foreign, "not an evbook workbook (no checks_master"),
    }


@pytest.mark.parametrize("kind", ["missing", "directory", "text", "truncated", "zip", "broken_xml", "foreign"])
@pytest.mark.parametrize("side", ["old", "new"])
def test_unreadable_input_is_one_line_with_exit_code_2(books, tmp_path, kind, side):
    bad, words = _bad_inputs(tmp_path, books["f150"])[kind]
    args = (bad, books["f150"]) if side == "old" else (books["f150"], bad)
    with pytest.raises(UnreadableWorkbook) as info:
        run_diff(*args)
    exc = info.value
    assert isinstance(exc, errors.UnreadableWorkbook) and exc.exit_code == 2
    assert words in str(exc) and str(bad) in str(exc)
    assert "\n" not in str(exc)


def test_corrupted_member_is_unreadable(books, tmp_path):
    # flip bytes inside a compressed worksheet: the zip directory is intact, the CRC is not
    data = bytearray(books["f150"].read_bytes())
    with zipfile.ZipFile(books["f150"]) as zf:
        info = zf.getinfo("xl/worksheets/sheet3.xml")
    start = info.header_offset + 30 + len(info.filename) + len(info.extra) + 100
    data[start:start + 50] = bytes(50)
    bad = tmp_path / "corrupt.xlsx"
    bad.write_bytes(bytes(data))
    with pytest.raises(UnreadableWorkbook, match="cannot read the workbook") as info:
        run_diff(books["f150"], bad)
    assert "\n" not in str(info.value)


def test_negative_rtol_is_an_error(books):
    with pytest.raises(EvbookError, match="rtol"):
        run_diff(books["f150"], books["f150_again"], rtol=-1)


# --------------------------------------------------------------------------
# The comparison rules, on hand-made values
# --------------------------------------------------------------------------


def _computed(label, names=None, cells=None):
    return Computed(label, dict(names or {}), dict(cells or {}))


def _num(x):
    return Value("number", float(x))


def test_relative_change_rules():
    a = _computed("a", {"p": _num(2), "z": _num(0), "zz": _num(0), "neg": _num(-4), "same": _num(-0.0)})
    b = _computed("b", {"p": _num(3), "z": _num(1e-3), "zz": _num(0), "neg": _num(-5), "same": _num(0.0),
                        "tiny": _num(1e-30)})
    a.names["tiny"] = _num(0)
    ch = {c.key: c for c in compare_computed(a, b, rtol=1e-9).changes}
    assert set(ch) == {"p", "z", "neg"}                  # 0 -> 1e-30 is within the absolute tolerance 1e-12
    assert ch["p"].relative_change == 0.5
    assert ch["neg"].relative_change == -0.25           # (new - old) / |old|
    assert ch["z"].relative_change == math.inf          # from 0: infinite
    assert ch["z"].show_relative() == "from 0"
    doc = json.loads(compare_computed(a, b).render("json"))     # strict JSON: no Infinity
    assert {c["key"]: c["relative_change"] for c in doc["changes"]}["z"] is None


def test_rtol_boundary_is_not_reported():
    a = _computed("a", {"p": _num(4)})
    b = _computed("b", {"p": _num(5)})                  # |5 - 4| = 0.2 * max(4, 5) exactly (0.2 * 5 rounds to 1.0)
    assert compare_computed(a, b, rtol=0.2).changes == []
    assert compare_computed(b, a, rtol=0.2).changes == []      # symmetric
    assert len(compare_computed(a, b, rtol=0.1999).changes) == 1
    assert len(compare_computed(a, a, rtol=0).changes) == 0


def test_type_text_bool_and_source_changes():
    a = _computed("a", {"t": Value("text", "PASS"), "b": Value("bool", True), "n": _num(1)},
                  {("S", "A1"): ("formula", _num(1)), ("S", "A2"): ("formula", _num(1)),
                   ("S", "A3"): ("python", Value("text", "x"))})
    b = _computed("b", {"t": Value("text", "FAIL"), "b": Value("bool", True), "n": Value("text", "n/a")},
                  {("S", "A1"): ("python", _num(1)), ("S", "A2"): ("formula", Value("empty", None)),
                   ("S", "A3"): ("python", Value("text", "x"))})
    d = compare_computed(a, b, rtol=math.inf)
    ch = {c.key: c for c in d.changes}
    # S!A1: another source but the same value is no change (issue 8)
    assert set(ch) == {"t", "n", "S!A2"}
    assert ch["t"].change == "changed"
    assert ch["n"].change == "type changed" and ch["n"].label() == "type changed (number -> text)"
    assert ch["S!A2"].label() == "type changed (number -> empty)"
    assert d.exit_code == 1
    assert d.counts() == {"changed": 1, "type changed": 2, "source changed": 0, "added": 0, "removed": 0}
    b.cells[("S", "A1")] = ("python", _num(2))
    ch = {c.key: c for c in compare_computed(a, b, rtol=0).changes}
    assert ch["S!A1"].change == "source changed" and "formula -> python" in ch["S!A1"].label()


def test_names_come_before_cells_and_cells_follow_sheet_order():
    a = _computed("a", {"b": _num(1), "a[1]": _num(1), "a[10]": _num(1)},
                  {("Two", "A1"): ("formula", _num(1)), ("One", "B10"): ("formula", _num(1))})
    b = _computed("b", {}, {("One", "B9"): ("formula", _num(2)), ("Two", "A1"): ("formula", _num(2))})
    keys = [c.key for c in compare_computed(a, b).changes]
    assert keys == ["a[1]", "a[10]", "b", "Two!A1", "One!B9", "One!B10"]


def test_markdown_escapes_table_characters():
    a = _computed("a", {"t": Value("text", "a|b `c` N*m")})
    b = _computed("b", {"t": Value("text", "x")})
    md = compare_computed(a, b).render("markdown")
    row = md.splitlines()[-1]
    assert "\\|" in row and row.count(" | ") == 4
    assert "`` " in row                       # a value with a backtick gets a double fence


# --------------------------------------------------------------------------
# Defined names of other kinds, on a small hand-made workbook
# --------------------------------------------------------------------------


def test_range_constant_and_local_names(tmp_path):
    path = tmp_path / "small.xlsx"
    wb = xlsxwriter.Workbook(path)
    ws = wb.add_worksheet("S")
    ws.write_formula("A1", "=1=1", None, True)
    ws.write_formula("A2", "=1/0", None, "#DIV/0!")
    ws.write_formula("A3", '=""', None, "")
    ws.write_number("A4", 7.5)
    wb.add_worksheet("Inputs")                       # what a snapshot's named results read (here none)
    wb.define_name("checks_master", "=S!$A$1")
    wb.define_name("table", "=S!$A$2:$A$4")
    wb.define_name("half", "=0.5")
    wb.define_name("S!local", "=S!$A$4")
    wb.close()
    c = read_computed(path)
    assert c.names == {"checks_master": Value("bool", True), "half": Value("definition", "0.5"),
                       "table[0]": Value("error", "#DIV/0!"), "table[1]": Value("empty", None),
                       "table[2]": Value("number", 7.5), "S!local": Value("number", 7.5)}
    assert list(c.cells) == [("S", "A1"), ("S", "A2"), ("S", "A3")]    # A4 is an input, not computed
    text = snapshot(path)
    back = computed_of(parse_snapshot(text))
    assert back.names == c.names and back.cells == c.cells
    # the names the named results leave out are lines of their own: a definition, a sheet-scoped name
    assert "\nhalf\tdefinition\t\"0.5\"\t\t\t\n" in text and "\nS!local\tinput\t7.5\t\tS!A4\t\n" in text
    assert "\nS!A4\tinput\t7.5\n" in text                # a named constant is in the cell table too


# --------------------------------------------------------------------------
# Snapshots and the F-150 golden
# --------------------------------------------------------------------------


@pytest.mark.slow
def test_snapshot_is_deterministic_and_round_trips(books):
    text = snapshot(books["f150"])
    assert text == snapshot(books["f150_again"])
    assert str(books["f150"].parent) not in text
    assert diff_snapshot(text, books["f150"], rtol=0).changes == []
    assert compare_computed(computed_of(parse_snapshot(text)), read_computed(books["f150"]), rtol=0).changes == []


def test_snapshot_diff_finds_changes(books):
    d = diff_snapshot(snapshot(books["f150"]), books["heavy_battery"], label="golden")
    assert d.exit_code == 1 and d.old == "golden"
    assert "cruise_motor_power" in {c.key for c in d.changes}


def test_bad_snapshot_line_names_its_number():
    head = "# comment\nname\tkind\tvalue\tunit\tcell\ttyped\nx\tinput\t1\t\tS!A1\t\n"
    # one error class for every snapshot, exit code 2, naming the line: of the named results, of the cell table
    with pytest.raises(SnapshotError, match=r"golden:4: ") as info:
        parse_snapshot(head + "y\tinput\tabc\t\tS!A2\t\n", "golden")
    assert info.value.exit_code == 2
    with pytest.raises(SnapshotError, match=r"golden:5: a cell is Sheet!A1"):
        parse_snapshot(head + "cell\tkind\tvalue\nA1\tformula\t1\n", "golden")
    with pytest.raises(SnapshotError, match=r"golden:6: cell S!A1 listed twice"):
        parse_snapshot(head + "cell\tkind\tvalue\nS!A1\tinput\t1\nS!A1\tinput\t1\n", "golden")
    with pytest.raises(SnapshotError, match=r"golden:5: kind must be one of"):
        parse_snapshot(head + "cell\tkind\tvalue\nS!A1\tdefinition\t1\n", "golden")
    with pytest.raises(SnapshotError, match=r"golden:2: expected the column line"):
        parse_snapshot("# comment\nname\tx\t-\tnumber\t1.0\n", "golden")     # the first format of the golden
    # a snapshot without its cell table cannot stand for every computed cell; nor one whose table lacks a cell
    with pytest.raises(SnapshotError, match=r"without its cell table"):
        computed_of(parse_snapshot(head, "golden"))
    with pytest.raises(SnapshotError, match=r"name x covers S!A1, which the cell table does not list"):
        computed_of(parse_snapshot(head + "cell\tkind\tvalue\nS!A2\tinput\t1\n", "golden"))


def _cli(*args):
    return CliRunner().invoke(cli_main, ["diff", *map(str, args)])


def test_write_golden_command_writes_the_snapshot(books, tmp_path):
    out = tmp_path / "g.tsv"
    result = _cli("--write-golden", out, books["f150"])
    assert result.exit_code == 0 and f"wrote {out}" in result.output
    assert out.read_text() == snapshot(books["f150"])


@pytest.mark.slow
def test_diff_command_exit_codes(books, tmp_path):
    result = _cli(books["f150"], books["f150_again"])
    assert result.exit_code == 0 and "no changes" in result.stdout
    result = _cli(books["f150"], books["heavy_battery"], "--format", "json")
    assert result.exit_code == 1
    json.loads(result.stdout)
    result = _cli(books["f150"], tmp_path / "none.xlsx")
    assert result.exit_code == 2
    assert result.stderr.startswith("evbook: error: ") and result.stderr.count("\n") == 1


def test_fresh_f150_build_matches_golden(books):
    d = diff_snapshot(GOLDEN.read_text(encoding="utf-8"), books["f150"], rtol=1e-9, label=str(GOLDEN.name))
    # rtol 1e-9: a build is bit-reproducible on one machine; other numpy/scipy
    # versions may move the last digits of the solve_ivp results, nothing more.
    assert not d.changes, (f"the F-150 workbook differs from the golden snapshot:\n{d.render('text')}\n"
                           f"If the change is intended, review it and regenerate with:\n  {REGENERATE}")


def test_golden_is_a_snapshot_like_any_other(books):
    """The golden's named results are what evbook snapshot writes for the F-150 (evbook snapshot --check of it
    passes), and its name lines agree with its cell table."""
    golden = parse_snapshot(GOLDEN.read_text(encoding="utf-8"), GOLDEN.name)
    assert snapshot_differences(golden, values_of(books["f150"]), rtol=1e-9) == []
    assert len(golden.cells) > 9000 and len(golden.names) > 250
    back = computed_of(golden)
    for name, nv in golden.names.items():
        if nv.value.type == "number":
            assert nv.value.value == pytest.approx(back.names[name].value, rel=1e-11), name


def test_golden_agrees_with_the_paper_and_hand_calculations():
    """The golden values are justified by hand, not only by the code that wrote them."""
    g = _golden_entries()

    def number(name):
        kind, cell = g[("name", name)]
        return float(g[("cell", cell)][1])        # the name's cell, in full precision

    lb, ft, slug = 0.45359237, 0.3048, 14.593902937206364     # kg, m, kg
    mph = 1609.344 / 3600                                      # m/s
    grav, eta, volts = 9.80665, 0.75, 300.0
    mass = 5000 * lb                                           # vehicle 4000 lb + battery 1000 lb
    rho = 0.00236 * slug / ft**3
    area = 34 * ft**2
    speed = 80 * mph
    # eq. 4 at 80 mph on the level: (0.5 rho Cd A V^2 + f_r W) V
    power = (0.5 * rho * 0.45 * area * speed**2 + 0.015 * mass * grav) * speed / 1000
    assert 51 < number("cruise_motor_power") < 52                     # the paper: about 51.5 kW
    assert number("cruise_motor_power") == pytest.approx(power, rel=1e-9)   # exact factors; rounding only
    assert number("cruise_battery_current") == pytest.approx(229, abs=0.5)  # the paper: about 229 A
    assert number("cruise_battery_current") == pytest.approx(power * 1000 / eta / volts, rel=1e-9)
    # eq. 11 with no drag: d = eta * D_se / (g f_r), in km
    assert number("range_distance_bound") == pytest.approx(0.75 * 0.5e6 / (9.80665 * 0.015) / 1000, rel=1e-12)
    assert number("battery_mass") == pytest.approx(1000 * lb, rel=1e-15)
    assert g[("cell", g[("name", "checks_master")][1])] == ("formula", "TRUE")


@pytest.mark.slow
def test_units_from_the_names_sheet_are_shown(tmp_path):
    """The Names sheet lists every defined name with its unit; diff prints it beside the values."""
    import yaml as _yaml

    from evbook.workbook.build import build_workbook

    root = Path(__file__).resolve().parents[1]
    data = _yaml.safe_load((root / "templates" / "f150.yaml").read_text())
    a = tmp_path / "a.xlsx"
    build_workbook(root / "templates" / "f150.yaml", a)
    data["battery"]["mass"] = "1100 lb"
    (tmp_path / "b.yaml").write_text(_yaml.safe_dump(data))
    b = tmp_path / "b.xlsx"
    build_workbook(tmp_path / "b.yaml", b)
    text, code = run_diff(a, b)
    line = next(ln for ln in text.splitlines() if ln.startswith("cruise_motor_power "))
    assert code == 1 and " kW " in line                      # the contract unit of cruise_motor_power
    line = next(ln for ln in text.splitlines() if ln.startswith("battery_mass "))
    assert " kg " in line                                    # an input's SI cell
    doc = json.loads(run_diff(a, b, fmt="json")[0])
    units = {c["key"]: c["unit"] for c in doc["changes"]}
    assert units["range_max_distance"] == "km" and units["cruise_battery_current"] == "A"


# --------------------------------------------------------------------------
# Names of whole rows or columns (as Gnumeric saves print titles); internal errors
# --------------------------------------------------------------------------


def _with_names(src: Path, dest: Path, names_xml: str) -> Path:
    """``src`` with ``<definedName>`` elements added to xl/workbook.xml (every other part byte for byte)."""
    with zipfile.ZipFile(src) as z, zipfile.ZipFile(dest, "w", zipfile.ZIP_DEFLATED) as out:
        for info in z.infolist():
            data = z.read(info.filename)
            if info.filename == "xl/workbook.xml":
                text = data.decode("utf-8")
                assert "</definedNames>" in text
                data = text.replace("</definedNames>", names_xml + "</definedNames>").encode("utf-8")
            out.writestr(info, data)
    return dest


def test_print_titles_saved_as_sheet_names_of_whole_rows_are_no_change(books, tmp_path):
    # Gnumeric saves each sheet's print titles as <definedName name="Print_Titles" localSheetId="2">Inputs!$6:$6,
    # without the _xlnm. prefix; openpyxl keeps such a name among the sheet's names
    book = _with_names(books["f150"], tmp_path / "titles.xlsx",
                       '<definedName name="Print_Titles" localSheetId="2">Inputs!$6:$6</definedName>'
                       '<definedName name="Print_Area" localSheetId="3">SteadyState!$A:$H</definedName>')
    text, code = run_diff(books["f150"], book)
    assert code == 0, text


def test_a_name_of_whole_columns_is_compared_by_its_definition(books, tmp_path):
    book = _with_names(books["f150"], tmp_path / "column.xlsx",
                       '<definedName name="typed_column">Inputs!$C:$C</definedName>')
    doc, code = _json_diff(books["f150"], book)
    assert code == 1
    change = _by_key(doc)["typed_column"]
    assert change["change"] == "added" and change["new_type"] == "definition" and change["new"] == "Inputs!$C:$C"


def test_an_internal_error_is_not_reported_as_an_unreadable_workbook(books, monkeypatch):
    from evbook.verify import computed as computed_mod

    def broken(*args):
        return None + 1          # evbook's own bug, on a readable workbook

    monkeypatch.setattr(computed_mod, "names_units", broken)
    with pytest.raises(errors.InternalError) as info:
        read_computed(books["f150"])
    text = str(info.value)
    assert "internal error" in text and "TypeError" in text and "cannot read" not in text
    assert "\n" not in text and info.value.exit_code == 2
