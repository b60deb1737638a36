"""Run the evbook command line in a forked child of the (warmed-up) test process.

    proc = start(["build", "car.yaml", "-o", "book.xlsx"], slow=0.05)
    for line in proc.stderr: ...          # "stage <name>" lines of the slowed write
    proc.kill(); proc.wait(30)
    done = run(["build", "car.yaml", "-o", "book.xlsx", "--force"])   # .returncode, .stdout, .stderr

The child is a real, separate process (its own pid, killed by a real
SIGKILL), and runs the command line exactly as the ``evbook`` script does
(``main.main(args=..., prog_name="evbook")``, SystemExit -> exit code, then
``os._exit``), as tests/hostile/runner.py does for the hostile corpus. What
it saves is the fresh interpreter: importing numpy, scipy, pint, openpyxl
and xlsxwriter costs about a second of CPU per process, more than a steady
build. ``slow`` sets the same test-only write hook as tests/slow_build.py
(:data:`evbook.io.safefile.HOOK`: ``stage <name>`` on stderr, then a pause),
in the child only.

Forking a process that has imported numpy is safe here: the bundled OpenBLAS
(pthreads build) shuts its thread pool down in a ``pthread_atfork`` handler
before the fork and the child starts a new pool when it needs one (checked:
the parent's 3 threads are 1 at the fork; the child's BLAS calls work). The
child must not inherit other Python threads (one holding a lock would
deadlock it): :func:`start` refuses to fork while any runs. (A pytest-xdist
worker has one more OS thread, execnet's, reading the worker's channel; the
child never touches the channel and leaves with ``os._exit``.)
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
import traceback
from dataclasses import dataclass

import slow_build


@dataclass
class Completed:
    args: list
    returncode: int
    stdout: str
    stderr: str


class Forked:
    """A forked child running the evbook command line; ``stdout``/``stderr`` are text streams (or None)."""

    def __init__(self, args, pid, stdout, stderr):
        self.args, self.pid, self.stdout, self.stderr = args, pid, stdout, stderr
        self.returncode = None

    def poll(self):
        if self.returncode is None:
            pid, status = os.waitpid(self.pid, os.WNOHANG)
            if pid:
                self.returncode = os.waitstatus_to_exitcode(status)     # -9 for SIGKILL, as subprocess
        return self.returncode

    def wait(self, timeout=None):
        deadline = None if timeout is None else time.monotonic() + timeout
        while self.poll() is None:
            if deadline is not None and time.monotonic() > deadline:
                self.kill()
                self.poll()
                raise TimeoutError(f"evbook {' '.join(self.args)}: still running after {timeout} s (killed)")
            time.sleep(0.005)
        return self.returncode

    def kill(self):
        """SIGKILL, as ``subprocess.Popen.kill``."""
        if self.returncode is None:
            os.kill(self.pid, signal.SIGKILL)

    def communicate(self, timeout=None):
        """Read stdout and stderr to their ends, wait; return ``(stdout, stderr)`` (None for a stream not piped).

        Reads through the text streams (what a caller has not read of them yet), stdout in a thread so
        that neither pipe can fill while the other is read. A child still running after ``timeout``
        seconds is killed and TimeoutError raised.
        """
        got = {}

        def drain(key, stream):
            got[key] = stream.read()

        killed = threading.Event()

        def overdue():
            killed.set()
            self.kill()

        watchdog = threading.Timer(timeout, overdue) if timeout is not None else None
        if watchdog is not None:
            watchdog.start()
        reader = None
        try:
            if self.stdout is not None:
                reader = threading.Thread(target=drain, args=("stdout", self.stdout), name="forkrun-stdout")
                reader.start()
            if self.stderr is not None:
                drain("stderr", self.stderr)
            if reader is not None:
                reader.join()
            self.wait()
        finally:
            if watchdog is not None:
                watchdog.cancel()
                watchdog.join()
            for stream in (self.stdout, self.stderr):
                if stream is not None:
                    stream.close()
        if killed.is_set():
            raise TimeoutError(f"evbook {' '.join(self.args)}: still running after {timeout} s (killed)")
        return got.get("stdout"), got.get("stderr")


def exec_cli(args):
    """In a forked child: run ``evbook <args>`` as the ``evbook`` script does and end the process with its
    exit code (an uncaught exception: its traceback and exit code 1, as the interpreter would). Never returns."""
    from evbook.cli import main

    sys.argv = ["evbook", *args]
    code = 0
    try:
        main.main(args=list(args), prog_name="evbook")
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    except BaseException:       # what the interpreter would do with an uncaught exception
        traceback.print_exc()
        code = 1
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def _stop_tqdm_monitor():
    """Stop the monitor thread tqdm starts for the formulas engine's progress bar (an earlier test in this
    worker may have run that engine), and keep it from starting again: then no other thread runs at the fork."""
    tqdm = sys.modules.get("tqdm")
    if tqdm is None:
        return
    tqdm.tqdm.monitor_interval = 0
    monitor = getattr(tqdm.tqdm, "monitor", None)
    if monitor is not None:
        monitor.exit()
        monitor.join(5)
        tqdm.tqdm.monitor = None


def start(args, *, slow=None, stdout=True, stderr=True) -> Forked:
    """Fork a child that runs ``evbook <args>``; ``stdout``/``stderr``: pipe them (True) or send to /dev/null.

    ``slow``: seconds to pause at each stage of the output write (the hook of tests/slow_build.py).
    """
    args = [str(a) for a in args]
    _stop_tqdm_monitor()
    others = [t.name for t in threading.enumerate() if t is not threading.current_thread()]
    if others:
        raise RuntimeError(f"not forking with other threads running: {others}")
    pipes = {k: os.pipe() if want else None for k, want in (("stdout", stdout), ("stderr", stderr))}
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:
        _child(args, slow, pipes)           # never returns
    streams = {}
    for key, pipe in pipes.items():
        if pipe is None:
            streams[key] = None
            continue
        read_end, write_end = pipe
        os.close(write_end)
        streams[key] = open(read_end, "r", encoding="utf-8", errors="replace")
    return Forked(args, pid, streams["stdout"], streams["stderr"])


def run(args, *, timeout=120) -> Completed:
    """Run ``evbook <args>`` in a forked child to its end (as ``subprocess.run(..., capture_output=True)``)."""
    proc = start(args)
    out, err = proc.communicate(timeout)
    return Completed(proc.args, proc.returncode, out, err)


def _child(args, slow, pipes):
    try:
        devnull = os.open(os.devnull, os.O_RDWR)
        os.dup2(devnull, 0)
        for fd, key in ((1, "stdout"), (2, "stderr")):
            pipe = pipes[key]
            if pipe is None:
                os.dup2(devnull, fd)
            else:
                os.close(pipe[0])
                os.dup2(pipe[1], fd)
                os.close(pipe[1])
        sys.stdin = open(0, "r", closefd=False)
        sys.stdout = open(1, "w", encoding="utf-8", errors="backslashreplace", closefd=False)
        sys.stderr = open(2, "w", encoding="utf-8", errors="backslashreplace", closefd=False)
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        from evbook.io import safefile

        safefile.HOOK = slow_build.slow_hook(slow) if slow is not None else None
        exec_cli(args)
    except BaseException:
        try:
            traceback.print_exc()
            sys.stderr.flush()
        finally:
            os._exit(120)
