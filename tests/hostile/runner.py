"""Run the hostile corpus: each case in its own process, under a time and memory limit.

    python tests/hostile/runner.py [--jobs 2] [--only NAME ...] [--json out.json] [--workdir DIR]

This process imports evbook once, then forks one child per case (at most
``--jobs`` at a time). The child sets ``RLIMIT_AS`` (its address space may
grow by at most :data:`MEMORY_BUDGET` beyond this process's),
``RLIMIT_CPU`` and ``RLIMIT_FSIZE``, redirects stdout and stderr to files,
changes into the case folder, optionally injects an OS fault
(:data:`FAULTS`), and runs the evbook command line exactly as the
``evbook`` script does; the parent kills it at the case's timeout. Forking
from a warmed-up process keeps 260 cases within a minute on two cores,
where 260 fresh interpreters (each importing numpy, scipy, pint, openpyxl)
would take five.

For each case the parent records the exit code, wall time, peak RSS
(``wait4``), stderr, and the problems: wrong exit code, not exactly one
stderr line, a traceback, a file present before that changed or vanished, a
new file left behind. Prints a table by group and exits 1 if any case failed.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")      # forking after BLAS threads start would be unsafe
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import argparse  # noqa: E402
import errno  # noqa: E402
import hashlib  # noqa: E402
import json  # noqa: E402
import re  # noqa: E402
import resource  # noqa: E402
import shutil  # noqa: E402
import signal  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
import traceback  # noqa: E402
from pathlib import Path  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(1, str(Path(__file__).resolve().parents[1]))        # tests/: the forked child's CLI run
import _forkrun  # noqa: E402
import corpus  # noqa: E402

MEMORY_BUDGET = 1 << 30          # address space a case may add: 1 GiB
FILE_SIZE_LIMIT = 256 << 20      # RLIMIT_FSIZE: no case may write a file above 256 MiB


# ---------------------------------------------------------------------------
# faults injected into the child (a hostile disk)
# ---------------------------------------------------------------------------
def _raise(code):
    raise OSError(code, os.strerror(code))


def _install_fault(name: str):
    """Patch ``os`` so that the named operation fails as a bad disk would (only for files of the case)."""
    real_write, real_open, real_replace, real_link, real_fsync = os.write, os.open, os.replace, os.link, os.fsync
    state = {"writes": 0}

    def write(fd, data):
        if fd > 2 and name in ("enospc_write", "edquot_write"):
            state["writes"] += 1
            if state["writes"] > 1:
                _raise(errno.ENOSPC if name == "enospc_write" else errno.EDQUOT)
        return real_write(fd, data)

    def open_(path, flags, *a, **k):
        creating = flags & os.O_CREAT
        if creating and name in ("erofs_create", "eacces_create", "emfile_open") and ".lock" not in str(path):
            _raise({"erofs_create": errno.EROFS, "eacces_create": errno.EACCES, "emfile_open": errno.EMFILE}[name])
        return real_open(path, flags, *a, **k)

    def replace(a, b, *r, **k):
        if name in ("eperm_replace", "exdev_replace"):
            _raise(errno.EPERM if name == "eperm_replace" else errno.EXDEV)
        return real_replace(a, b, *r, **k)

    def link(a, b, *r, **k):
        if name in ("enospc_link", "erofs_link"):
            _raise(errno.ENOSPC if name == "enospc_link" else errno.EROFS)
        return real_link(a, b, *r, **k)

    def fsync(fd):
        if name == "eio_fsync":
            _raise(errno.EIO)
        return real_fsync(fd)

    os.write, os.open, os.replace, os.link, os.fsync = write, open_, replace, link, fsync
    # Path.write_bytes / open() go through io, not os.open: patch builtins.open for writes too
    import builtins
    import io

    real_builtin_open = builtins.open

    def bopen(file, mode="r", *a, **k):
        if any(c in mode for c in "wax") and name in ("erofs_create", "eacces_create", "emfile_open") and \
                not str(file).startswith("/proc"):
            _raise({"erofs_create": errno.EROFS, "eacces_create": errno.EACCES, "emfile_open": errno.EMFILE}[name])
        fh = real_builtin_open(file, mode, *a, **k)
        if any(c in mode for c in "wa") and name in ("enospc_write", "edquot_write") and "b" in mode:
            raw_write = fh.write

            def w(data):
                state["writes"] += 1
                if state["writes"] > 1:
                    _raise(errno.ENOSPC if name == "enospc_write" else errno.EDQUOT)
                return raw_write(data)
            fh.write = w
        return fh

    builtins.open = bopen
    io.open = bopen


FAULTS = ("enospc_write", "edquot_write", "eio_fsync", "erofs_create", "eacces_create", "emfile_open",
          "eperm_replace", "exdev_replace", "enospc_link", "erofs_link")


# ---------------------------------------------------------------------------
# the child
# ---------------------------------------------------------------------------
def _vm_size() -> int:
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmSize:"):
                return int(line.split()[1]) * 1024
    return 0


def _child(case: corpus.Case, folder: Path, out_path: Path, err_path: Path, cpu_limit: int):
    os.setsid()
    try:
        limit = _vm_size() + MEMORY_BUDGET
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        resource.setrlimit(resource.RLIMIT_CPU, (cpu_limit, cpu_limit + 1))
        resource.setrlimit(resource.RLIMIT_FSIZE, (FILE_SIZE_LIMIT, FILE_SIZE_LIMIT))
        so = os.open(out_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        se = os.open(err_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        os.dup2(so, 1)
        os.dup2(se, 2)
        devnull = os.open(os.devnull, os.O_RDONLY)
        os.dup2(devnull, 0)
        sys.stdout = open(1, "w", encoding="utf-8", errors="backslashreplace", closefd=False)
        sys.stderr = open(2, "w", encoding="utf-8", errors="backslashreplace", closefd=False)
        os.chdir(folder)
        if case.fault:
            _install_fault(case.fault)
        _forkrun.exec_cli(case.argv)
    except BaseException:
        try:
            traceback.print_exc()
            sys.stderr.flush()
        finally:
            os._exit(120)


# ---------------------------------------------------------------------------
# the parent
# ---------------------------------------------------------------------------
def _snapshot(folder: Path) -> dict:
    """{relative path: sha256 or kind} of everything in the case folder (not following symlinks)."""
    out = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = Path(root) / name
            rel = str(p.relative_to(folder))
            st = os.lstat(p)
            import stat as st_mod

            if st_mod.S_ISREG(st.st_mode):
                if st.st_size > (256 << 20) or st.st_blocks * 512 < st.st_size // 2:
                    out[rel] = f"size:{st.st_size}:mtime:{st.st_mtime_ns}"       # sparse or huge: by size
                else:
                    h = hashlib.sha256()
                    with open(p, "rb") as fh:
                        for chunk in iter(lambda: fh.read(1 << 20), b""):
                            h.update(chunk)
                    out[rel] = h.hexdigest()
            elif st_mod.S_ISDIR(st.st_mode):
                out[rel] = "dir"
            else:
                out[rel] = f"special:{st.st_mode:o}:{os.readlink(p) if st_mod.S_ISLNK(st.st_mode) else ''}"
    return out


class Mount:
    """A small tmpfs for the case folder's ``mnt``: full (``full``) or read-only (``ro``)."""

    def __init__(self, folder: Path, kind: str, cache: Path):
        self.path = folder / "mnt"
        self.kind = kind
        self.cache = cache
        self.mounted = False

    def __enter__(self):
        self.path.mkdir()
        base = (self.cache / ("edited.xlsx" if self.kind.endswith("edited") else "base.xlsx")).read_bytes()
        # room for the existing workbook and a little more (a full one is filled up below); sized from the
        # workbook itself, which grows as the book gains sheets
        size = f"{len(base) // 1024 + 128}k" if self.kind.startswith("full") else f"{len(base) // 1024 + 2048}k"
        subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(self.path)], check=True,
                       capture_output=True)
        self.mounted = True
        (self.path / "book.xlsx").write_bytes(base)
        if self.kind.startswith("full"):       # fill it: the new workbook cannot fit
            fd = os.open(self.path / "filler", os.O_WRONLY | os.O_CREAT)
            try:
                while True:
                    os.write(fd, b"\0" * 4096)
            except OSError:
                pass
            finally:
                os.close(fd)
        else:
            subprocess.run(["mount", "-o", "remount,ro", str(self.path)], check=True, capture_output=True)
        return self

    def __exit__(self, *exc):
        if self.mounted:
            subprocess.run(["umount", "-l", str(self.path)], capture_output=True)
        return False


def _unimmutable(folder: Path):
    subprocess.run(["chattr", "-R", "-i", str(folder)], capture_output=True)


def run_cases(case_list, workdir: Path, jobs: int = 2, verbose=False) -> list[dict]:
    from evbook.workbook.build import build_workbook

    cache = workdir / "cache"
    cache.mkdir(parents=True, exist_ok=True)
    base = cache / "base.xlsx"
    if not base.exists():
        build_workbook(corpus.TEMPLATE, base)
    if not (cache / "edited.xlsx").exists():
        (cache / "scratch").mkdir(exist_ok=True)
        corpus._add_sheet("edited.xlsx")(cache / "scratch", cache)
    # warm the imports a child needs, so the fork carries them
    import evbook.verify.check  # noqa: F401
    import evbook.cli  # noqa: F401
    import evbook.verify.diff  # noqa: F401
    import evbook.io.export  # noqa: F401
    import evbook.io.loader as _inputs

    _inputs.load(corpus.TEMPLATE)
    import openpyxl  # noqa: F401

    is_root = os.geteuid() == 0
    results = []
    running = {}       # pid -> (case, folder, start, files, mount)
    pending = list(case_list)
    baseline_rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss

    def finish(pid, status, ru):
        case, folder, start, before, mnt = running.pop(pid)
        wall = time.perf_counter() - start
        code = os.waitstatus_to_exitcode(status)
        err = (folder.parent / f"{folder.name}.err").read_text(errors="replace")
        problems = []
        if code != case.exit:
            problems.append(f"exit {code}, expected {case.exit}")
        lines = [ln for ln in err.splitlines() if ln.strip()]
        if "Traceback" in err:
            problems.append("traceback")
        if re.search(r"\w+Warning: ", err):            # a Python warning, not evbook's own "warning:"
            problems.append("python warning")
        out_text = (folder.parent / f"{folder.name}.out").read_text(errors="replace")
        head = "\n".join(out_text.splitlines()[:case.stdout_head])
        if case.stdout_has and case.stdout_has.lower() not in head.lower():
            problems.append(f"the first {case.stdout_head} stdout lines lack {case.stdout_has!r}")
        if case.max_stdout_lines is not None and len(out_text.splitlines()) > case.max_stdout_lines:
            problems.append(f"{len(out_text.splitlines())} stdout lines (at most {case.max_stdout_lines})")
        if case.one_line and len(lines) != 1:
            problems.append(f"{len(lines)} stderr lines")
        if case.message and lines and case.message.lower() not in lines[0].lower():
            problems.append(f"message lacks {case.message!r}")
        after = _snapshot(folder)
        for rel, backup in case.replaced.items():
            if after.get(backup) != before.get(rel):
                problems.append(f"{backup} is not the old {rel}")
        for rel, digest in before.items():
            if rel in case.replaced:
                continue
            if after.get(rel) != digest:
                problems.append(f"{rel} {'changed' if rel in after else 'vanished'}")
        for rel in after:
            if rel not in before and rel not in case.allowed and rel not in case.replaced.values():
                problems.append(f"left {rel}")
        if case.post is not None and code == 0 and not problems:
            try:
                problem = case.post(folder)
            except Exception as exc:       # a post-check that cannot read the result
                problem = f"post-check failed: {type(exc).__name__}: {exc}"
            if problem:
                problems.append(problem)
        if mnt is not None:
            mnt.__exit__(None, None, None)
        results.append(dict(name=case.name, group=case.group, exit=code, expected=case.exit, wall=round(wall, 3),
                            maxrss_mb=round(ru.ru_maxrss / 1024, 1), stderr=lines[:3], problems=problems))
        if verbose:
            flag = "ok " if not problems else "BAD"
            print(f"{flag} {case.group:9s} {case.name:42s} exit {code} {wall:6.2f} s {ru.ru_maxrss / 1024:7.0f} MB "
                  f"{'; '.join(problems)}  | {lines[0][:110] if lines else ''}", flush=True)
        _unimmutable(folder)

    while pending or running:
        while pending and len(running) < jobs:
            case = pending.pop(0)
            if (case.needs_root or case.mount) and not is_root:
                results.append(dict(name=case.name, group=case.group, skipped="needs root", problems=[]))
                continue
            folder = workdir / "cases" / case.name
            if folder.exists():
                _unimmutable(folder)
                subprocess.run(["umount", "-l", str(folder / "mnt")], capture_output=True)
                shutil.rmtree(folder)
            folder.mkdir(parents=True)
            shutil.copyfile(base, folder / "book.xlsx")
            shutil.copyfile(corpus.TEMPLATE, folder / "f150.yaml")
            mnt = None
            if case.mount:
                mnt = Mount(folder, case.mount, cache).__enter__()
            if case.setup is not None:
                case.setup(folder, cache)
            before = _snapshot(folder)
            out_path = folder.parent / f"{folder.name}.out"
            err_path = folder.parent / f"{folder.name}.err"
            sys.stdout.flush()
            sys.stderr.flush()
            pid = os.fork()
            if pid == 0:
                _child(case, folder, out_path, err_path, int(case.timeout) + 5)
            running[pid] = (case, folder, time.perf_counter(), before, mnt)
        # reap
        for pid in list(running):
            got, status, ru = os.wait4(pid, os.WNOHANG)
            if got:
                finish(pid, status, ru)
                continue
            case, folder, start = running[pid][:3]
            if time.perf_counter() - start > case.timeout:
                try:
                    os.killpg(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                got, status, ru = os.wait4(pid, 0)
                finish(pid, status, ru)
                results[-1]["problems"].insert(0, f"timeout after {case.timeout:.0f} s")
        time.sleep(0.01)
    for r in results:
        r["baseline_rss_mb"] = round(baseline_rss / 1024, 1)
    return results


def summary(results) -> str:
    lines = []
    by_group: dict = {}
    for r in results:
        by_group.setdefault(r["group"], []).append(r)
    lines.append(f"{'group':10s} {'cases':>5s} {'clean':>5s} {'fail':>5s} {'skip':>5s}")
    for g, rs in by_group.items():
        skip = sum("skipped" in r for r in rs)
        bad = sum(bool(r["problems"]) for r in rs)
        lines.append(f"{g:10s} {len(rs):5d} {len(rs) - bad - skip:5d} {bad:5d} {skip:5d}")
    ran = [r for r in results if "skipped" not in r]
    if ran:
        slow = max(ran, key=lambda r: r["wall"])
        big = max(ran, key=lambda r: r["maxrss_mb"])
        lines.append(f"total {len(results)} cases; slowest {slow['name']} {slow['wall']:.2f} s; largest peak RSS "
                     f"{big['name']} {big['maxrss_mb']:.0f} MB (the forked runner's own RSS is "
                     f"{ran[0]['baseline_rss_mb']:.0f} MB of it)")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--group", nargs="*")
    ap.add_argument("--json", type=Path)
    ap.add_argument("--workdir", type=Path)
    ap.add_argument("-v", "--verbose", action="store_true")
    args = ap.parse_args(argv)
    case_list = corpus.cases()
    if args.only:
        case_list = [c for c in case_list if c.name in args.only]
    if args.group:
        case_list = [c for c in case_list if c.group in args.group]
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="evbook-hostile-"))
    t0 = time.perf_counter()
    results = run_cases(case_list, workdir, jobs=min(args.jobs, 2), verbose=args.verbose)
    elapsed = time.perf_counter() - t0
    print(summary(results))
    print(f"wall time {elapsed:.1f} s with {min(args.jobs, 2)} workers; work folder {workdir}")
    if args.json:
        args.json.write_text(json.dumps(dict(results=results, elapsed=elapsed), indent=1))
    if not args.workdir:
        for folder in (workdir / "cases").glob("*"):
            if folder.is_dir():
                _unimmutable(folder)
                subprocess.run(["umount", "-l", str(folder / "mnt")], capture_output=True)
        shutil.rmtree(workdir, ignore_errors=True)
    return 1 if any(r["problems"] for r in results) else 0


if __name__ == "__main__":
    sys.exit(main())
