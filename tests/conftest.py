"""Shared fixtures: built workbooks of the test vehicles, built once per session, and one formulas model of the
F-150 workbook (compiling ~1,000 formulas is the slowest step of the suite; ``FormulasModel.calculate`` leaves
the model unchanged, tests/test_engines.py::test_formulas_input_override)."""

from __future__ import annotations

import shutil

import pytest

from vehicles import TEMPLATE, VEHICLES, variant, write_yaml


#: Session fixtures that are slow to make (compiling the F-150's ~1,400 formulas in the formulas engine takes
#: ~15 s): with ``-n`` (``--dist loadgroup``, pyproject.toml) every test that uses one runs on the same
#: worker, so each is made once per run rather than once per worker.
SHARED_SLOW_FIXTURES = ("f150_engine", "f150_model")


#: Names that, called in a test's body or used as its fixtures, recompute a whole workbook with the formulas
#: engine (5-20 s each): such a test is marked ``formulas``.
FORMULAS_ENGINE_CALLS = {"recalculate_formulas", "FormulasModel"}
FORMULAS_FIXTURES = {"f150_engine", "f150_model", "formulas_model"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        used = [name for name in SHARED_SLOW_FIXTURES if name in getattr(item, "fixturenames", ())]
        if used:
            item.add_marker(pytest.mark.xdist_group("formulas-f150"))
        code = getattr(getattr(item, "function", None), "__code__", None)
        if FORMULAS_FIXTURES & set(getattr(item, "fixturenames", ())) or (
                code is not None and FORMULAS_ENGINE_CALLS & set(code.co_names)):
            item.add_marker(pytest.mark.formulas)


@pytest.fixture(scope="session")
def built_books(tmp_path_factory):
    """Every vehicle of VEHICLES built once: {key: (yaml path, xlsx path)}."""
    from evbook.workbook.build import build_workbook

    root = tmp_path_factory.mktemp("books")
    out = {}
    for key, changes in VEHICLES.items():
        y = write_yaml(root / f"{key}.yaml", variant(**changes))
        x = root / f"{key}.xlsx"
        build_workbook(y, x)
        out[key] = (y, x)
    return out


@pytest.fixture(scope="session")
def f150_engine(built_books):
    """The formulas engine's model of the F-150 workbook of :func:`built_books` (shared: read-only use)."""
    from evbook.verify.engines import FormulasModel

    return FormulasModel(built_books["f150"][1])


@pytest.fixture(scope="session")
def _template_book(tmp_path_factory):
    from evbook.workbook.build import build_workbook

    out = tmp_path_factory.mktemp("template") / "f150.xlsx"
    build_workbook(TEMPLATE, out)
    return out


@pytest.fixture
def template_book(_template_book, tmp_path):
    """A fresh copy of ``templates/f150.yaml`` built into ``tmp_path/f150.xlsx`` (the build runs once per session)."""
    out = tmp_path / "f150.xlsx"
    shutil.copyfile(_template_book, out)
    return out


@pytest.fixture(scope="session")
def template_books(tmp_path_factory):
    """Every template (templates/*.yaml) built once: {stem: xlsx path}."""
    from evbook.workbook.build import build_workbook
    from vehicles import ROOT

    root = tmp_path_factory.mktemp("templates")
    out = {}
    for y in sorted((ROOT / "templates").glob("*.yaml")):
        x = root / f"{y.stem}.xlsx"
        build_workbook(y, x)
        out[y.stem] = x
    return out
