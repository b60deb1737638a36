"""The ``formulas`` engine (pure Python, always installed): :class:`FormulasModel` loads a workbook once and
recalculates it with several sets of inputs; :func:`recalculate_formulas` once.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .cells import Cell, formula_cells_of, load_read_only, plain

__all__ = ["FormulasModel", "UnsupportedWorkbook", "recalculate_formulas"]

#: Name under which :class:`FormulasModel` copies a workbook before loading it,
#: so that the ``formulas`` package's cell keys do not depend on the caller's
#: file name (it fails on names with brackets, for one).
_FORMULAS_BOOK = "workbook.xlsx"



class UnsupportedWorkbook(ValueError):
    """The workbook uses something the ``formulas`` engine cannot evaluate."""


class FormulasModel:
    """A workbook loaded into the ``formulas`` engine, ready to recalculate.

    Loading is the slow part (about 5 ms a formula: 18 s for the F-150's 3,571), so
    keep one model to evaluate several sets of inputs, or load only the ``outputs`` you read.

    Parameters
    ----------
    path : str or os.PathLike
        An .xlsx file. It is copied to a private file before loading, so its
        name and folder do not matter. External links are not followed.
    circular : bool, default False
        Allow circular references (iterative solution by ``formulas``).
    outputs : iterable of (sheet, "A1"), optional
        Load only these formula cells and what they refer to, recursively (the ``formulas`` package's own
        on-demand load, :meth:`formulas.ExcelModel.complete`): :meth:`calculate` then returns those cells and
        the formula cells they depend on. Compiling a formula is the slow part (about 5 ms each), so a test
        that reads a few results compiles their precedents only. Default: every formula cell.

    Raises
    ------
    UnsupportedWorkbook
        A sheet name contains an apostrophe (``formulas`` 1.3.4 resolves every
        reference to such a sheet to ``#REF!``), or a formula cannot be parsed
        (for one, ``1E6``: ``formulas`` needs ``1E+6``).
    """

    def __init__(self, path, circular=False, outputs=None):
        os.environ.setdefault("TQDM_DISABLE", "1")   # formulas draws a tqdm progress bar on stderr
        import logging

        import formulas

        # formulas logs a multi-line warning per formula it cannot load; the
        # affected cells come back as errors and are reported one line each.
        logging.getLogger("formulas").setLevel(logging.ERROR)
        from formulas.errors import FormulaError

        self.path = Path(path)
        wb = load_read_only(self.path, data_only=False)
        try:
            self.sheets = list(wb.sheetnames)
            self.formula_cells = formula_cells_of(wb)
        finally:
            wb.close()
        bad = [s for s in self.sheets if "'" in s]
        if bad:
            raise UnsupportedWorkbook(
                f"{self.path}: the formulas engine cannot evaluate references to "
                f"sheets whose name contains an apostrophe: {bad}"
            )
        self._sheet_of = {s.upper(): s for s in self.sheets}
        wanted = list(self.formula_cells) if outputs is None else _cells(outputs)
        unknown = [f"{s}!{a}" for s, a in wanted if (s, a) not in self.formula_cells]
        if unknown:
            raise KeyError(f"outputs {', '.join(unknown[:5])}: no formula cell of {self.path}")
        with tempfile.TemporaryDirectory(prefix="evbook-formulas-") as tmp:
            copy = Path(tmp) / _FORMULAS_BOOK
            shutil.copyfile(self.path, copy)
            try:
                # the formula cells and, recursively, the cells they refer to: the cells no formula reads (the
                # Python results, the labels) are never compiled, as in formulas' own load of missing cells
                xl = formulas.ExcelModel()
                xl.add_book(str(copy))
                _complete(xl, {self.key(s, a) for s, a in wanted})
                self._xl = xl.finish(complete=False, circular=circular)
            except FormulaError as exc:
                raise UnsupportedWorkbook(self._explain(exc)) from exc
        self._nodes = {
            k for k in self._xl.dsp.data_nodes if isinstance(k, str)
        }
        #: the formula cells this model computes (every one, unless ``outputs`` chose some)
        self.computed = list(self.formula_cells) if outputs is None else \
            [c for c in self.formula_cells if self.key(*c) in self._nodes]

    def _explain(self, exc) -> str:
        text = exc.args[1] if len(exc.args) > 1 else str(exc)
        where = [f"{s}!{a}" for (s, a), f in self.formula_cells.items() if f == text]
        at = f" at {', '.join(where[:5])}" if where else ""
        return f"{self.path}: the formulas engine cannot parse {text!r}{at}"

    def key(self, sheet: str, addr: str) -> str:
        """The ``formulas`` package's name of a cell.

        Parameters
        ----------
        sheet : str
            Sheet name as in the workbook (any case).
        addr : str
            Cell address, ``"C7"`` or ``"$C$7"``.

        Returns
        -------
        str
            E.g. ``"'[workbook.xlsx]INPUTS'!C7"`` (sheet upper-cased, the book
            named after the private copy).
        """
        return f"'[{_FORMULAS_BOOK}]{sheet.upper()}'!{addr.replace('$', '').upper()}"

    def calculate(self, inputs: Mapping[Cell, Any] | None = None, outputs=None) -> dict[Cell, Any]:
        """Evaluate every formula (of :attr:`computed`).

        Parameters
        ----------
        inputs : mapping, optional
            ``{(sheet, "C7"): value}`` replacing the values of those cells.
            A formula cell can be overridden too (its formula is then skipped).
        outputs : iterable of (sheet, "A1"), optional
            Stop once these formula cells are computed (the result holds them and whatever else was computed on
            the way): a third of the time of a whole F-150 workbook for a few steady-state results.

        Returns
        -------
        dict
            ``{(sheet, "A1"): value}`` for the formula cells, in the workbook's
            order, with plain values (see the module docstring). A formula cell
            the engine did not compute is absent.

        Raises
        ------
        KeyError
            An input cell is on no sheet of the workbook, or no formula refers
            to it (overriding it would change nothing).
        """
        given = {}
        for (sheet, addr), value in (inputs or {}).items():
            if sheet.upper() not in self._sheet_of:
                raise KeyError(f"input {sheet}!{addr}: no sheet {sheet!r} in {self.path}")
            k = self.key(sheet, addr)
            if k not in self._nodes:
                raise KeyError(
                    f"input {sheet}!{addr}: no formula of {self.path}"
                    f"{'' if len(self.computed) == len(self.formula_cells) else ' that this model computes'}"
                    " depends on that cell"
                )
            given[k] = value
        wanted = None
        if outputs is not None:
            cells = _cells(outputs)
            missing = [f"{s}!{a}" for s, a in cells if self.key(s, a) not in self._nodes]
            if missing:
                raise KeyError(f"outputs {', '.join(missing[:5])}: not a cell this model computes")
            wanted = [self.key(s, a) for s, a in cells]
        sol = self._xl.calculate(inputs=given or None, outputs=wanted)
        return self._collect(sol)

    def _collect(self, sol) -> dict[Cell, Any]:
        import numpy as np
        from openpyxl.utils.cell import column_index_from_string, coordinate_from_string

        single: dict[Cell, Any] = {}
        blocks = []
        for value in sol.values():
            rngs = getattr(value, "ranges", None)
            if not rngs or len(rngs) != 1:
                continue
            r = rngs[0]
            if r.get("filename") != _FORMULAS_BOOK or r.get("sheet") not in self._sheet_of:
                continue
            sheet = self._sheet_of[r["sheet"]]
            try:
                r1, r2, c1, c2 = int(r["r1"]), int(r["r2"]), int(r["n1"]), int(r["n2"])
            except (KeyError, TypeError, ValueError):
                continue
            arr = np.asarray(value.value, dtype=object)
            if arr.ndim != 2:
                arr = arr.reshape(1, -1) if arr.ndim < 2 else arr
            if r1 == r2 and c1 == c2:
                single[(sheet, r["ref"].replace("$", ""))] = arr[0, 0] if arr.size else None
            else:
                blocks.append((sheet, r1, r2, c1, c2, arr))
        out = {}
        for cell in self.computed:
            if cell in single:
                out[cell] = plain(single[cell])
                continue
            sheet, addr = cell
            col, row = coordinate_from_string(addr)
            col = column_index_from_string(col)
            for s, r1, r2, c1, c2, arr in blocks:
                if s == sheet and r1 <= row <= r2 and c1 <= col <= c2:
                    i, j = row - r1, col - c1
                    if i < arr.shape[0] and j < arr.shape[1]:
                        out[cell] = plain(arr[i, j])
                        break
        return out


def _cells(cells) -> list:
    """``(sheet, "A1")`` pairs with the address as the model keys it (upper case, no ``$``)."""
    return [(s, a.replace("$", "").upper()) for s, a in cells]


def _complete(xl, stack: set) -> None:
    """Load the cells ``stack`` names into the ``formulas`` model ``xl`` and, recursively, every cell they refer
    to, also through a defined name: ``ExcelModel.complete`` counts the names as loaded (they are, as
    references) and so does not load the cells they cover; here those cells are loaded in further rounds."""
    loaded: set = set()
    while stack:
        xl.complete(sorted(stack))
        loaded |= stack
        used = {i for c in list(xl.cells.values()) for i in (c.inputs or ()) if i in xl.references}
        stack = {i for r in used for i in (xl.cells[r].inputs or ())} - loaded - set(xl.cells)


def recalculate_formulas(path, inputs=None, circular=False) -> dict[Cell, Any]:
    """Recalculate every formula of a workbook with the ``formulas`` package.

    Parameters
    ----------
    path : str or os.PathLike
        An .xlsx file (any name, any folder).
    inputs : mapping, optional
        ``{(sheet, "C7"): value}`` overriding cells before the calculation,
        e.g. ``{("Inputs", "C7"): 40.0}``.
    circular : bool, default False
        Allow circular references.

    Returns
    -------
    dict
        ``{(sheet, "A1"): value}`` for the formula cells only (input cells are
        left out), sheet names as in the workbook, addresses without ``$``.
        Values are ``float``, ``str``, ``bool``, ``None`` or
        :class:`~evbook.verify.compare.EngineError`.

    See Also
    --------
    FormulasModel : load once, calculate several times.
    """
    return FormulasModel(path, circular=circular).calculate(inputs)
