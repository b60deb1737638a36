"""Exceptions raised by evbook.

Every error a user can cause derives from :class:`EvbookError`; the CLI turns
it into one line on stderr and a non-zero exit code, never a traceback.
"""


class EvbookError(Exception):
    """Base class of all evbook errors meant for the user."""

    exit_code = 2


class InputError(EvbookError):
    """An input file (or an input cell of a workbook) is invalid.

    Parameters
    ----------
    where : str
        The YAML key path (``vehicle.mass``) or cell (``Inputs!C7``).
    message : str
        What is wrong, in words.
    line : int, optional
        1-based line in the input file, when known.
    source : str, optional
        File name, for the message.
    """

    def __init__(self, where, message, line=None, source=None):
        self.where = where
        self.message = message
        self.line = line
        self.source = source
        super().__init__(str(self))

    def __str__(self):
        loc = ""
        if self.source:
            loc = f"{self.source}"
            if self.line:
                loc += f":{self.line}"
            loc += ": "
        elif self.line:
            loc = f"line {self.line}: "
        text = f"{loc}{self.where}: {self.message}" if self.where else f"{loc}{self.message}"
        return text.replace("\r", "\\r").replace("\n", "\\n")   # always one line


class SimulationError(EvbookError):
    """The dynamic model's integrator failed."""

    exit_code = 1


class UnreadableWorkbook(EvbookError):
    """A file is not a readable evbook workbook (missing, not xlsx, corrupted, foreign)."""

    exit_code = 2


class InternalError(EvbookError):
    """evbook itself failed on a file it could read (a bug to report), as opposed to :class:`UnreadableWorkbook`."""

    exit_code = 2
