"""Several files at once (evbook.verify.processes): results in the order of the items, forked workers only where a
fork is safe, and an error of a worker reported as the same command reports it for one file."""

from __future__ import annotations

import os
import subprocess
import sys
import threading

import pytest

from evbook.errors import EvbookError, InputError
from evbook.verify import processes
from vehicles import TEMPLATE


def square_and_pid(x):
    return x * x, os.getpid()


def pids_within(x):
    """This worker's pid, and the pids that its own three items ran in."""
    return os.getpid(), {pid for _, pid in processes.in_processes(square_and_pid, range(3), workers=2)}


def fails_on_three(x):
    try:
        if x == 3:
            raise InputError("battery.mass", "must be > 0", line=7, source="v.yaml")
        return x
    except InputError as exc:
        return processes.Failed.of(exc)


#: the tests that fork whatever threads the test process has run on the worker of the other tests that fork it,
#: before the dask tests leave their client's threads there (tests/test_hostile.py)
FORKS = pytest.mark.xdist_group("process-state")


@FORKS
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="workers are forked on Linux only")
def test_results_come_in_the_order_of_the_items_from_forked_workers(monkeypatch):
    monkeypatch.setattr(processes.threading, "active_count", lambda: 1)   # whatever threads the suite has
    got = processes.in_processes(square_and_pid, range(7), workers=2)
    assert [v for v, _ in got] == [x * x for x in range(7)]
    assert os.getpid() not in {pid for _, pid in got}


@FORKS
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="workers are forked on Linux only")
def test_a_worker_runs_its_own_items_in_itself(monkeypatch):
    """Work already spread over the CPUs forks no more processes: a check of each of several workbooks builds in
    its own worker (five processes on two CPUs before: slower, and
    about 1.3 times the memory)."""
    monkeypatch.setattr(processes.threading, "active_count", lambda: 1)
    assert processes.may_fork()
    got = processes.in_processes(pids_within, range(2), workers=2)
    assert all(inner == {worker} for worker, inner in got)
    assert os.getpid() not in {worker for worker, _ in got}


def test_with_another_thread_alive_the_items_run_here_in_order():
    stop = threading.Event()
    t = threading.Thread(target=stop.wait)
    t.start()
    try:
        assert not processes.may_fork()
        got = processes.in_processes(square_and_pid, range(4), workers=2)
    finally:
        stop.set()
        t.join()
    assert got == [(x * x, os.getpid()) for x in range(4)]


def test_one_item_runs_here():
    assert processes.in_processes(square_and_pid, [5]) == [(25, os.getpid())]


@FORKS
def test_an_error_comes_back_with_its_words_and_exit_code(monkeypatch):
    monkeypatch.setattr(processes.threading, "active_count", lambda: 1)
    got = processes.in_processes(fails_on_three, [1, 3], workers=2)
    assert got[0] == 1 and isinstance(got[1], processes.Failed)
    original = InputError("battery.mass", "must be > 0", line=7, source="v.yaml")
    again = got[1].error()
    assert str(again) == str(original) and again.exit_code == original.exit_code


def _evbook(*args, cwd):
    return subprocess.run([sys.executable, "-m", "evbook", *args], capture_output=True, text=True, cwd=cwd)


@pytest.mark.slow
def test_review_of_a_bad_side_says_what_a_snapshot_of_it_says(tmp_path):
    """The two sides are computed at once; the bad one's error is the line and exit code a command on that
    file alone gives."""
    bad = tmp_path / "bad.yaml"
    bad.write_text(TEMPLATE.read_text().replace("  mass: 1000 lb", "  mass: -5 lb", 1))
    alone = _evbook("snapshot", str(bad), "-o", "-", cwd=tmp_path)
    assert alone.returncode == 2 and alone.stderr.startswith("evbook: error: ")
    for pair in ((bad, TEMPLATE), (TEMPLATE, bad)):
        done = _evbook("review", *map(str, pair), cwd=tmp_path)
        assert (done.returncode, done.stderr, done.stdout) == (2, alone.stderr, "")


@pytest.mark.slow
def test_check_of_several_books_reports_each_in_order_with_the_worst_exit_code(template_book, tmp_path):
    broken = tmp_path / "broken.xlsx"
    broken.write_bytes(b"not a zip")
    alone = [_evbook("check", str(p), cwd=tmp_path) for p in (template_book, broken)]
    done = _evbook("check", str(template_book), str(broken), str(template_book), cwd=tmp_path)
    assert done.returncode == 2 == alone[1].returncode and alone[0].returncode == 0
    assert done.stdout == alone[0].stdout * 2 and done.stderr == alone[1].stderr


#: Which build the stand-in below fails: "record" (the build of record) or "now" (the inputs as they stand).
FAILING = {}


def failing_build(inputs):
    """A stand-in for the check's build of cells (a forked worker inherits it) that raises, with a message of two
    lines, for the build :data:`FAILING` names."""
    from evbook.errors import EvbookError

    if ("(build record)" in str(inputs.source)) == (FAILING["which"] == "record"):
        raise EvbookError("the model cannot run these inputs\nsecond line")
    return FAILING["real"](inputs)


@FORKS
@pytest.mark.slow
@pytest.mark.parametrize("fork", [True, False])
@pytest.mark.parametrize("which", ["record", "now"])
def test_a_build_that_fails_in_check_is_one_finding_of_its_first_line(template_book, monkeypatch, fork, which):
    import openpyxl

    from evbook.verify import check

    cell = check.read_raw(openpyxl.load_workbook(template_book), template_book.name)[1]
    wb = openpyxl.load_workbook(template_book)
    address = dict(cell)[("battery", "mass")].split("!")[1]
    wb["Inputs"][address] = 1500
    wb.save(template_book)
    monkeypatch.setitem(FAILING, "which", which)
    monkeypatch.setitem(FAILING, "real", check._build_cells)
    monkeypatch.setattr(check, "_build_cells", failing_build)
    monkeypatch.setattr(processes, "may_fork", lambda: fork)
    report = check.check_workbook(template_book)
    model = [f for f in report.findings if f.kind == "model"]
    assert [(f.where, f.message) for f in model] == [("inputs", "the model cannot run these inputs")]
    assert not report.ok and report.stale is None
    assert not any(f.kind == "python" for f in report.findings)       # nothing compared with a failed build


def killed(x):
    os.kill(os.getpid(), 9)


@FORKS
def test_a_worker_killed_is_one_error_not_a_traceback(monkeypatch):
    monkeypatch.setattr(processes, "may_fork", lambda: True)
    with pytest.raises(EvbookError, match="worker process of evbook ended abruptly"):
        processes.in_processes(killed, [1, 2])
