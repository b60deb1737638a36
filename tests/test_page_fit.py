"""Layout helpers (evbook.workbook.page_fit): widths from content, wrapping, page breaks."""

from __future__ import annotations

import io

import xlsxwriter
from xlsxwriter.utility import xl_pixel_width

from evbook.workbook.page_fit import FitSheet, print_setup, wrapped_lines


def _book():
    wb = xlsxwriter.Workbook(io.BytesIO(), {"in_memory": True})
    ws = wb.add_worksheet("S", worksheet_class=FitSheet)
    props = {}

    def wrap(f):
        return wb.add_format({"text_wrap": True, "valign": "top", **props.get(id(f), {})})

    ws.wrap_variant = wrap
    return wb, ws


def test_a_number_column_is_as_wide_as_the_number_it_shows():
    wb, ws = _book()
    fmt = wb.add_format({"num_format": "#,##0.00"})
    ws.write_number(0, 1, 1234567.891, fmt)            # shows 1,234,567.89: 12 characters
    widths = ws.fit()
    # digits and separators are 7 px or less in Calibri 11, one width unit = 7 px
    assert widths[1] >= xl_pixel_width("1,234,567.89") / 7
    # a formula counts by its cached value, in its format
    ws.write_formula(1, 2, "=B1*10", fmt, 12345678.91)
    assert ws.fit()[2] >= xl_pixel_width("12,345,678.91") / 7


def test_text_runs_over_an_empty_neighbour_but_sizes_its_column_when_the_neighbour_is_written():
    wb, ws = _book()
    title = "A long title that may run over into the empty cells on its right"
    ws.write_string(0, 0, title)
    ws.write_string(2, 0, "short")
    ws.write_number(2, 1, 1.0)
    widths = ws.fit()
    assert widths[0] < xl_pixel_width(title) / 7      # the title does not widen column A
    ws.write_string(3, 0, "a label beside a value")
    ws.write_number(3, 1, 2.0)
    assert ws.fit()[0] >= xl_pixel_width("a label beside a value") / 7


def test_text_wider_than_the_cap_wraps_and_its_row_grows():
    wb, ws = _book()
    label = " ".join(["word"] * 40)
    ws.write_string(0, 0, label)
    ws.write_number(0, 1, 1.0)
    widths = ws.fit(max_width=20)
    assert widths[0] == 20
    lines = wrapped_lines(label, 20)
    assert lines >= 8                               # 40 words of ~4.6 units in 20 units
    assert ws.row_heights[0] >= 15 * lines


def test_page_breaks_never_cut_a_chart():
    wb, ws = _book()
    for r in range(200):
        ws.write_string(r, 0, f"row {r}")
        ws.write_number(r, 1, r)
    chart = wb.add_chart({"type": "line"})
    chart.add_series({"values": ["S", 0, 1, 10, 1]})
    chart.set_size({"width": 400, "height": 300})     # 300 px = 225 pt = 15 rows of 15 pt
    ws.insert_chart(25, 3, chart)
    ws.fit()
    info = print_setup(ws, "Test & vehicle", header_rows=(0, 0))
    r1, _ = ws.chart_extent(25, 3, chart, {})
    assert r1 >= 25 + 14
    for brk in info["breaks"]:
        assert not (25 < brk <= r1), (brk, r1)
    assert info["pages"] == len(info["breaks"]) + 1 >= 2


def test_layout_changes_no_formula_and_no_value():
    """evbook check compares the cells of a build that skips the layout (render(layout=False)): fitting the
    columns and rows, wrapping and merging long text and the page setup must leave every formula, value
    and defined name as the laid-out workbook has them."""
    from evbook.io.loader import from_data
    from evbook.model.pipeline import compute_models
    from evbook.verify.cells import book_cells
    from evbook.workbook.writer import render

    from vehicles import VEHICLES, variant

    for key in ("f150", "van_uphill"):
        inp = from_data(variant(**VEHICLES[key]))
        m = compute_models(inp)
        args = (inp, m)
        laid_out = render(*args, package=False)[1]
        bare = render(*args, package=False, layout=False)[1]
        assert laid_out.sheets[0].merged_spans or any(ws.merged_spans for ws in laid_out.sheets), \
            "the layout merged no cell: the comparison would not cover merges"
        a, b = book_cells(laid_out), book_cells(bare)
        assert len(a.formulas) > 1000 and a.formulas == b.formulas, key
        assert a.values == b.values and a.names == b.names, key


def test_the_number_policy_restyles_the_cell_as_it_stands():
    """The policy gives a number or a formula with a number its format, and leaves a cell that a later write
    made a boolean or a text with the format that write gave it; a number xlsxwriter refused (off the grid)
    is skipped, not an error."""
    wb, ws = _book()
    policy_fmt, own = wb.add_format({"num_format": "#,##0.0"}), wb.add_format({"bold": True})
    ws.number_policy = lambda fmt, unit, value: policy_fmt
    ws.write_number(0, 0, 1.5)
    ws.write_formula(1, 0, "=A1*2", None, 3.0)
    ws.write_number(2, 0, 4.0)
    ws.write_boolean(2, 0, True, own)                  # the number written over
    ws.write_number(3, 0, 5.0)
    ws.write_string(3, 0, "five", own)
    assert ws.write_number(0, 20_000, 6.0) == -1       # beyond Excel's 16,384 columns: nothing stored
    ws.apply_number_policy()
    kinds = {r: (type(ws.table[r][0]).__name__, ws.table[r][0].format) for r in range(4)}
    assert kinds == {0: ("Number", policy_fmt), 1: ("Formula", policy_fmt), 2: ("Boolean", own),
                     3: ("String", own)}
    assert ws.table[1][0].formula == "A1*2" and ws.table[1][0].value == 3.0     # only the format changed
