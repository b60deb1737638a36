"""Opening an .xlsx file with openpyxl, without openpyxl's warnings about how another application saved it;
telling a damaged file from a bug of evbook's.

Every command that reads a workbook (``check``, ``diff``, ``export``, ``build --from``, the guard of an
existing output) opens it here, so that what a user reads is evbook's own lines only. Silenced, by message and
only while openpyxl opens the file:

* ``Workbook contains no default style, apply openpyxl's default``: Gnumeric saves no default cell style;
  openpyxl then uses its own, which changes no value, formula or name that evbook reads.
"""

from __future__ import annotations

import warnings

__all__ = ["QUIET_WARNINGS", "load_workbook", "raised_by_parser"]

#: Messages (regular expressions, matched at the start) of the openpyxl warnings silenced while a file is opened.
QUIET_WARNINGS = (r"Workbook contains no default style",)


def load_workbook(source, **kwargs):
    """``openpyxl.load_workbook(source, **kwargs)`` with :data:`QUIET_WARNINGS` silenced during the call."""
    import openpyxl

    with warnings.catch_warnings():
        for message in QUIET_WARNINGS:
            warnings.filterwarnings("ignore", message=message, category=UserWarning)
        return openpyxl.load_workbook(source, **kwargs)


#: The modules that parse a workbook: an exception raised in one of them means a damaged or foreign file.
_PARSERS = ("openpyxl", "xml", "zipfile", "zlib", "et_xmlfile", "lxml", "defusedxml")


def raised_by_parser(exc: BaseException) -> bool:
    """True when the innermost frame of ``exc``'s traceback is a parser's (openpyxl, the XML or zip modules),
    which raise for a damaged file; False when it is evbook's own code (or anything else): a bug."""
    tb = exc.__traceback__
    if tb is None:
        return False
    while tb.tb_next is not None:
        tb = tb.tb_next
    module = tb.tb_frame.f_globals.get("__name__", "")
    return module.split(".")[0] in _PARSERS
