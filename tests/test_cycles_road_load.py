"""Drive cycles with a measured road load (issues 11 + 14): the cycle model uses the coastdown road load.

Expected values: an independent integration written here (its own resampling
of the trace and Simpson quadrature of P = F v with F = A m/m_test + B v + C v^2
+ (m + m_rot) a), the paper's own terms as coefficients (must equal the
coefficient-free build), and the ``formulas`` engine over the workbook.
"""

from __future__ import annotations

import numpy as np
import openpyxl
import pytest

from evbook.io import cycle_data, loader
from evbook.model import cycles as model_cycles
from evbook.physics import cycles as cy
from evbook.physics.trace_following import trace_following
from _xlsx import named_values
from evbook.verify.cells import formula_cells
from evbook.verify.engines import FormulasModel, cached_values, defined_names
from evbook.workbook.build import build_workbook
from vehicles import ROOT, variant, write_yaml
from evbook.model.vehicle_parameters import vehicle_of

EPA_BLOCK = {"a": "25.99 lbf", "b": "0.2282 lbf/mph", "c": "0.03257 lbf/mph^2", "test_mass": "5000 lb"}
CYCLES = ["udds", "hwfet"]


def measured_with_cycles(**changes):
    data = variant(vehicle__drag_coefficient=None, vehicle__rolling_resistance_coefficient=None,
                   vehicle__road_load=dict(EPA_BLOCK), vehicle__rotating_mass="60 kg", **changes)
    data["cycles"] = list(CYCLES)
    data.pop("studies", None)
    return data


@pytest.fixture(scope="module")
def measured_book(tmp_path_factory):
    root = tmp_path_factory.mktemp("cycrl")
    y = write_yaml(root / "m.yaml", measured_with_cycles())
    x = root / "m.xlsx"
    build_workbook(y, x)
    return y, x


def independent_wheel_energy(time, speed, m, m_rot, a, b, c, m_test, sub=16):
    """E+ and E- [J] by resampling each step at ``sub`` intervals and Simpson's rule on P = F v."""
    pos = neg = 0.0
    for i in range(1, len(time)):
        h = time[i] - time[i - 1]
        acc = (speed[i] - speed[i - 1]) / h
        s = np.linspace(0.0, h, 2 * sub + 1)
        v = speed[i - 1] + acc * s
        force = a * m / m_test + b * v + c * v * v + (m + m_rot) * acc
        p = force * v
        w = np.ones_like(s)
        w[1:-1:2], w[2:-1:2] = 4.0, 2.0
        e = h / (6 * sub) * np.sum(w * p)
        pos += max(e, 0.0)
        neg += min(e, 0.0)
    return pos, neg


def test_road_load_vehicle_with_cycles_builds_and_agrees_with_an_independent_integration(measured_book):
    y, x = measured_book
    si = loader.load(y).si
    # the coastdown block by hand in SI (lbf, mph)
    lbf, mph, lb = 4.4482216152605, 0.44704, 0.45359237
    a, b, c, m_test = 25.99 * lbf, 0.2282 * lbf / mph, 0.03257 * lbf / mph**2, 5000 * lb
    assert si["vehicle_road_load_c"] == pytest.approx(c, rel=1e-12)
    m = si["vehicle_mass"] + si["battery_mass"]
    values = named_values(x)
    for name in CYCLES:
        cyc = cycle_data.load_bundled(name)
        pos, neg = independent_wheel_energy(cyc.time, cyc.speed, m, 60.0, a, b, c, m_test)
        assert values[f"cycle_{name}_wheel_energy_positive"] == pytest.approx(pos / 3.6e6, rel=1e-3)
        assert values[f"cycle_{name}_wheel_energy_negative"] == pytest.approx(neg / 3.6e6, rel=1e-3)
        # and the paper's C_D/f_r road load would be far off (the measured one is ~20-35 % lower): not that one
        paper = loader.load(ROOT / "templates" / "f150.yaml").si
        pa = paper["vehicle_rolling_resistance_coefficient"] * m * paper["environment_gravity"]
        pc = 0.5 * paper["environment_air_density"] * paper["vehicle_drag_coefficient"] * paper["vehicle_frontal_area"]
        ppos, _ = independent_wheel_energy(cyc.time, cyc.speed, m, 60.0, pa, 0.0, pc, m)
        assert abs(values[f"cycle_{name}_wheel_energy_positive"] - ppos / 3.6e6) > 0.05 * ppos / 3.6e6
    # the Cycles sheet shows the coastdown terms
    assert values["cycle_road_load_b"] == pytest.approx(b, rel=1e-12)
    assert values["cycle_road_load_c"] == pytest.approx(c, rel=1e-12)
    assert values["cycle_road_load_a"] == pytest.approx(a * m / m_test, rel=1e-12)


def test_paper_terms_as_coefficients_give_the_coefficient_free_cycle_outputs(tmp_path):
    paper = loader.load(ROOT / "templates" / "f150.yaml")
    si = paper.si
    m = si["vehicle_mass"] + si["battery_mass"]
    a = si["vehicle_rolling_resistance_coefficient"] * m * si["environment_gravity"]
    c = 0.5 * si["environment_air_density"] * si["vehicle_drag_coefficient"] * si["vehicle_frontal_area"]
    data = variant(vehicle__drag_coefficient=None, vehicle__rolling_resistance_coefficient=None,
                   vehicle__road_load={"a": f"{a!r} N", "b": "0 N*s/m", "c": f"{c!r} kg/m", "test_mass": f"{m!r} kg"})
    coef = loader.load(write_yaml(tmp_path / "coef.yaml", data))
    op, oc = model_cycles.compute(paper).outputs(), model_cycles.compute(coef).outputs()
    assert len(op) >= 4 * 9 and set(op) == set(oc)
    for k in op:
        if isinstance(op[k], (bool, str)):
            assert oc[k] == op[k], k
        else:
            assert oc[k] == pytest.approx(op[k], rel=1e-12, abs=1e-12), k
    for cyc in paper.cycles:
        tp = trace_following(cyc, vehicle_of(paper.si), paper.motor)
        tc = trace_following(cyc, vehicle_of(coef.si), coef.motor)
        assert (tc.met, tc.missed_steps) == (tp.met, tp.missed_steps)
        assert tc.worst_ratio == pytest.approx(tp.worst_ratio, rel=1e-12)


def _input_cell(path, name):
    """(sheet, cell) of the value a person types for input ``name`` (column C of its Inputs row)."""
    sheet, cell = defined_names(path)[name]
    row = int(cell.replace("$", "").lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ"))
    return sheet, f"C{row}"


def test_formulas_engine_agrees_and_an_edited_coefficient_moves_the_cycle_results(measured_book):
    y, x = measured_book
    cached = cached_values(x)
    # compiled once, the Cycles sheet and its precedents only; calculate() leaves the model as loaded
    model = FormulasModel(x, outputs=[c for c in formula_cells(x) if c[0] == "Cycles"])
    got = model.calculate()
    cells = [k for k in got if k[0] == "Cycles"]
    assert len(cells) > 30
    for k in cells:
        if isinstance(cached[k], float):
            assert got[k] == pytest.approx(cached[k], rel=1e-9, abs=1e-12), k
        else:
            assert got[k] == cached[k], k
    # typing a new C in the Inputs sheet (as the user gave it, lbf/mph^2) moves the cycle energies to the
    # Python model of the edited vehicle
    inp = loader.load(y)
    cell = _input_cell(x, "vehicle_road_load_c")
    wb = openpyxl.load_workbook(x, data_only=True)
    typed = wb[cell[0]][cell[1]].value
    assert typed == pytest.approx(0.03257)
    edited = model.calculate({cell: typed * 1.5})
    si2 = dict(inp.si, vehicle_road_load_c=inp.si["vehicle_road_load_c"] * 1.5)
    veh2 = cy.CycleVehicle.of(vehicle_of(si2))
    names = defined_names(x)
    for cyc in inp.cycles:
        want = cy.evaluate(cyc, veh2)
        s, c = names[f"cycle_{cyc.name}_wheel_energy_positive"]
        key = (s, c.replace("$", ""))
        assert edited[key] == pytest.approx(want.wheel_energy_positive / 3.6e6, rel=1e-9)
        assert edited[key] > 1.02 * cached[key]
