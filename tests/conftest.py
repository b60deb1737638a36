"""Shared fixtures: built workbooks of the test vehicles, built once per session, and one formulas model of the
F-150 workbook (compiling its 3,571 formulas, ~18 s, is the slowest step of the suite; ``FormulasModel.calculate``
leaves the model unchanged, tests/test_engines.py::test_formulas_input_override)."""

from __future__ import annotations

import gc
import shutil

import pytest

from evbook.cli import GC_THRESHOLDS
from vehicles import TEMPLATE, VEHICLES, variant, write_yaml


def pytest_configure(config):
    """The garbage collector's schedule of evbook's commands (evbook.cli.GC_THRESHOLDS) in every worker: a
    worker holds the session's workbooks and engines' models, which the default schedule scans again and
    again. evbook's optional cache off, whatever the environment running the suite sets (tests/test_cache.py
    turns it on where it tests it)."""
    import os

    gc.set_threshold(*GC_THRESHOLDS)
    os.environ.pop("EVBOOK_CACHE", None)


#: Session fixtures that are slow to make, each with its xdist group: with ``-n`` (``--dist loadgroup``,
#: pyproject.toml) every test that uses one runs on the same worker, so each is made once per run rather than
#: once per worker (compiling the F-150's formulas in the formulas engine takes ~18 s; LibreOffice's
#: recalculation of the test vehicles ~13 s, its PDFs of them ~10 s, its saves of the round trip ~17 s;
#: Gnumeric's saves ~8 s; the print reports of every template and the one-model matrix of powertrains ~7-10 s).
#: The names are unique in the suite (tests/test_shared_fixtures.py).
SHARED_SLOW_FIXTURES = {"f150_engine": "formulas-f150", "f150_model": "formulas-f150",
                        "libreoffice_books": "libreoffice-books", "rendered": "libreoffice-pdf",
                        "saved": "libreoffice-roundtrip", "gnumeric_saves": "gnumeric-saves",
                        "reports": "print-reports", "matrix": "one-model-matrix"}


#: Names that, called in a test's body or used as its fixtures, recompute a whole workbook with the formulas
#: engine (5-20 s each): such a test is marked ``formulas``.
FORMULAS_ENGINE_CALLS = {"recalculate_formulas", "FormulasModel"}
FORMULAS_FIXTURES = {"f150_engine", "f150_model", "formulas_model"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        used = [name for name in SHARED_SLOW_FIXTURES if name in getattr(item, "fixturenames", ())]
        if used:
            item.add_marker(pytest.mark.xdist_group(SHARED_SLOW_FIXTURES[used[0]]))
        code = getattr(getattr(item, "function", None), "__code__", None)
        if FORMULAS_FIXTURES & set(getattr(item, "fixturenames", ())) or (
                code is not None and FORMULAS_ENGINE_CALLS & set(code.co_names)):
            item.add_marker(pytest.mark.formulas)


def _shared_root(tmp_path_factory):
    """A folder all of this run's xdist workers share (the workers' base folders have one parent per run,
    ``PYTEST_XDIST_TESTRUNUID`` names the run); this process's own base folder without xdist."""
    import os

    run = os.environ.get("PYTEST_XDIST_TESTRUNUID")
    base = tmp_path_factory.getbasetemp()
    root = base.parent / f"shared-{run}" if run else base / "shared"
    root.mkdir(parents=True, exist_ok=True)
    return root


def _shared_books(tmp_path_factory, folder, sources):
    """Build each ``(key, yaml path or data)`` of ``sources`` once for the whole run, whichever worker comes
    first: the others wait on the book's lock and find it written. Workers walk the list from opposite ends so
    that two build different books at once. Read-only use: tests that edit a book copy it first."""
    import fcntl
    import os

    from evbook.workbook.build import build_workbook

    root = _shared_root(tmp_path_factory) / folder
    root.mkdir(exist_ok=True)
    worker = os.environ.get("PYTEST_XDIST_WORKER", "gw0")
    order = list(sources) if int(worker.removeprefix("gw") or 0) % 2 == 0 else list(reversed(sources))
    out = {}
    for key, source in order:
        y, x = root / f"{key}.yaml", root / f"{key}.xlsx"
        with open(root / f"{key}.lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            if not x.exists():
                if isinstance(source, dict):
                    write_yaml(y, source)
                else:
                    y = source
                partial = root / f"{key}.partial.xlsx"
                build_workbook(y, partial)
                os.replace(partial, x)
            elif not isinstance(source, dict):
                y = source
        out[key] = (y, x)
    return {key: out[key] for key, _ in sources}


@pytest.fixture(scope="session")
def built_books(tmp_path_factory):
    """Every vehicle of VEHICLES built once per run: {key: (yaml path, xlsx path)}."""
    return _shared_books(tmp_path_factory, "books", [(k, variant(**c)) for k, c in VEHICLES.items()])


@pytest.fixture(scope="session")
def f150_engine(built_books):
    """The formulas engine's model of the F-150 workbook of :func:`built_books` (shared: read-only use)."""
    from evbook.verify.engines import FormulasModel

    return FormulasModel(built_books["f150"][1])


@pytest.fixture(scope="session")
def libreoffice_books(built_books):
    """{xlsx path: LibreOffice's recalculation of it} of every workbook of :func:`built_books`, in one soffice
    call for the run (skips without LibreOffice, fails under CI=true)."""
    from _lo import require_libreoffice

    from evbook.verify.engines import recalculate_libreoffice

    require_libreoffice()
    return recalculate_libreoffice([x for _, x in built_books.values()])


@pytest.fixture(scope="session")
def _template_book(tmp_path_factory):
    return _shared_books(tmp_path_factory, "templates", [("f150", TEMPLATE)])["f150"][1]


@pytest.fixture
def template_book(_template_book, tmp_path):
    """A fresh copy of ``templates/f150.yaml`` built into ``tmp_path/f150.xlsx`` (the build runs once per session)."""
    out = tmp_path / "f150.xlsx"
    shutil.copyfile(_template_book, out)
    return out


@pytest.fixture(scope="session")
def template_books(tmp_path_factory):
    """Every template (templates/*.yaml) built once per run: {stem: xlsx path}."""
    from vehicles import ROOT

    books = _shared_books(tmp_path_factory, "templates",
                          [(y.stem, y) for y in sorted((ROOT / "templates").glob("*.yaml"))])
    return {key: x for key, (_, x) in books.items()}
