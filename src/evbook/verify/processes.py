"""Work at once: the one way evbook spreads work over the CPUs (``review``'s two sides, each side of
``review-repo``, ``check BOOKS...``, ``snapshot SOURCES...``, and within one ``check`` its builds while it
evaluates the file's formulas).

:func:`in_processes` runs a function over the items in forked worker processes, each result back in the order
of the items; :func:`in_background` starts them and lets this process go on until it asks for the results. Forked, so that a worker starts with evbook already imported (a fresh interpreter would import it
again, about 0.5 s); only where a fork is safe: on Linux, in a process with no other Python thread (a thread
holding a lock at the fork would leave the lock held in the child, e.g. a dask client's or a caller's). Anywhere
else, or for one item, the items run in order in this process, with a full garbage collection between two (a
workbook read with openpyxl is one reference cycle; see :data:`evbook.cli.GC_THRESHOLDS`).

A worker's function returns what went wrong as data, never raises an :class:`~evbook.errors.EvbookError`: an
error's own class may not survive the trip back (its arguments are not those of its ``__init__``). What it
carried comes back as :class:`Failed`, and :meth:`Failed.error` raises it again as one line with the same exit
code.

Measured, whole process, median of 6 alternating with the code that ran the items in order (the dependencies'
import 0.48 s; the outputs byte-identical): ``review`` of the F-150 and a heavier F-150 1.48 s -> 1.19 s;
``check`` of five templates' workbooks 3.31 s -> 2.26 s; ``snapshot --check`` of five templates 3.34 s -> 2.34 s;
``check`` of the F-150 with a typed battery mass (two builds beside the formulas' evaluation) 1.55 s -> 1.33 s,
of the unedited F-150 1.13 s -> 1.09 s. (The two CPUs of this machine give 1.3-1.5 times one, not two.) A worker
forks none of its own: ``check`` of 20 workbooks (five templates' four times), median of 3 alternating with
workers that forked their builds again (five processes on two CPUs), the dependencies' import about 1.0 s:
18.3 s -> 14.5 s, the peak memory (proportional set size of all its processes) 305 MB -> 212-255 MB.
"""

from __future__ import annotations

import gc
import multiprocessing
import os
import sys
import threading
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Callable, Iterable, TypeVar

from ..errors import EvbookError

__all__ = ["Failed", "in_background", "in_processes", "may_fork"]

T = TypeVar("T")

#: Worker processes at most (and at most the CPUs).
MAX_WORKERS = 4

#: True in a worker process: its work is already one of those spread over the CPUs, so it forks no workers of
#: its own (a ``check`` of each of several workbooks builds in its worker, not in two more processes).
_IN_WORKER = False


@dataclass(frozen=True)
class Failed:
    """What an :class:`~evbook.errors.EvbookError` of a worker said, and its exit code."""

    message: str
    exit_code: int = 2

    @classmethod
    def of(cls, exc: EvbookError) -> Failed:
        return cls(str(exc), getattr(exc, "exit_code", 2))

    def line(self) -> str:
        """The message on one line."""
        return " ".join(self.message.split())

    def error(self) -> EvbookError:
        """The error again, with its message and exit code, to raise."""
        exc = EvbookError(self.message)
        exc.exit_code = self.exit_code
        return exc


def may_fork() -> bool:
    """Whether this process may fork its workers: Linux, no Python thread but this one, and not itself a worker."""
    return sys.platform.startswith("linux") and threading.active_count() == 1 and not _IN_WORKER


def in_processes(fn: Callable[..., T], items: Iterable, workers: int | None = None) -> list[T]:
    """``[fn(item) for item in items]``, in up to ``workers`` forked processes (default: the CPUs, at most
    :data:`MAX_WORKERS`) when there are two items or more and :func:`may_fork`; in this process otherwise.
    ``fn`` is a module's function (a worker finds it by name)."""
    items = list(items)
    return in_background(fn, items, workers)() if len(items) > 1 else [fn(item) for item in items]


def in_background(fn: Callable[..., T], items: Iterable, workers: int | None = None,
                  fork: bool = True) -> Callable[[], list[T]]:
    """Start ``[fn(item) for item in items]`` in up to ``workers`` forked processes (default: one an item, at
    most the CPUs and :data:`MAX_WORKERS`) where :func:`may_fork`, and give the function that waits for the
    results, in the order of the items; this process goes on meanwhile. Where a fork is unsafe, or with
    ``fork=False`` (work that is quicker here than a worker's start), that function computes them here, in
    order."""
    items = list(items)
    n = min(workers or len(items), MAX_WORKERS, os.cpu_count() or 1, len(items))
    if n < 1 or not fork or not may_fork():
        def here():
            out = []
            for i, item in enumerate(items):
                if i:
                    gc.collect()
                out.append(fn(item))
            return out
        return here
    pool = ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("fork"), initializer=_worker)
    futures = [pool.submit(_collected, fn, item) for item in items]

    def results():
        try:
            return [f.result() for f in futures]
        except BrokenProcessPool:        # a worker killed (out of memory, a signal): one line, not a traceback
            raise EvbookError("a worker process of evbook ended abruptly (killed, or out of memory)") from None
        finally:
            pool.shutdown()
    return results


def _worker():
    """A worker's start: it runs its items in order, in itself."""
    global _IN_WORKER
    _IN_WORKER = True


def _collected(fn, item):
    """``fn(item)`` in a worker, its garbage collected before the worker's next item."""
    try:
        return fn(item)
    finally:
        gc.collect()
