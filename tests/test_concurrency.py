"""Issue 15: two builds to one path, builds killed mid-write, and what is left behind.

The overlap and the kill points are forced by test-only hooks set here (a
monkeypatched :data:`evbook.io.safefile.HOOK`, or the hook of
``tests/slow_build.py`` set in a child process); evbook reads no environment
variable for it. The processes are forked from this one (tests/_forkrun.py:
a real separate process running the evbook command line, without a fresh
interpreter's second of imports).
"""

from __future__ import annotations

import hashlib
import os
import random
import threading
import time
from pathlib import Path

import pytest

from evbook.io import safefile
from evbook.workbook.build import OverwriteRefused, build_workbook
from evbook.workbook.readback import read_inputs

import _forkrun
from vehicles import variant, write_yaml

# one xdist worker runs the tests that fork the test process (these, test_hostile) and, after them (collection
# order), the dask tests, whose client leaves threads behind that make forking unsafe
pytestmark = pytest.mark.xdist_group("process-state")


def sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def steady(**changes):
    """A quick vehicle: the template without the motor and the trade-off studies, and with one drive cycle (its
    range cycle, udds) of the four; the write path is the same. Its workbook (~146 KB) is still written in
    three chunks, so a kill at ``chunk`` leaves a partial temporary file; it builds in ~0.16 s of CPU where the
    four cycles took ~0.49 s, and reads back (the guard of every build over it) in ~0.14 s where they took
    ~0.48 s (six charts for openpyxl to parse instead of nine, shorter traces)."""
    return variant(motor=None, studies__sweeps=None, studies__sensitivity=None, cycles=["udds"], **changes)


def debris(folder: Path, keep: set) -> list:
    return sorted(n for n in os.listdir(folder) if n not in keep)


@pytest.mark.slow
def test_two_builds_to_one_path_forced_to_overlap_20_rounds(tmp_path, monkeypatch):
    """A holds the lock while writing; B arrives meanwhile, waits, then refuses: its inputs differ from A's."""
    a_yaml = write_yaml(tmp_path / "a.yaml", steady())
    b_yaml = write_yaml(tmp_path / "b.yaml", steady(battery__mass="1100 lb"))
    # each build alone, for the bytes a round must leave (a build is deterministic), read back once
    ref = tmp_path / "ref"
    ref.mkdir()
    ref_bytes = {}
    for source, mass in ((a_yaml, "1000 lb"), (b_yaml, "1100 lb")):
        build_workbook(source, ref / f"{source.stem}.xlsx")
        assert read_inputs(ref / f"{source.stem}.xlsx").items["battery_mass"].as_text == mass
        ref_bytes[source] = (ref / f"{source.stem}.xlsx").read_bytes()
    real_enter = safefile.OutputLock.__enter__
    outcomes = []
    for rnd in range(20):
        folder = tmp_path / f"round{rnd}"
        folder.mkdir()
        out = folder / "book.xlsx"
        first, second = (a_yaml, b_yaml) if rnd % 2 == 0 else (b_yaml, a_yaml)
        second_at_lock = threading.Event()
        names = {}

        def enter(self):
            if threading.current_thread().name == "second":
                second_at_lock.set()
            return real_enter(self)

        def hook(stage, path):
            # the first build, holding the lock with its temporary file half written, waits for the second
            if threading.current_thread().name == "first" and stage == "chunk" and "waited" not in names:
                names["waited"] = second_at_lock.wait(30)
                time.sleep(0.1)                 # the second build is now blocked on the lock

        monkeypatch.setattr(safefile.OutputLock, "__enter__", enter)
        monkeypatch.setattr(safefile, "HOOK", hook)
        results = {}

        def run(label, source):
            try:
                build_workbook(source, out)
                results[label] = 0
            except OverwriteRefused as exc:
                results[label] = (exc.exit_code, str(exc))
            except safefile.OutputBusy as exc:
                results[label] = (exc.exit_code, str(exc))

        t1 = threading.Thread(target=run, args=("first", first), name="first")
        t2 = threading.Thread(target=run, args=("second", second), name="second")
        t1.start()
        while not out.with_name(".book.xlsx.lock").exists() and t1.is_alive():
            time.sleep(0.005)
        t2.start()
        t1.join(60)
        t2.join(60)
        monkeypatch.undo()
        assert names.get("waited"), f"round {rnd}: the builds did not overlap"
        assert results["first"] == 0
        code, message = results["second"]
        assert code == 3 and "inputs differ" in message and "battery.mass" in message, message
        # one complete workbook: the first build's, byte for byte (readable, with its inputs: checked above)
        assert out.read_bytes() == ref_bytes[first], f"round {rnd}: not the first build's workbook"
        assert debris(folder, {"book.xlsx"}) == []
        outcomes.append(code)
    assert outcomes == [3] * 20


@pytest.mark.slow
def test_two_processes_the_second_waits_then_refuses(tmp_path):
    """As two engineers would: real processes, the first one's write slowed by the test hook."""
    a = write_yaml(tmp_path / "a.yaml", steady())
    b = write_yaml(tmp_path / "b.yaml", steady(battery__mass="1100 lb"))
    out = tmp_path / "book.xlsx"
    slow = _forkrun.start(["build", a, "-o", out], slow=0.4)
    for line in slow.stderr:                         # wait until it holds the lock and writes
        if line.startswith("stage chunk"):
            break
    fast = _forkrun.run(["build", b, "-o", out], timeout=120)
    slow.communicate(timeout=120)
    assert slow.returncode == 0
    assert fast.returncode == 3, fast.stderr
    lines = fast.stderr.strip().splitlines()
    assert len(lines) == 1 and "inputs differ" in lines[0] and "battery.mass" in lines[0]
    assert read_inputs(out).items["battery_mass"].as_text == "1000 lb"
    assert debris(tmp_path, {"a.yaml", "b.yaml", "book.xlsx"}) == []


def test_a_second_build_refuses_after_the_bounded_wait_naming_the_other(tmp_path, monkeypatch):
    out = tmp_path / "book.xlsx"
    monkeypatch.setattr(safefile, "LOCK_TIMEOUT", 0.3)
    with safefile.OutputLock(out):                   # another build holds the path
        with pytest.raises(safefile.OutputBusy, match=rf"process {os.getpid()}"):
            build_workbook(write_yaml(tmp_path / "a.yaml", steady()), out)
    assert not out.exists() and debris(tmp_path, {"a.yaml"}) == []


STAGES = ["locked", "chunk", "written", "linked", "renamed"]


@pytest.mark.slow
def test_sigkill_at_random_points_20_rounds(tmp_path):
    """Kill a --force rebuild at a random stage of its write; the old file survives byte for byte (or the new
    one is complete, if the kill came after the rename), and the next build leaves only the backup the user
    asked for."""
    rng = random.Random(15)
    old_yaml = write_yaml(tmp_path / "old.yaml", steady())
    new_yaml = write_yaml(tmp_path / "new.yaml", steady(battery__mass="1300 lb"))
    ref = tmp_path / "ref"
    ref.mkdir()
    build_workbook(old_yaml, ref / "old.xlsx")
    build_workbook(new_yaml, ref / "new.xlsx")
    old_bytes, new_bytes = (ref / "old.xlsx").read_bytes(), (ref / "new.xlsx").read_bytes()
    folder = tmp_path / "work"
    folder.mkdir()
    out = folder / "book.xlsx"
    seen = {}
    for rnd in range(20):
        out.write_bytes(old_bytes)
        stage = STAGES[rnd % len(STAGES)] if rnd < len(STAGES) else rng.choice(STAGES)
        extra = rng.uniform(0, 0.05)
        proc = _forkrun.start(["build", new_yaml, "-o", out, "--force"], slow=0.05, stdout=False)
        for line in proc.stderr:
            if line.strip() == f"stage {stage}":
                break
        time.sleep(extra)
        proc.kill()
        code = proc.wait(30)
        # killed by the SIGKILL (-9); only after the last stage may the build have finished first
        assert code == -9 or (stage == "renamed" and code == 0), f"round {rnd} ({stage}): exit {code}"
        proc.stderr.close()
        seen[stage] = seen.get(stage, 0) + 1
        now = out.read_bytes()
        assert now in (old_bytes, new_bytes), f"round {rnd} ({stage}): a half-written workbook"
        if stage != "renamed":
            assert now == old_bytes, f"round {rnd}: killed at {stage}, before the rename, yet the file changed"
        # the next build (the same command, not killed)
        done = _forkrun.run(["build", new_yaml, "-o", out, "--force"], timeout=120)
        assert done.returncode == 0, done.stderr
        assert out.read_bytes() == new_bytes
        left = debris(folder, {"book.xlsx"})
        assert left == ["book.backup.xlsx"], f"round {rnd} ({stage}): left {left}"
        assert (folder / "book.backup.xlsx").read_bytes() == old_bytes     # the backup --force asked for
        (folder / "book.backup.xlsx").unlink()
    assert set(seen) == set(STAGES)
