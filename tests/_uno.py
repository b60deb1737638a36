"""Test helper: LibreOffice Calc driven over UNO (open, type, recalculate, save as .xlsx).

``uno_office`` (a session fixture in conftest.py) is one :class:`UnoOffice`:
one ``soffice`` process, started once by ``tests/uno_driver.py`` under the
system Python that has ``python3-uno``, reused for every file of the session.
Absent LibreOffice or its bridge, the tests skip (fail under ``CI=true``,
where ``.ci/run`` installs both).
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

from _lo import require_libreoffice

DRIVER = Path(__file__).with_name("uno_driver.py")

#: Python interpreters that may have LibreOffice's UNO bridge.
UNO_PYTHONS = ("/usr/bin/python3", "/usr/lib/libreoffice/program/python")


def find_uno_python() -> str | None:
    """A Python that can ``import uno`` (the system one with python3-uno), or None."""
    env = os.environ.get("EVBOOK_UNO_PYTHON")
    for exe in ([env] if env else []) + list(UNO_PYTHONS):
        if exe and shutil.which(exe):
            r = subprocess.run([exe, "-c", "import uno"], capture_output=True)
            if r.returncode == 0:
                return exe
    return None


class UnoOffice:
    """One headless LibreOffice, driven over UNO by ``uno_driver.py``."""

    def __init__(self, soffice: str, python: str):
        self.proc = subprocess.Popen([python, str(DRIVER), soffice], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True, start_new_session=True)
        first = self.proc.stdout.readline()
        if not first or not json.loads(first).get("ready"):
            err = self.proc.stderr.read()
            raise RuntimeError(f"uno_driver did not start: {first!r} {err[-2000:]}")

    def save_as(self, src, dst, typed=(), recalc=True) -> Path:
        """Open `src` in LibreOffice, type ``(sheet, cell, value)`` items, recalculate, save as .xlsx `dst`."""
        job = {"src": str(src), "dst": str(dst), "type": [list(t) for t in typed], "recalc": recalc}
        self.proc.stdin.write(json.dumps(job) + "\n")
        self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            raise RuntimeError(f"uno_driver died: {self.proc.stderr.read()[-2000:]}")
        answer = json.loads(line)
        if not answer.get("ok"):
            raise RuntimeError(f"LibreOffice could not save {src} as {dst}: {answer.get('error')}")
        return Path(dst)

    def close(self):
        """Quit the driver (kill it if it does not quit) and close the three pipes to it: left open, each would
        warn (ResourceWarning) whenever the collector frees it, in whatever test is running then."""
        try:
            if self.proc.poll() is None:
                try:
                    self.proc.stdin.write(json.dumps({"quit": True}) + "\n")
                    self.proc.stdin.flush()
                    self.proc.wait(timeout=30)
                except (OSError, subprocess.TimeoutExpired):
                    self.proc.kill()
                    self.proc.wait()
        finally:
            for stream in (self.proc.stdin, self.proc.stdout, self.proc.stderr):
                with contextlib.suppress(OSError):
                    stream.close()


def start_uno_office() -> UnoOffice:
    """Start LibreOffice for UNO, or skip (fail when CI=true) when it or python3-uno is missing."""
    soffice = require_libreoffice()
    python = find_uno_python()
    if python is None:
        msg = ("LibreOffice's Python bridge is missing (no Python that can import uno): "
               "apt-get install -y --no-install-recommends python3-uno")
        if os.environ.get("CI") == "true":
            pytest.fail(msg, pytrace=False)
        pytest.skip(msg)
    return UnoOffice(soffice, python)
