"""Layout that fits: column widths from the content, wrapped text with row heights that fit, print setup.

Every sheet of the workbook is a :class:`FitSheet` (an xlsxwriter worksheet
class, passed to ``Workbook.add_worksheet(name, worksheet_class=FitSheet)``).
It remembers what each cell will *show* (text, or a number as its number
format renders it) and, at the end, :meth:`FitSheet.fit` sets

* each column's width to its widest cell, where a cell counts only if it has
  to fit: numbers always (a number too wide for its column shows ``###``);
  text when the cell to its right is written (otherwise it may run over into
  the empty neighbour, as titles and notes do); wrapped text by its longest
  word;
* a column capped at ``max_width``; text longer than that is wrapped (the
  caller's wrap variant of its format) and its row made tall enough for the
  lines;
* the height of every row holding wrapped text to its number of lines, at
  most Excel's 409 pt (:data:`evbook.io.limits.MAX_ROW_HEIGHT`); text that
  may need more (a user's notes, a motor description) is written with
  :meth:`FitSheet.write_text_block`: one cell, merged down over as many rows
  as its lines need, so that all of it shows and it reads back as one text.

:func:`print_setup` gives a sheet its page: A4 landscape (or portrait), a
fixed scale that fits the used columns to the page width, repeated header
rows, a header and footer with the vehicle name, sheet name and page number,
and manual page breaks placed so that no chart and no kept-together block is
split across two pages.

Widths are estimated with xlsxwriter's Calibri 11 character metrics
(:func:`xlsxwriter.utility.xl_pixel_width`); LibreOffice's substitute fonts
render narrower than that, so the estimate is on the safe side in both.
"""

from __future__ import annotations

import math
from bisect import bisect_left

from xlsxwriter.utility import xl_cell_to_rowcol, xl_pixel_width, xl_rowcol_to_cell
from xlsxwriter.worksheet import Worksheet, convert_cell_args

from ..io.limits import MAX_CELL_TEXT, MAX_ROW_HEIGHT, LimitExceeded

#: Pixels of one column-width unit (Excel: the width of '0' in Calibri 11).
PX_PER_UNIT = 7.0
#: Millimetres of one stored column-width unit as LibreOffice lays out a page (measured over UNO: a
#: column stored as 52.71 units is 130.2 mm wide; Excel's Calibri grid is narrower, 7 px + 5 a unit).
MM_PER_UNIT_PRINT = 2.47
#: Default row height [pt] and its pixels.
ROW_PT = 15.0
PX_PER_PT = 4.0 / 3.0
#: Height [pt] a row of a text block is planned for: below Excel's 409 pt, leaving room for a wider
#: font's extra lines.
BLOCK_ROW_PT = 360.0

#: The print scale [%] down to which :func:`print_setup` shrinks a sheet that fits the page width at a
#: larger one, where that saves a page: 11-pt cell text prints at 6 pt, as small as a printed table reads
#: comfortably. (A sheet whose columns need a smaller scale to fit the width prints at that scale.)
LEGIBLE_SCALE = 55
#: The smallest print scale [%]: 11-pt text prints at 3.3 pt. A sheet wider than its page at this scale prints
#: its columns across more than one page instead of shrinking further (the Trace sheet of a motor per axle).
MIN_PRINT_SCALE = 30
#: A4 [mm], margins [in] used by :func:`print_setup`.
A4_MM = (297.0, 210.0)
MARGIN_LR_IN, MARGIN_TB_IN, MARGIN_HF_IN = 0.4, 0.6, 0.25


def _num_text(value, num_format) -> str:
    """A number as a number format like ``#,##0.00`` shows it (General: up to 10 significant figures)."""
    v = float(value)
    nf = num_format or "General"
    if nf == "General":
        if v != 0 and (abs(v) >= 1e11 or abs(v) < 1e-9):
            return f"{v:.5E}"
        text = f"{v:.10g}"
        return text
    body = nf.split(";")[0]
    decimals = len(body.split(".")[1].rstrip("%")) if "." in body else 0
    sep = "," if "," in body else ""
    if body.endswith("%"):
        v *= 100
    text = f"{v:{sep}.{decimals}f}"
    return text + ("%" if body.endswith("%") else "")


def text_units(text: str, fmt=None) -> float:
    """Width of ``text`` in column-width units, for the font of ``fmt`` (size, bold)."""
    size = getattr(fmt, "font_size", 11) or 11
    bold = bool(getattr(fmt, "bold", False))
    px = max(xl_pixel_width(line) for line in str(text).split("\n")) if text else 0
    return px / PX_PER_UNIT * (size / 11.0) * (1.08 if bold else 1.0)


def wrapped_lines(text: str, width_units: float, fmt=None) -> int:
    """Lines that ``text`` takes when word-wrapped in a column ``width_units`` wide."""
    lines = 0
    for para in str(text).split("\n"):
        words = para.split(" ")
        line, n = "", 1
        for w in words:
            trial = f"{line} {w}".strip()
            if text_units(trial, fmt) + 0.8 > width_units and line:
                n += 1
                line = w
            else:
                line = trial
        lines += n
    return max(1, lines)


class FitSheet(Worksheet):
    """A worksheet that remembers what every cell shows, to fit columns and rows to it (see the module)."""

    def __init__(self):
        super().__init__()
        self.shown: dict = {}             # (row, col) -> (text, fmt, is_number)
        self.chart_boxes: list = []       # (first_row, first_col, chart) as inserted
        self.keep_together: list = []     # (first_row, last_row) blocks not to split across pages
        self.row_heights: dict = {}       # row -> height [pt] set explicitly
        self.wrap_variant = None          # callable(fmt) -> the same format with text_wrap
        self._rewrite: dict = {}          # (row, col) -> callable(fmt) writing a text or formula cell again
        self.values: dict = {}            # (row, col) -> the number a numeric cell holds (the policy's cells)
        self.user_widths: dict = {}       # col -> width set by the writer (kept where nothing fits)
        self.number_policy = None         # callable(fmt, unit, value) -> policy format, or None to keep
        self.axis_cells: set = set()      # cells of sweep axes (their decimals follow the step)
        self.merged_spans: list = []      # (row, first col, last col) merged by fit() to wrap long text
        self.edge = None                  # last column of the grid (set by fit)
        self.text_blocks: dict = {}       # (row, col) -> (last row, last col, width) of write_text_block

    # -- recording writes --------------------------------------------------
    @convert_cell_args
    def write_string(self, row, col, string, cell_format=None):
        if len(str(string)) > MAX_CELL_TEXT:      # xlsxwriter would cut it silently
            raise LimitExceeded(f"{self.name}!{xl_rowcol_to_cell(row, col)}: a text of {len(str(string)):,} "
                                f"characters, above Excel's {MAX_CELL_TEXT:,} a cell (nothing is cut off)")
        self.shown[(row, col)] = (str(string), cell_format, False)
        self.values.pop((row, col), None)
        self._rewrite[(row, col)] = lambda f: Worksheet.write_string(self, row, col, string, f)
        return super().write_string(row, col, string, cell_format)

    @convert_cell_args
    def write_number(self, row, col, number, cell_format=None):
        nf = getattr(cell_format, "num_format", "General") if cell_format is not None else "General"
        self.shown[(row, col)] = (_num_text(number, nf), cell_format, True)
        self.values[(row, col)] = float(number)
        self._rewrite.pop((row, col), None)
        return super().write_number(row, col, number, cell_format)

    def _record_formula(self, row, col, cell_format, value):
        """What a formula cell shows with its cached ``value``, for the widths and the number formats."""
        if isinstance(value, bool):
            shown, is_num = ("TRUE" if value else "FALSE"), True
        elif isinstance(value, (int, float)):
            nf = getattr(cell_format, "num_format", "General") if cell_format is not None else "General"
            shown, is_num = _num_text(value, nf), True
            self.values[(row, col)] = float(value)
        else:
            shown, is_num = str(value), False
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            self.values.pop((row, col), None)
        self.shown[(row, col)] = (shown, cell_format, is_num)

    @convert_cell_args
    def write_formula(self, row, col, formula, cell_format=None, value=0):
        self._record_formula(row, col, cell_format, value)
        self._rewrite[(row, col)] = lambda f: Worksheet.write_formula(self, row, col, formula, f, value)
        return super().write_formula(row, col, formula, cell_format, value)

    def write_single_array_formula(self, row, col, formula, cell_format=None, value=0):
        """A one-cell array formula (``{=...}``), recorded like :meth:`write_formula`."""
        self._record_formula(row, col, cell_format, value)
        self._rewrite[(row, col)] = lambda f: Worksheet.write_array_formula(self, row, col, row, col, formula, f,
                                                                           value)
        return Worksheet.write_array_formula(self, row, col, row, col, formula, cell_format, value)

    @convert_cell_args
    def write_url(self, row, col, url, cell_format=None, string=None, tip=None):
        out = super().write_url(row, col, url, cell_format, string, tip)
        self.shown[(row, col)] = (string or url, cell_format, False)
        self._rewrite.pop((row, col), None)
        self.values.pop((row, col), None)
        return out

    @convert_cell_args
    def insert_chart(self, row, col, chart, options=None):
        self.chart_boxes.append((row, col, chart, dict(options or {})))
        return super().insert_chart(row, col, chart, options)

    @convert_cell_args
    def write_boolean(self, row, col, boolean, cell_format=None):
        self.shown[(row, col)] = ("TRUE" if boolean else "FALSE", cell_format, True)
        self._rewrite.pop((row, col), None)
        self.values.pop((row, col), None)
        return super().write_boolean(row, col, boolean, cell_format)

    def set_column(self, first_col, last_col=None, width=None, cell_format=None, options=None):
        if isinstance(first_col, str):          # "A:C"
            a, _, z = first_col.partition(":")
            width, cell_format, options = last_col, width, cell_format
            first_col, last_col = xl_cell_to_rowcol(a + "1")[1], xl_cell_to_rowcol((z or a) + "1")[1]
        if width is not None:
            for c in range(first_col, last_col + 1):
                self.user_widths[c] = width
        return super().set_column(first_col, last_col, width, cell_format, options)

    def write_text_block(self, row, col, text, cell_format, width: float, last_col: int | None = None) -> int:
        """Write ``text`` (a user's, of any length up to a cell's) into one cell that shows all of it.

        The cell spans columns ``col`` to ``last_col`` (:meth:`fit` widens the last one if they are
        narrower than ``width`` units together) and is merged down over as many rows as its wrapped
        lines need at that width, each below Excel's 409 pt. The text stays in the one cell
        (``row``, ``col``), where a defined name finds it. Returns the number of rows used.
        """
        last_col = col if last_col is None else last_col
        size = getattr(cell_format, "font_size", 11) or 11
        need = wrapped_lines(text, width, cell_format) * ROW_PT * size / 11.0 + 2
        rows = max(1, math.ceil(need / BLOCK_ROW_PT))
        if rows > 1 or last_col > col:
            Worksheet.merge_range(self, row, col, row + rows - 1, last_col, "", cell_format)
        self.write_string(row, col, text, cell_format)
        self.text_blocks[(row, col)] = (row + rows - 1, last_col, float(width))
        return rows

    def set_row(self, row, height=None, cell_format=None, options=None):
        if height is not None:
            if height > MAX_ROW_HEIGHT:
                raise ValueError(f"{self.name} row {row + 1}: {height:g} pt is above Excel's {MAX_ROW_HEIGHT:g} pt "
                                 "(write tall text with write_text_block)")
            self.row_heights[row] = height
        return super().set_row(row, height, cell_format, options)

    # -- fitting -----------------------------------------------------------
    def column_widths(self, min_width=4.0, max_width=60.0, fixed=None, wrap_width=12.0) -> dict:
        """The width of every written column (units), from what its cells show (see the module)."""
        fixed = dict(fixed or {})
        widths: dict = {}
        for (row, col), (text, fmt, is_num) in self.shown.items():
            if col in fixed or not text or (row, col) in self.text_blocks:
                continue
            wrap = bool(getattr(fmt, "text_wrap", False))
            if is_num:
                need = text_units(text, fmt) + 1.5
            elif wrap:
                # wrapped text (headers): its longest word, or a few words a line
                longest = max((text_units(w, fmt) for w in text.split()), default=0)
                need = max(longest, min(text_units(text, fmt), wrap_width)) + 1.0
            elif (row, col + 1) not in self.shown or not self.shown[(row, col + 1)][0]:
                continue                    # may run over into the empty cell on its right
            else:
                need = text_units(text, fmt) + 1.0
            widths[col] = max(widths.get(col, min_width), min(need, max_width) if not is_num else need)
        # text at the right end of the grid (nothing written to its right in any row of the grid)
        # sizes its own column, up to the cap
        edge0 = max(widths, default=-1)
        for (row, col), (text, fmt, is_num) in self.shown.items():
            if is_num or not text or col in fixed or col < edge0 or getattr(fmt, "text_wrap", False) \
                    or (row, col) in self.text_blocks:
                continue
            if col == edge0 or col > edge0:
                need = text_units(text, fmt) + 1.0
                widths[col] = max(widths.get(col, min_width), min(need, max_width))
        widths.update(fixed)
        return widths

    def unit_of(self, row: int, col: int, headers: dict | None = None) -> str:
        """The unit a number is shown in: the unit cell on its right, else ``[unit]`` of its column header
        (the nearest wrapped or bracketed text above it; ``headers`` from :meth:`column_headers`)."""
        right = self.shown.get((row, col + 1))
        if right is not None and not right[2] and right[0] and len(right[0]) <= 10 and " " not in right[0]:
            return right[0]
        rows, units = (headers if headers is not None else self.column_headers()).get(col, ((), ()))
        k = bisect_left(rows, row)
        return units[k - 1] if k else "-"

    def column_headers(self) -> dict:
        """{column: (rows, units)}: the text cells that name the unit of the numbers below them (wrapped
        text, or text with a ``[unit]``, whose unit is that or ``-``), rows increasing. One pass over the
        cells, so that finding every number's header costs a bisection, not a walk up its column."""
        found: dict = {}
        for (r, c), (text, fmt, is_num) in self.shown.items():
            if is_num or not (getattr(fmt, "text_wrap", False) or "[" in text):
                continue
            unit = text[text.rindex("[") + 1:text.rstrip().rindex("]")].strip() \
                if "[" in text and text.rstrip().endswith("]") else "-"
            found.setdefault(c, []).append((r, unit))
        return {c: tuple(zip(*sorted(v))) for c, v in found.items()}

    def apply_number_policy(self):
        """Give every number the format of the policy for its unit (see :mod:`evbook.workbook.numformat`)."""
        if self.number_policy is None:
            return
        headers = self.column_headers()
        for (row, col), value in self.values.items():
            text, fmt, is_num = self.shown[(row, col)]
            if (row, col) in self.axis_cells:
                continue                    # the writer chose the axis format from its step
            cells = self.table.get(row, {})
            if col not in cells:
                continue                    # a write xlsxwriter refused (off the grid): nothing stored
            new = self.number_policy(fmt, self.unit_of(row, col, headers), value)
            if new is None or new is fmt:
                continue
            # the cell as xlsxwriter stored it (a number, a formula or a one-cell array formula: the writes that
            # set `values`, each of which a later write of another kind removes), with the policy's format: what
            # writing it again would store, without xlsxwriter's checks and formula preparation a second time
            # (the F-150's policy pass 0.074 s -> 0.035 s a build)
            cells[col] = cells[col]._replace(format=new)
            self.shown[(row, col)] = (_num_text(value, getattr(new, "num_format", "General")), new, True)

    def fit(self, min_width=4.0, max_width=60.0, fixed=None, wrap_width=12.0) -> dict:
        """Set column widths and the heights of rows with wrapped text; return the widths."""
        self.apply_number_policy()
        widths = self.column_widths(min_width, max_width, fixed, wrap_width)
        for (_row, col), (_, last_col, need) in self.text_blocks.items():     # a text block's planned width
            have = sum(widths.get(c, self.user_widths.get(c, 8.43)) for c in range(col, last_col + 1))
            if have < need:
                widths[last_col] = widths.get(last_col, self.user_widths.get(last_col, 8.43)) + need - have
        for col, w in widths.items():
            Worksheet.set_column(self, col, col, round(w, 1))
        self.fitted_widths = {**self.user_widths, **widths}
        # the grid's right edge: the last column whose cells had to fit
        counted = [c for c in widths]
        self.edge = max(counted) if counted else 0
        heights: dict = {}
        for (row, col), (text, fmt, is_num) in sorted(self.shown.items()):
            if is_num or not text:
                continue
            if (row, col) in self.text_blocks:       # its lines shared out over its rows
                last_row, last_col, _ = self.text_blocks[(row, col)]
                width = sum(widths.get(c, self.user_widths.get(c, 8.43)) for c in range(col, last_col + 1))
                size = getattr(fmt, "font_size", 11) or 11
                share = (wrapped_lines(text, width, fmt) * ROW_PT * size / 11.0 + 2) / (last_row - row + 1)
                for r in range(row, last_row + 1):
                    heights[r] = max(heights.get(r, 0), share)
                continue
            wrap = bool(getattr(fmt, "text_wrap", False))
            neighbour = (row, col + 1) in self.shown and self.shown[(row, col + 1)][0]
            span = [col]
            if not wrap and not neighbour:
                # runs over into empty cells: fine while it stays inside the grid; else wrap it
                # in a merged cell up to the edge
                need, c, width = text_units(text, fmt) + 1.0, col, widths.get(col, 8.43)
                while width < need and c < self.edge and (row, c + 1) not in self.shown:
                    c += 1
                    width += widths.get(c, 8.43)
                if width >= need:
                    continue
                span = list(range(col, c + 1))
            elif not wrap and text_units(text, fmt) + 1.0 <= widths.get(col, 8.43):
                continue
            width = sum(widths.get(c, 8.43) for c in span)
            size = getattr(fmt, "font_size", 11) or 11
            if not wrap and wrapped_lines(text, width, fmt) * ROW_PT * size / 11.0 + 2 > MAX_ROW_HEIGHT:
                continue        # wrapped it would outgrow a row (a long copy of inputs): one line, in full
            if not wrap and self.wrap_variant is not None and (row, col) in self._rewrite:
                fmt = self.wrap_variant(fmt)
                if len(span) > 1:
                    Worksheet.merge_range(self, row, span[0], row, span[-1], "", fmt)
                    self.merged_spans.append((row, span[0], span[-1]))
                self._rewrite[(row, col)](fmt)
                self.shown[(row, col)] = (text, fmt, False)
            size = getattr(fmt, "font_size", 11) or 11
            lines = wrapped_lines(text, width, fmt)
            heights[row] = max(heights.get(row, 0), lines * ROW_PT * size / 11.0 + 2)
        for row, h in heights.items():
            if h > self.row_heights.get(row, ROW_PT):
                self.set_row(row, min(h, MAX_ROW_HEIGHT))      # Excel's limit; tall text is a text block
        return widths

    # -- geometry ----------------------------------------------------------
    def col_px(self, col: int) -> float:
        """Pixel width of a column after :meth:`fit` (default 8.43 units)."""
        w = getattr(self, "fitted_widths", {}).get(col, 8.43)
        return w * PX_PER_UNIT + 5

    def col_mm(self, col: int) -> float:
        """Printed width of a column [mm] at 100 % (LibreOffice's layout, the wider of the two)."""
        # xlsxwriter stores width + 0.71 (Excel's padding); LibreOffice lays that out at ~2.47 mm a unit
        return (getattr(self, "fitted_widths", {}).get(col, 8.43) + 0.71) * MM_PER_UNIT_PRINT + 0.1

    def row_pt(self, row: int) -> float:
        return self.row_heights.get(row, ROW_PT)

    def last_written(self) -> tuple[int, int]:
        """(last row, last column) holding a cell or a chart."""
        rows = [r for r, _ in self.shown] or [0]
        cols = [c for _, c in self.shown] or [0]
        last_r, last_c = max(rows), max(cols)
        for r, c, chart, opt in self.chart_boxes:
            r1, c1 = self.chart_extent(r, c, chart, opt)
            last_r, last_c = max(last_r, r1), max(last_c, c1)
        return last_r, last_c

    def chart_extent(self, row, col, chart, opt) -> tuple[int, int]:
        """The last (row, column) a chart inserted at (row, col) covers, from its size and the fitted grid."""
        width = chart.width * opt.get("x_scale", 1) + opt.get("x_offset", 0)
        height = chart.height * opt.get("y_scale", 1) + opt.get("y_offset", 0)
        c, px = col, 0.0
        while True:
            px += self.col_px(c)
            if px >= width:
                break
            c += 1
        r, pt = row, 0.0
        while True:
            pt += self.row_pt(r)
            if pt * PX_PER_PT >= height:
                break
            r += 1
        return r, c


def print_setup(ws: FitSheet, vehicle: str, header_rows: tuple[int, int] | None = None, landscape=True,
                last_col: int | None = None, last_row: int | None = None, breaks_between=(),
                repeat_cols: tuple[int, int] | None = None, scale: int | None = None) -> dict:
    """Page setup of one sheet (see the module docstring); returns what it decided (scale, breaks, pages).

    Parameters
    ----------
    ws : FitSheet
        The sheet, after :meth:`FitSheet.fit`.
    vehicle : str
        The vehicle name for the page header (text from the user: written
        with ``&&`` escaping, never interpreted).
    header_rows : (int, int), optional
        First and last row to repeat at the top of every printed page.
    breaks_between : iterable of int
        Rows before which a new page may start preferably (block starts).
    repeat_cols : (int, int), optional
        First and last column to repeat at the left of every printed page (a wide table printed across pages).
    scale : int, optional
        A fixed print scale [%] (at least :data:`MIN_PRINT_SCALE`) instead of the one that fits the width: a
        table wider than its page prints across pages at a legible size, ``repeat_cols`` on each.
    """
    last_r, last_c = ws.last_written()
    last_c = last_c if last_col is None else last_col
    last_r = last_r if last_row is None else last_row
    if landscape:
        ws.set_landscape()
        page_w_mm, page_h_mm = A4_MM
    else:
        ws.set_portrait()
        page_h_mm, page_w_mm = A4_MM
    ws.set_paper(9)
    ws.set_margins(left=MARGIN_LR_IN, right=MARGIN_LR_IN, top=MARGIN_TB_IN, bottom=MARGIN_TB_IN)
    name = vehicle.replace("&", "&&")[:80]
    sheet = ws.name.replace("&", "&&")
    ws.set_header(f"&L&8 {name}&R&8 evbook: {sheet}", {"margin": MARGIN_HF_IN})
    ws.set_footer(f"&L&8 {sheet}&R&8 Page &P of &N", {"margin": MARGIN_HF_IN})
    # no print_area: LibreOffice 7.4 crashes exporting a PDF whose print range cuts text that runs
    # over into empty cells; the used range (cells and charts) is what prints
    if header_rows is not None:
        ws.repeat_rows(*header_rows)
    if repeat_cols is not None:
        ws.repeat_columns(*repeat_cols)
    # a fixed scale: the used columns fill the printable width (manual page breaks stay honoured,
    # which they are not under "fit to pages")
    width_mm = sum(ws.col_mm(c) for c in range(last_c + 1))
    printable_w_mm = page_w_mm - 2 * MARGIN_LR_IN * 25.4
    fit_scale = max(MIN_PRINT_SCALE, min(100, math.floor(100 * printable_w_mm / width_mm * 0.98)))
    if scale is not None:
        fit_scale = max(MIN_PRINT_SCALE, min(100, scale))
    across = max(1, math.ceil(width_mm * fit_scale / 100 / (printable_w_mm * 0.98)))   # pages side by side
    if repeat_cols is not None and across > 1:     # each page after the first repeats those columns
        rep_mm = sum(ws.col_mm(c) for c in range(repeat_cols[0], repeat_cols[1] + 1)) * fit_scale / 100
        rest = width_mm * fit_scale / 100 - printable_w_mm * 0.98
        across = 1 + max(0, math.ceil(rest / max(printable_w_mm * 0.98 - rep_mm, 1.0)))
    blocks = list(ws.keep_together)
    for r, c, chart, opt in ws.chart_boxes:
        r1, _ = ws.chart_extent(r, c, chart, opt)
        blocks.append((r, r1))
    preferred = sorted(set(breaks_between))

    def paginate(scale):
        # rows fill a page up to its printable height; never split a chart or a kept block
        printable_h_pt = (page_h_mm / 25.4 - 2 * MARGIN_TB_IN) * 72 / (scale / 100)
        repeat_pt = sum(ws.row_pt(r) for r in range(header_rows[0], header_rows[1] + 1)) if header_rows else 0
        breaks, top, used, r = [], 0, 0.0, 0
        while r <= last_r:
            h = ws.row_pt(r)
            limit = printable_h_pt - (repeat_pt if breaks else 0)
            if used + h > limit and r > top:
                brk = r
                for b0, b1 in blocks:              # move the break up to the start of a block it would cut
                    if b0 < brk <= b1 and b0 > top:
                        brk = min(brk, b0)
                cands = [p for p in preferred if top < p <= brk and p >= brk - (brk - top) // 3]
                if cands:
                    brk = max(cands)
                breaks.append(brk)
                top, used = brk, sum(ws.row_pt(x) for x in range(brk, r + 1))
                r += 1
                continue
            used += h
            r += 1
        return breaks

    # the scale that fits the width, or smaller where that saves a page: up to 15 % smaller, and further
    # down to LEGIBLE_SCALE (a sheet printed larger than that, e.g. a long narrow list, folds onto fewer pages)
    fixed = scale is not None
    scale, breaks = fit_scale, paginate(fit_scale)
    for s in (() if fixed else
              range(fit_scale - 1, max(MIN_PRINT_SCALE, min(int(fit_scale * 0.85), LEGIBLE_SCALE)) - 1, -1)):
        b = paginate(s)
        if len(b) < len(breaks):
            scale, breaks = s, b
    ws.set_print_scale(scale)
    if breaks:
        ws.set_h_pagebreaks(breaks)
    return {"scale": scale, "breaks": breaks, "pages": (len(breaks) + 1) * across}
