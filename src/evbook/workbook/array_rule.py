"""The rule every formula evbook writes follows: its meaning does not depend on an application's array semantics.

Excel, LibreOffice and Gnumeric agree on a formula over ranges only in a few shapes. They disagree where a
function that expects one value is given a range or an array expression: Excel (since dynamic arrays) and
LibreOffice evaluate ``SUMPRODUCT(ABS(a-b))`` or ``SUMPRODUCT(MAX(x, y))`` over the whole arrays, Gnumeric
(1.12) and older Excel take one value by implicit intersection (older Excel does the same to ``IF`` nested in
SUMPRODUCT), and the results differ without any error. So a formula evbook writes may use a multi-cell range
(a literal ``A1:A9`` or a defined name of several cells) only

1. as an argument of SUMPRODUCT, in an expression of operators only (``+ - * / ^``, comparisons, unary minus,
   parentheses) over ranges, names and numbers: all three applications evaluate the operators element by
   element there; **no function call anywhere inside SUMPRODUCT's arguments** (write ``|x|`` as
   ``x*((x>0)-(x<0))``, the sum of ``|x|`` as ``SUMPRODUCT(x,(x>0)-(x<0))``: :func:`abs_sum`), or
2. as a whole argument, on its own, of a function that takes a range as such (:data:`RANGE_FUNCTIONS`:
   ``SUM``, ``MAX``, ``OR``, ``INDEX``, ``MATCH`` ...), or
3. anywhere in a one-cell **array formula** (``{=MAX(v*F(v))}``, written with
   :meth:`evbook.workbook.book.Book.array_formula`): Excel (every version), LibreOffice and Gnumeric evaluate an
   array formula over the whole arrays, and keep it an array formula when they save (``t="array"``; tested with
   LibreOffice 7.4 and Gnumeric 1.12.55). This is the form for a maximum over an array expression (a cycle's
   peak power): a helper column of one formula per step would be thousands of cells, and ``SUMPRODUCT(MAX(...))``
   is the implicit intersection of rule 1.

Comparisons of a range with a number inside SUMPRODUCT give booleans that the operators turn into 1 and 0 in
all three applications (a boolean on its own is never summed: ``SUM`` over booleans differs between them).

:func:`array_shape_problems` tells where a formula breaks the rule; ``tests/test_formula_shapes.py`` applies it
to every formula of the built templates and test vehicles.
"""

from __future__ import annotations

import re

__all__ = ["RANGE_FUNCTIONS", "abs_sum", "array_shape_problems", "multi_cell_names", "table_changed_formula"]

#: Functions that take a reference or array argument as it is, the same in Excel, LibreOffice and Gnumeric.
RANGE_FUNCTIONS = frozenset({
    "SUM", "SUMPRODUCT", "MAX", "MIN", "AVERAGE", "COUNT", "COUNTA", "COUNTBLANK", "COUNTIF", "SUMIF",
    "AVERAGEIF", "OR", "AND", "INDEX", "MATCH", "VLOOKUP", "HLOOKUP", "LOOKUP", "ROWS", "COLUMNS", "LARGE",
    "SMALL",
})

_AREA = re.compile(r"^(?:(?:'(?:[^']|'')+'|[A-Za-z0-9_.]+)!)?\$?[A-Za-z]{1,3}\$?\d+:\$?[A-Za-z]{1,3}\$?\d+$")


def multi_cell_names(defined: dict) -> set[str]:
    """The names (upper case) of ``{name: "'Sheet'!$A$1:$A$9"}`` that refer to more than one cell."""
    return {name.upper() for name, ref in defined.items() if ":" in str(ref)}


def _is_range(token_value: str, ranges: set[str]) -> bool:
    return bool(_AREA.match(token_value)) or token_value.upper() in ranges


def array_shape_problems(formula: str, ranges: set[str] = frozenset(), array: bool = False) -> list[str]:
    """Where ``formula`` depends on an application's array semantics (the module's rule), in words.

    Parameters
    ----------
    formula : str
        A formula as written, starting with ``=``.
    ranges : set of str
        The defined names (upper case) that refer to several cells (:func:`multi_cell_names`).
    array : bool, default False
        The formula is a one-cell array formula (rule 3: every shape is evaluated over the arrays).

    Returns
    -------
    list of str
        One line per breach; empty when the formula follows the rule.
    """
    from openpyxl.formula.tokenizer import Token, Tokenizer

    if array:
        return []
    toks = [t for t in Tokenizer(formula).items if t.type != Token.WSPACE]
    out = []
    stack: list[str] = []            # open groups: a function's name, or "(" for a parenthesis
    for i, t in enumerate(toks):
        if t.type == Token.FUNC and t.subtype == Token.OPEN:
            name = t.value[:-1].upper().removeprefix("_XLFN.")
            if "SUMPRODUCT" in stack:
                out.append(f"{name} inside SUMPRODUCT")
            stack.append(name)
        elif t.type == Token.PAREN and t.subtype == Token.OPEN:
            stack.append("(")
        elif t.subtype == Token.CLOSE and stack:
            stack.pop()
        elif t.type == Token.OPERAND and t.subtype == Token.RANGE and _is_range(t.value, ranges):
            funcs = [s for s in stack if s != "("]
            if funcs and funcs[-1] == "SUMPRODUCT":
                continue                              # operators over arrays inside SUMPRODUCT: element-wise
            prev = toks[i - 1] if i > 0 else None
            nxt = toks[i + 1] if i + 1 < len(toks) else None
            bare = (stack and stack[-1] != "(" and prev is not None
                    and ((prev.type == Token.FUNC and prev.subtype == Token.OPEN) or prev.type == Token.SEP)
                    and nxt is not None and (nxt.type == Token.SEP or nxt.subtype == Token.CLOSE))
            if bare and stack[-1] in RANGE_FUNCTIONS:
                continue
            where = f"in {funcs[-1]}" if funcs else "outside any function"
            out.append(f"range {t.value} {where} (implicit intersection where one value is expected)")
    return out


def abs_sum(x: str) -> str:
    """``SUMPRODUCT`` of |x| over an array expression ``x`` without a function inside SUMPRODUCT (the rule)."""
    return f"SUMPRODUCT({x},({x}>0)-({x}<0))"


def table_changed_formula(name: str, copy: str) -> str:
    """TRUE when the table ``name`` differs from its ``copy`` (a range of the same size) by more than 1e-12
    relative, summed: sum |name - copy| > 1e-12 sum |copy| (a staleness check of the motor table)."""
    return f"={abs_sum(f'{name}-{copy}')}>1E-12*{abs_sum(copy)}"
