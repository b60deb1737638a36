"""The Pack sheet: a pack built from cells or modules, as live formulas over its named input cells.

The rows (quantity, formula, Python value, units, closed form) are :func:`evbook.model.pack.pack_rows`;
this module lays them out in the columns of :data:`evbook.workbook.layout.PACK`. The rows named
``battery_mass``, ``battery_specific_energy``, ``battery_max_power`` and ``battery_voltage`` are the
cells every other sheet's formulas read for the battery: with a pack they are formulas here, not inputs.
"""

from __future__ import annotations

from ...model.pack import pack_rows
from ..layout import PACK, SHEET_PACK


def write_pack(w):
    b, ws, c = w.b, w.ws_pack, PACK
    for col, width in enumerate(c.widths):
        ws.set_column(col, col, width)
    ws.write_string(2, 0, "Every value is a live formula over the yellow cells of the Inputs sheet (battery.series, "
                    "battery.parallel, battery.%s, ...); the models read the four battery inputs below." %
                    w.inputs.pack_kind, b.f_name)
    for col, h in enumerate(c.headers):
        ws.write_string(c.header_row, col, h, b.f_header)
    ws.freeze_panes(c.header_row + 1, 0)
    row = c.header_row + 1
    section = None
    w.pack_rows = {}
    for pr in pack_rows(w.inputs, w.model, w.dynamic, w.cycles):
        if pr.section != section:
            section = pr.section
            row += section is not None and row > c.header_row + 1
            ws.write_string(row, 0, section, b.f_subtitle)
            row += 1
        ws.write_string(row, c.quantity, pr.label, b.f_text)
        ws.write_string(row, c.symbol, pr.symbol, b.f_text)
        number = isinstance(pr.value, (int, float)) and not isinstance(pr.value, bool)
        value = float(pr.value) if number else pr.value
        status = pr.unit == "PASS/FAIL"
        b.formula(ws, row, c.value, pr.formula, value, b.f_check if status else b.f_output if number
                  else b.f_formula_gen)
        if status:
            b.colour_status(ws, row, c.value)
        b.define(pr.name, SHEET_PACK, row, c.value, unit=pr.unit)
        ws.write_string(row, c.unit, pr.unit, b.f_text)
        if pr.shown is not None:
            divisor, unit = pr.shown
            shown = value / divisor if number else value
            b.formula(ws, row, c.shown, f"=IF(ISNUMBER({pr.name}),{pr.name}/{divisor!r},{pr.name})", shown,
                      b.f_output if number else b.f_formula_gen)
            ws.write_string(row, c.shown_unit, unit, b.f_text)
        ws.write_string(row, c.name, pr.name, b.f_name)
        ws.write_string(row, c.source, pr.source, b.f_text)
        w.pack_rows[pr.name] = (row, pr)
        row += 1
    w.pack_end_row = row
