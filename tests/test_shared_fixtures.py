"""The shared slow fixtures of tests/conftest.py: each name defined once in the suite, so that the xdist group a
test joins for a fixture (one worker makes it once per run) is the fixture's and no other's."""

from __future__ import annotations

import re

from conftest import SHARED_SLOW_FIXTURES
from vehicles import ROOT


def test_each_shared_fixture_is_defined_once_and_is_grouped():
    defined: dict = {}
    for path in sorted((ROOT / "tests").glob("*.py")):
        for name in re.findall(r"^def (\w+)\(", path.read_text(encoding="utf-8"), flags=re.M):
            if name in SHARED_SLOW_FIXTURES:
                defined.setdefault(name, []).append(path.name)
    assert set(defined) == set(SHARED_SLOW_FIXTURES), set(SHARED_SLOW_FIXTURES) - set(defined)
    assert {name: files for name, files in defined.items() if len(files) > 1} == {}

