"""What a formula cell shows, from the numbers of the model: words for NaN, PASS/FAIL for verdicts.

The physics returns numbers only (:func:`evbook.physics.steady.steady_state`:
NaN where a quantity does not exist, bool verdicts). A formula cell carries as
its cached value exactly what its Excel formula evaluates to, which for those
cases is text: the words of the equation table's formulas
(:func:`evbook.model.equations.missing_words`), ``"n/a"`` for a margin that
cannot be taken (the Requirements formulas ``IF(ISNUMBER(..),..,"n/a")``) and
``"PASS"``/``"FAIL"`` for a verdict (``IF(..>=0,"PASS","FAIL")``).
"""

from __future__ import annotations

import math

from ..model.equations import missing_words

#: What a formula over a quantity that does not exist shows (the Requirements sheet's margins, US units).
NOT_AVAILABLE = "n/a"


def status_text(ok: bool) -> str:
    """A requirement's verdict as the Status column shows it."""
    return "PASS" if ok else "FAIL"


def shown(name: str, results: dict):
    """The cached value of the formula cell of ``name``, given the numeric steady-state ``results``.

    A verdict (``status_*``) becomes ``"PASS"``/``"FAIL"``, a NaN the words of
    its formula (:func:`evbook.model.equations.missing_words`) or ``"n/a"``;
    other bools and numbers are shown as they are.
    """
    value = results[name]
    if name.startswith("status_"):
        return status_text(value)
    if isinstance(value, float) and math.isnan(value):
        words = missing_words(name, results)
        return words if words is not None else NOT_AVAILABLE
    return value


def shown_results(results: dict) -> dict:
    """{name: :func:`shown` value} of every steady-state result (what the sheets cache)."""
    return {name: shown(name, results) for name in results}
