"""The Selection sheet of ``evbook select VEHICLE.yaml -o BOOK.xlsx`` and ``evbook select --apply RANK``.

The sheet's live formulas (the steady-state requirements per row, paper eqs. 1-16, inlined over the vehicle's
named inputs and the row's cells) are recomputed by xleval (evbook's own Excel-formula evaluator, which shares
no code with the model) and, for the F-150, by the formulas package, and must give the Python values beside
them and the JSON's. An engineer's edit of named inputs (the required range, the rolling resistance, the vehicle
mass) moves every row as the hand-made vehicle's closed forms say (tests/test_selection.py: a negligible drag
coefficient, no grade, no lift):

    m = m0 + parts + pack,   range = eta E / (f_r m g + D(v_range)) / 1000 [km],
    P_cruise = (f_r m g + D(v_cruise)) v_cruise / eta / 1000 [kW],   I_cruise = P_cruise 1000 / (S V_nom),
    D(v) = 1/2 rho C_d A v^2.

``--apply RANK`` writes a vehicle file whose build shows the row's values to 1e-9; an existing file is refused.
"""

from __future__ import annotations

import json
import re

import openpyxl
import pytest
import yaml
from click.testing import CliRunner

from evbook.cli import main
from evbook.io.catalogue import load_catalogue
from evbook.io.loader import load
from evbook.model import selection as sel
from evbook.model.selection_apply import applied_vehicle_text
from evbook.model.selection_report import to_json
from evbook.verify.engines import defined_names
from evbook.workbook.build import build_workbook

from _ooxml import chart_anchors
from _xlsx import charts_on_sheet, xleval_values
from test_formula_shapes import _problems
from test_selection import F150, HAND, NAMES, PACK_NAMES, VEHICLE, sourced, workbook_values

pytestmark = pytest.mark.filterwarnings("error")

G0 = 9.80665
#: the heading of each live requirement's value column, and of its Python value, margin and verdict
LIVE = {"range_max_distance": "km", "cruise_battery_power": "kW", "cruise_battery_current": "A"}


@pytest.fixture(scope="module")
def hand_book(tmp_path_factory):
    """The hand-made vehicle's select workbook over the hand-made catalogue only, and the selection."""
    d = tmp_path_factory.mktemp("selsheet")
    (d / "parts").mkdir()
    (d / "parts" / "hand.yaml").write_text(sourced(HAND), encoding="utf-8")
    vehicle = d / "hand_vehicle.yaml"
    vehicle.write_text(VEHICLE, encoding="utf-8")
    inputs = load(vehicle)
    result = sel.select(inputs, load_catalogue([d / "parts"], shipped=False), gears="vehicle")
    build_workbook(vehicle, d / "hand.xlsx", selection=sel.sheet_results(inputs, result, 10))
    return d / "hand.xlsx", result, vehicle


@pytest.fixture(scope="module")
def f150_book(tmp_path_factory):
    d = tmp_path_factory.mktemp("selsheet_f150")
    out = CliRunner().invoke(main, ["select", str(F150), "-o", str(d / "f150.xlsx"), "--json", str(d / "f.json")])
    assert out.exit_code == 0, out.output
    return d / "f150.xlsx", json.loads((d / "f.json").read_text(encoding="utf-8"))


def table(path, data_only=True):
    """(sheet, header row, {heading: column letter}, [data rows]) of the Selection sheet's table of the best."""
    wb = openpyxl.load_workbook(path, data_only=data_only)
    ws = wb["Selection"]
    header = next(c.row for c in ws["A"] if c.value == "Rank")
    heads = {c.value: c.column_letter for c in ws[header] if c.value}
    rows = []
    while isinstance(ws[f"A{header + 1 + len(rows)}"].value, (int, float)):     # the table: up to its first gap
        rows.append(header + 1 + len(rows))
    return ws, header, heads, rows


def live_columns(heads) -> dict:
    """{requirement: (live value, Python value, live margin, live verdict) column letters}."""
    out = {}
    for name, unit in LIVE.items():
        col = heads[f"{name} [{unit}] (live)"]
        idx = openpyxl.utils.column_index_from_string(col)
        out[name] = tuple(openpyxl.utils.get_column_letter(idx + k) for k in range(4))
    return out


def check_live(path, recomputed: dict, candidates: list) -> int:
    """Every live cell of the table: the recomputed value equals the cached one, the Python value beside and
    the JSON's (value, margin, verdict) to 1e-9; the count of cells checked."""
    ws, _, heads, rows = table(path)
    assert len(rows) == len(candidates)
    checked = 0
    for r, cand in zip(rows, candidates):
        assert ws[f"A{r}"].value == cand["rank"]
        for name, (v, py, m, verdict) in live_columns(heads).items():
            want = cand["requirements"][name]
            got = {k: recomputed[("Selection", f"{col}{r}")] for k, col in (("v", v), ("m", m), ("s", verdict))}
            assert got["v"] == pytest.approx(want["value"], rel=1e-9, abs=0), (name, r)
            assert got["v"] == pytest.approx(ws[f"{py}{r}"].value, rel=1e-9, abs=0), (name, r)
            assert got["v"] == pytest.approx(ws[f"{v}{r}"].value, rel=1e-9, abs=0), (name, r)
            assert got["m"] == pytest.approx(want["margin"], rel=1e-9, abs=1e-9), (name, r)
            assert got["s"] == want["verdict"] == ws[f"{verdict}{r}"].value, (name, r)
            checked += 3
        for col in (heads["Vehicle mass with the parts [kg] (live)"], heads["Total mass, eq. 12 [kg] (live)"]):
            assert recomputed[("Selection", f"{col}{r}")] == pytest.approx(ws[f"{col}{r}"].value, rel=1e-12)
        assert recomputed[("Selection", f"{heads['Total mass, eq. 12 [kg] (live)']}{r}")] == pytest.approx(
            cand["mass"], rel=1e-12)
    return checked


def test_the_hand_sheet_live_formulas_equal_python_and_json_through_xleval(hand_book):
    path, result, _ = hand_book
    cands = to_json(result)["candidates"]
    assert len(cands) == 10
    assert check_live(path, xleval_values(path), cands) == 10 * 9
    assert _problems(path) == []                      # tests/test_formula_shapes.py's array rule
    assert charts_on_sheet(path, "Selection") == 1
    ws = openpyxl.load_workbook(path)["Selection"]
    written = {(c.row - 1, c.column - 1) for row in ws.iter_rows() for c in row if c.value not in (None, "")}
    for r0, c0, r1, c1 in chart_anchors(path)["Selection"]:       # the chart covers no written cell
        assert not [rc for rc in written if r0 <= rc[0] <= r1 and c0 <= rc[1] <= c1]
    # the chart's data: the rows with a price (mod-a, 4 of the 10: mod-b has none), as references to the table
    values = xleval_values(path)
    block = next(c.row for c in ws["A"] if str(c.value).startswith("Chart data"))
    refs = [(ws[f"A{r}"].value, values[("Selection", f"C{r}")]) for r in range(block + 2, block + 12)
            if ws[f"A{r}"].value is not None]
    assert all(str(f).startswith("=") for f, _ in refs)
    assert [round(v) for _, v in refs] == [2900, 3300, 3700, 4100]


def test_the_f150_sheet_live_formulas_equal_python_and_json_through_xleval(f150_book):
    path, data = f150_book
    assert data["passing"] >= 1
    assert check_live(path, xleval_values(path), data["candidates"][:10]) == 9 * min(10, data["passing"])
    assert _problems(path) == []


def test_the_f150_sheet_live_formulas_through_the_formulas_engine(f150_book):
    from evbook.verify.cells import formula_cells
    from evbook.verify.engines import FormulasModel

    path, data = f150_book
    # the Selection sheet's formulas and their precedents (the rest of the workbook: tests/test_crosscheck.py)
    got = FormulasModel(path, outputs=[c for c in formula_cells(path) if c[0] == "Selection"]).calculate()
    assert check_live(path, got, data["candidates"][:10]) == 9 * min(10, data["passing"])


@pytest.mark.slow
@pytest.mark.parametrize("template", ["f150-epa", "env200-leaf-modules"])
def test_a_measured_road_load_and_a_pack_of_modules_sheet_and_apply(template, tmp_path):
    """The formulas of a measured road load (f150-epa: vehicle.road_load) and a vehicle whose battery inputs are
    the Pack sheet's (env200-leaf-modules): the live rows equal the JSON through xleval; rank 1 applied builds to
    its values."""
    vehicle = F150.parent / f"{template}.yaml"
    book, js, new = tmp_path / "sel.xlsx", tmp_path / "sel.json", tmp_path / "new.yaml"
    result = run(vehicle, "-o", book, "--json", js, "--top", "3")
    assert result.exit_code == 0, result.output
    data = json.loads(js.read_text(encoding="utf-8"))
    assert data["passing"] >= 1
    assert check_live(book, xleval_values(book), data["candidates"][:3]) == 9 * min(3, data["passing"])
    assert run(vehicle, "--apply", "1", "-o", new).exit_code == 0
    build_workbook(new, tmp_path / "new.xlsx")
    assert assert_build_equals(tmp_path / "new.xlsx", data["candidates"][0]) == len(NAMES) + len(PACK_NAMES)


def test_the_counts_and_rejections_are_the_selections(hand_book):
    path, result, _ = hand_book
    ws = openpyxl.load_workbook(path, data_only=True)["Selection"]
    cells = {ws.cell(r, 3).value: (ws.cell(r, 1).value, ws.cell(r, 2).value) for r in range(1, ws.max_row + 1)}
    assert cells["pairing"] == (48, result.tally.only.get("pairing", 0))      # 48: tests/test_selection.py
    assert cells["empty-under-motor"][0] == 200 and cells["charger-window"][0] == 180
    assert cells["evaluated (motor x inverter x module x series x parallel x charger)"][0] == 240
    assert cells["passing every requirement"][0] == 10


def typed_cell(wb, name: str):
    """The Inputs cell the user types ``name`` into (its named cell is ``=C8`` or ``=C8*factor``)."""
    sheet, ref = defined_names_of(wb)[name]
    m = re.fullmatch(r"=(?:IFERROR\()?\$?([A-Z]+)\$?(\d+)\b.*", str(wb[sheet][ref].value))
    assert m, (name, wb[sheet][ref].value)
    return wb[sheet][f"{m[1]}{m[2]}"]


def defined_names_of(wb):
    return {n: next((s, c.replace("$", "")) for s, c in d.destinations) for n, d in wb.defined_names.items()}


def test_an_edited_named_input_moves_every_row_as_the_hand_formula_says(hand_book, tmp_path):
    path, result, _ = hand_book
    wb = openpyxl.load_workbook(path)
    edits = {"requirements_range": 300.0, "vehicle_rolling_resistance_coefficient": 0.015, "vehicle_mass": 1100.0}
    for name, value in edits.items():           # the hand vehicle types km, a bare number and kg
        typed_cell(wb, name).value = value
    edited = tmp_path / "edited.xlsx"
    wb.save(edited)
    got = xleval_values(edited)
    ws, _, heads, rows = table(path)
    cols = live_columns(heads)
    verdicts = set()
    for r in rows:
        parts, pack = ws[f"{heads['Parts' + chr(39) + ' mass added [kg]']}{r}"].value, ws[f"{heads['Pack mass [kg]']}{r}"].value
        energy = ws[f"{heads['Pack usable energy [kWh]']}{r}"].value * 3.6e6
        volts = ws[f"{heads['Pack nominal voltage [V]']}{r}"].value
        m = 1100.0 + parts + pack
        drag = lambda v: 0.5 * 1.2 * 1e-9 * 2.0 * v ** 2      # noqa: E731
        rng = 0.8 * energy / (0.015 * m * G0 + drag(50 / 3.6)) / 1000
        p_cruise = (0.015 * m * G0 + drag(120 / 3.6)) * (120 / 3.6) / 0.8 / 1000
        v, _, mg, st = cols["range_max_distance"]
        assert got[("Selection", f"{v}{r}")] == pytest.approx(rng, rel=1e-9)
        assert got[("Selection", f"{mg}{r}")] == pytest.approx(rng - 300.0, rel=1e-9)
        assert got[("Selection", f"{st}{r}")] == ("PASS" if rng >= 300 else "FAIL")
        verdicts.add(got[("Selection", f"{st}{r}")])
        assert got[("Selection", f"{cols['cruise_battery_power'][0]}{r}")] == pytest.approx(p_cruise, rel=1e-9)
        assert got[("Selection", f"{cols['cruise_battery_current'][0]}{r}")] == pytest.approx(p_cruise * 1000 / volts,
                                                                                             rel=1e-9)
        assert got[("Selection", f"{heads['Total mass, eq. 12 [kg] (live)']}{r}")] == pytest.approx(m, rel=1e-12)
    assert verdicts == {"PASS", "FAIL"}           # 2/3 of 426 .. 774 km on both sides of 300 km


@pytest.mark.slow
def test_an_edited_frontal_area_moves_the_f150_rows_as_the_vehicle_model(f150_book, tmp_path):
    """The F-150's vehicle.frontal_area typed anew (34 -> 40 ft^2): the rows' live values equal the Python
    vehicle model of each combination with that area (an independent implementation of eqs. 1-16)."""
    from evbook.model import selection_physics as phys

    path, data = f150_book
    wb = openpyxl.load_workbook(path)
    typed_cell(wb, "vehicle_frontal_area").value = 40.0
    edited = tmp_path / "edited.xlsx"
    wb.save(edited)
    got = xleval_values(edited)
    inputs = load(F150)
    si = {**inputs.si, "vehicle_frontal_area": 40.0 * 0.09290304}
    result = sel.select(inputs, load_catalogue())
    ws, _, heads, rows = table(path)
    cols = live_columns(heads)
    for r, cand in zip(rows, result.ranked):
        want = phys.steady(sel.candidate_inputs(si, cand))
        for name in LIVE:
            assert got[("Selection", f"{cols[name][0]}{r}")] == pytest.approx(want[name], rel=1e-9), name
        assert want["range_max_distance"] < cand.requirements["range_max_distance"].value     # more drag


def run(*args):
    return CliRunner().invoke(main, ["select", *map(str, args)])


def assert_build_equals(path, cand: dict) -> int:
    """The named values of the workbook at ``path`` equal the candidate's (JSON) requirements to 1e-9."""
    names = [n for t in NAMES.values() for n in t if n] + [n for n in (*PACK_NAMES, *PACK_NAMES.values()) if n]
    book = workbook_values(path, names)
    req = cand["requirements"]
    checked = 0
    for name, (value, margin, status) in {**NAMES, **{k: (k, None, v) for k, v in PACK_NAMES.items()}}.items():
        assert book[value] == pytest.approx(req[name]["value"], rel=1e-9, abs=0), (name, book[value])
        if margin:
            assert book[margin] == pytest.approx(req[name]["margin"], rel=1e-9, abs=1e-12), name
        if status and req[name]["verdict"] is not None:      # none: the module gives no rating (ASSUMED)
            assert book[status] == req[name]["verdict"], name
        checked += 1
    return checked


@pytest.mark.slow
def test_apply_rank_1_builds_and_shows_the_rows_values(f150_book, tmp_path):
    path, data = f150_book
    new = tmp_path / "new.yaml"
    result = run(F150, "--apply", "1", "-o", new)
    assert result.exit_code == 0, result.output
    assert result.output.splitlines()[-1] == f"wrote {new}: rank 1 typed in; evbook build {new} builds it"
    text = new.read_text(encoding="utf-8")
    first = data["candidates"][0]
    for part in first["parts"].values():
        if part:
            assert re.search(rf"#.*{re.escape(part)}\b", text), part
    raw = yaml.safe_load(text)
    assert (raw["battery"]["series"], raw["battery"]["parallel"]) == (first["series"], first["parallel"])
    assert raw["drivetrain"]["gear_ratio"] == first["gear_ratio"]
    build_workbook(new, tmp_path / "new.xlsx")
    assert assert_build_equals(tmp_path / "new.xlsx", first) == len(NAMES) + len(PACK_NAMES)
    ws, _, heads, rows = table(path)                  # the Selection row's Python values are the same
    for name, unit in LIVE.items():
        assert ws[f"{heads[f'{name} [{unit}] (Python)']}{rows[0]}"].value == pytest.approx(
            first["requirements"][name]["value"], rel=1e-12)


@pytest.mark.slow
def test_every_hand_row_applied_builds_to_its_values(hand_book, tmp_path):
    _, result, vehicle = hand_book
    inputs = load(vehicle)
    cands = to_json(result)["candidates"]
    for cand, row in zip(result.ranked, cands):
        new = tmp_path / f"rank{cand.rank}.yaml"
        new.write_text(applied_vehicle_text(VEHICLE, inputs, cand, vehicle.name), encoding="utf-8")
        build_workbook(new, tmp_path / f"rank{cand.rank}.xlsx")
        assert assert_build_equals(tmp_path / f"rank{cand.rank}.xlsx", row) == len(NAMES) + len(PACK_NAMES)


def one_error_line(result, code, *words):
    assert result.exit_code == code, result.output
    lines = [x for x in result.output.splitlines() if x.strip()]
    assert len(lines) == 1 and lines[0].startswith("evbook: error:"), result.output
    for w in words:
        assert w in lines[0], lines[0]


@pytest.mark.slow
def test_apply_refuses_to_overwrite_without_force(tmp_path):
    new = tmp_path / "new.yaml"
    new.write_text("mine\n", encoding="utf-8")
    one_error_line(run(F150, "--apply", "1", "-o", new), 2, str(new), "exists", "--force")
    assert new.read_text(encoding="utf-8") == "mine\n"
    assert run(F150, "--apply", "1", "-o", new, "--force").exit_code == 0
    assert yaml.safe_load(new.read_text(encoding="utf-8"))["battery"]["module"]
    one_error_line(run(F150, "--apply", "99999", "-o", tmp_path / "x.yaml"), 2, "--apply 99999")
    one_error_line(run(F150, "--apply", "1", "-o", tmp_path / "x.xlsx"), 2, "-o NEW.yaml")
    one_error_line(run(F150, "-o", tmp_path / "x.yaml"), 2, ".xlsx")
    budget = tmp_path / "budget.yaml"         # the F-150 conversion with ratings that pass combinations
    text = (F150.parent / "f150-conversion.yaml").read_text(encoding="utf-8")
    for rating in ("gvwr: 6800 lb", "gawr_front: 3800 lb", "gawr_rear: 3900 lb"):
        assert rating in text
        text = text.replace(rating, rating.split(":")[0] + ": 20000 lb")
    budget.write_text(text, encoding="utf-8")
    one_error_line(run(budget, "--apply", "1", "-o", tmp_path / "c.yaml"), 2, "mass budget")
    assert not (tmp_path / "c.yaml").exists()


def cells(ws) -> dict:
    """{coordinate: value} of a sheet's cells (an array formula by its text)."""
    return {c.coordinate: getattr(c.value, "text", c.value) for row in ws.iter_rows() for c in row
            if c.value is not None}


@pytest.mark.slow
def test_the_workbook_is_the_builds_plus_the_selection_sheet(f150_book, tmp_path):
    path, _ = f150_book
    build_workbook(F150, tmp_path / "built.xlsx")
    a, b = openpyxl.load_workbook(path), openpyxl.load_workbook(tmp_path / "built.xlsx")
    assert a.sheetnames == [*b.sheetnames[:-2], "Selection", *b.sheetnames[-2:]]       # before Names, _evbook
    for name in b.sheetnames:
        if name == "Key":                                 # lists the sheets
            continue
        mine, built = cells(a[name]), cells(b[name])
        if name == "_evbook":                             # the record of the Python-valued cells: also Selection's
            python = json.loads(mine.pop("B3"))
            assert "Selection" in python and {k: v for k, v in python.items() if k != "Selection"} == json.loads(
                built.pop("B3"))
        assert mine == built, name
    assert defined_names(path) == defined_names(tmp_path / "built.xlsx")
    # a workbook with other inputs is refused as evbook build refuses it (exit 3)
    other = tmp_path / "other.xlsx"
    build_workbook(F150, other)
    hand = tmp_path / "hand.yaml"
    hand.write_text(VEHICLE, encoding="utf-8")
    one_error_line(run(hand, "-o", other), 3, "exists", "--force")


def test_check_of_a_select_workbook_is_clean_and_names_the_selection_cells_it_does_not_rerun(hand_book, tmp_path):
    """evbook check rebuilds without a catalogue: the Selection sheet's Python cells (counts, parts, pack figures,
    the 0-60 time, ...) are not rerun and are named in a note, not reported as differing; its live formulas are
    still recomputed; an edited input is still named."""
    path, _, _ = hand_book
    python = openpyxl.load_workbook(path)["Selection"]
    result = CliRunner().invoke(main, ["check", str(path)])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert ": OK: " in lines[0] and "Selection" not in lines[0]
    note = next(x for x in lines if "Selection sheet not rerun" in x)
    assert int(re.search(r"note: (\d+) Python cells", note)[1]) > 10 and python.max_row > 10
    wb = openpyxl.load_workbook(path)
    typed_cell(wb, "vehicle_mass").value = 1234.0
    edited = tmp_path / "edited.xlsx"
    wb.save(edited)
    result = CliRunner().invoke(main, ["check", str(edited)])
    assert result.exit_code != 0 and "vehicle.mass" in result.output, result.output


def test_the_selection_sheet_prints_its_table_across_pages_at_a_legible_scale(f150_book):
    """The table (about 45 columns) printed on one landscape page at the 30 % floor was unreadable: it prints at
    55 % across pages, the rank and front repeated at the left of each; the parts' names, out of the table, are
    listed below it by id (every part of the rows, once)."""
    from evbook.workbook.page_fit import LEGIBLE_SCALE

    path, data = f150_book
    ws = openpyxl.load_workbook(path)["Selection"]
    assert ws.page_setup.scale >= LEGIBLE_SCALE and ws.page_setup.orientation == "landscape"
    assert ws.print_title_cols == "$A:$B"
    _, header, heads, rows = table(path)
    assert "Motor name" not in heads and {"Motor / drive unit", "Inverter", "Module", "Charger"} <= set(heads)
    start = next(c.row for c in ws["A"] if c.value == "The parts in these rows")
    listed = {}
    r = start + 2
    while ws[f"A{r}"].value:
        listed[ws[f"A{r}"].value] = ws[f"E{r}"].value
        r += 1
    catalogue = load_catalogue()
    ids = [p for cand in data["candidates"][:len(rows)] for p in cand["parts"].values() if p]
    assert list(listed) == list(dict.fromkeys(ids))
    assert all(listed[i] == catalogue.part(i).name for i in listed)


@pytest.mark.slow
def test_a_swept_gear_applied_builds_to_its_rows_values(f150_book, tmp_path):
    """The F-150's best combination with a motor of no reduction of its own (its gear the best of the sampled
    window, not the vehicle's 10): applied, the vehicle file types that gear, and builds to the row's values."""
    _, data = f150_book
    catalogue = load_catalogue()
    rank, cand = next((i + 1, c) for i, c in enumerate(data["candidates"])
                      if not catalogue.part(c["parts"]["motor"]).integrated and c["gear_ratio"] != 10)
    new = tmp_path / "swept.yaml"
    assert run(F150, "--apply", str(rank), "-o", new).exit_code == 0
    raw = yaml.safe_load(new.read_text(encoding="utf-8"))
    assert raw["drivetrain"]["gear_ratio"] == cand["gear_ratio"]
    build_workbook(new, tmp_path / "swept.xlsx")
    assert assert_build_equals(tmp_path / "swept.xlsx", cand) == len(NAMES) + len(PACK_NAMES)
