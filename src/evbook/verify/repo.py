"""``evbook review-repo``: every vehicle of a git working tree against the same files at a base ref.

The vehicles are the vehicle files (``*.yaml``/``*.yml`` whose top level has a ``vehicle:`` block) and the
workbooks (``*.xlsx`` with evbook's ``checks_master`` name) that git tracks or would track (untracked files
not ignored count, so a new vehicle is seen before it is committed). The base side is the ref's tree,
extracted with ``git archive`` into a temporary folder (so that a vehicle's drive-cycle CSV files come from
the same commit); both sides are computed by :func:`evbook.verify.values.values_of` and compared by
:func:`evbook.verify.review.review`. A committed snapshot beside a vehicle (``<name>.values.tsv``) is
checked against the working tree's results too.
"""

from __future__ import annotations

import io
import json
import os
import re
import subprocess
import tarfile
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from ..errors import EvbookError
from .review import (REPO_FAIL_ON as DEFAULT_FAIL_ON, SCHEMA_VERSION, Review, Section, Tolerances, bounded, code_span, render_text,
                     report_sections, review, summary_line)
from .processes import Failed, in_processes
from .values import default_snapshot_path, read_snapshot, snapshot_differences, values_or_failed

__all__ = ["RepoReview", "VehicleEntry", "review_repo", "vehicle_paths"]


class RepoError(EvbookError):
    """Not a git repository, or a base ref git does not know (exit code 2)."""

    exit_code = 2


def _git(root: Path, *args: str, binary: bool = False):
    try:
        done = subprocess.run(["git", "-C", str(root), *args], capture_output=True, check=False, timeout=300)
    except FileNotFoundError:
        raise RepoError("git is not installed (evbook review-repo runs git)") from None
    if done.returncode != 0:
        msg = " ".join(done.stderr.decode("utf-8", "replace").split()) or f"exit code {done.returncode}"
        raise RepoError(f"git {' '.join(args[:2])}: {msg}")
    return done.stdout if binary else done.stdout.decode("utf-8", "replace")


def _is_vehicle_file(path: Path) -> bool:
    """A YAML file whose top level has a ``vehicle:`` block (one that does not parse counts when a line starts
    with ``vehicle:``, so that its error is reported rather than the file skipped)."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(2_000_000)
    except OSError:
        return False
    try:
        data = yaml.safe_load(head)
    except (yaml.YAMLError, UnicodeDecodeError):
        return (b"\n" + head).find(b"\nvehicle:") >= 0
    return isinstance(data, dict) and isinstance(data.get("vehicle"), dict)


def _is_workbook(path: Path) -> bool:
    import zipfile

    try:
        with zipfile.ZipFile(path) as zf:
            return b"checks_master" in zf.read("xl/workbook.xml")
    except (OSError, KeyError, zipfile.BadZipFile, ValueError):
        return False


def vehicle_paths(tree: Path, listed) -> list[str]:
    """The vehicle files and evbook workbooks among `listed` (paths relative to `tree`), sorted."""
    out = []
    for rel in listed:
        p = tree / rel
        suffix = p.suffix.lower()
        if not p.is_file():
            continue
        if suffix in (".yaml", ".yml") and _is_vehicle_file(p):
            out.append(rel)
        elif suffix == ".xlsx" and _is_workbook(p):
            out.append(rel)
    return sorted(out)


def _working_tree_files(root: Path) -> list[str]:
    text = _git(root, "ls-files", "-z", "--cached", "--others", "--exclude-standard")
    return [p for p in dict.fromkeys(text.split("\0")) if p and (root / p).exists()]


def _extract(root: Path, ref: str, dest: Path) -> list[str]:
    """Extract the tree of `ref` into `dest` (``git archive``); return its file paths."""
    try:
        _git(root, "rev-parse", "--verify", "--quiet", f"{ref}^{{commit}}")
    except RepoError:
        raise RepoError(f"--base {ref}: not a commit, branch or tag of the repository at {root} (in CI, "
                        "check out with fetch-depth: 0 so that the base branch is there)") from None
    data = _git(root, "archive", "--format=tar", ref, binary=True)
    names = []
    with tarfile.open(fileobj=io.BytesIO(data)) as tar:
        members = [m for m in tar.getmembers() if m.isfile() or m.isdir()]
        try:
            tar.extractall(dest, members=members, filter="data")
        except TypeError:                  # Python without extraction filters
            tar.extractall(dest, members=members)
        names = [m.name for m in members if m.isfile()]
    return names


def _self_contained_and_same(a: Path, b: Path) -> bool:
    """Two files with the same bytes that name no other file (a drive-cycle CSV could differ between the
    sides): a workbook, or a vehicle file whose cycles are all bundled names."""
    try:
        if a.read_bytes() != b.read_bytes():
            return False
        if b.suffix.lower() == ".xlsx":
            return True
        data = yaml.safe_load(b.read_bytes())
    except (OSError, yaml.YAMLError, UnicodeDecodeError):
        return False
    cycles = data.get("cycles") if isinstance(data, dict) else None
    return all(isinstance(c, str) and re.fullmatch(r"[A-Za-z0-9_]+", c) for c in (cycles or []))


@dataclass
class VehicleEntry:
    """One vehicle of the report."""

    path: str
    status: str                        # added, removed, changed, unchanged, error
    review: Review | None = None
    error: str = ""
    snapshot: str = ""                 # the committed snapshot's path, if any
    snapshot_stale: list = field(default_factory=list)

    def to_json(self) -> dict:
        return {"path": self.path, "status": self.status, "error": self.error or None,
                "snapshot": ({"path": self.snapshot, "stale": bool(self.snapshot_stale),
                              "differences": self.snapshot_stale} if self.snapshot else None),
                "review": self.review.to_json() if self.review is not None else None}


@dataclass
class RepoReview:
    base: str
    root: str
    tolerances: Tolerances
    vehicles: list = field(default_factory=list)

    def failed_on(self, fail_on) -> list:
        """The parts of `fail_on` that some vehicle has (``snapshots``: a committed snapshot is stale; ``any``
        also counts vehicles added or removed)."""
        out = []
        for part in fail_on:
            stale = any(v.snapshot_stale for v in self.vehicles)
            if part == "snapshots":
                hit = stale
            else:
                hit = any(v.review is not None and v.review.failed_on((part,)) for v in self.vehicles)
                if part == "any":
                    hit = hit or stale or any(v.status in ("added", "removed") for v in self.vehicles)
            if hit:
                out.append(part)
        return out

    def exit_code(self, fail_on) -> int:
        if any(v.status == "error" for v in self.vehicles):
            return 2
        return 1 if self.failed_on(fail_on) else 0


def _under(path: str, prefixes) -> bool:
    return not prefixes or any(path == p or path.startswith(p.rstrip("/") + "/") for p in prefixes)


def review_repo(root, base: str = "origin/main", tolerances: Tolerances | None = None,
                workers: int | None = None, paths=()) -> RepoReview:
    """Compare every vehicle of the working tree at `root` with the same file at `base`.

    Parameters
    ----------
    root : path
        A folder inside a git working tree (the report names paths relative to the tree's top).
    base : str
        A commit, branch or tag git knows (``origin/main``).
    workers : int, optional
        Processes computing the vehicles (default: the CPUs, at most 4).
    paths : sequence of str, optional
        Only the vehicles at or under these paths (relative to the working tree's top); all by default.
    """
    root = Path(_git(Path(root), "rev-parse", "--show-toplevel").strip())
    prefixes = [Path(os.path.normpath(p)).as_posix() for p in paths]
    prefixes = [] if "." in prefixes else prefixes          # "." is the whole tree
    tolerances = tolerances or Tolerances()
    out = RepoReview(base, str(root), tolerances)
    with tempfile.TemporaryDirectory(prefix="evbook-base-") as tmp:
        base_tree = Path(tmp)
        base_listed = _extract(root, base, base_tree)
        old_paths = vehicle_paths(base_tree, [p for p in base_listed if _under(p, prefixes)])
        new_paths = vehicle_paths(root, [p for p in _working_tree_files(root) if _under(p, prefixes)])
        paths = sorted(set(old_paths) | set(new_paths))
        same = {p for p in set(old_paths) & set(new_paths) if _self_contained_and_same(base_tree / p, root / p)}
        # a file identical on both sides gives identical results (the same evbook computes both): only the
        # working tree's side is computed, and only for a snapshot to check
        jobs = [(p, str(base_tree / p)) for p in paths if p in old_paths and p not in same] + \
               [(p, str(root / p)) for p in paths if p in new_paths
                and (p not in same or default_snapshot_path(root / p).is_file() and not p.endswith(".xlsx"))]
        results = [(None, r.line()) if isinstance(r, Failed) else (r, "")
                   for r in in_processes(values_or_failed, [j[1] for j in jobs], workers)]
    got = {(p, src.startswith(str(base_tree))): res for (p, src), res in zip(jobs, results)}
    for p in paths:
        old = got.get((p, True))
        new = got.get((p, False))
        entry = VehicleEntry(p, "changed")
        if p in same:
            entry.status = "unchanged"
        errors = [f"{side}: {res[1]}" for side, res in (("base", old), ("working tree", new)) if res and res[1]]
        if errors:
            entry.status, entry.error = "error", "; ".join(errors)
        elif p in same:
            pass
        elif old is None:
            entry.status = "added"
        elif new is None:
            entry.status = "removed"
        else:
            entry.review = review(old[0], new[0], tolerances)
            entry.review.old, entry.review.new = f"{base}:{p}", p
            entry.status = "changed" if entry.review.changed else "unchanged"
        if new is not None and new[0] is not None and Path(p).suffix.lower() in (".yaml", ".yml"):
            snap = default_snapshot_path(root / p)      # a workbook beside it shares the stem: the YAML's snapshot
            if snap.is_file():
                entry.snapshot = str(snap.relative_to(root))
                try:
                    committed = read_snapshot(snap, entry.snapshot)
                    entry.snapshot_stale = snapshot_differences(committed, new[0])
                except EvbookError as exc:
                    entry.snapshot_stale = [" ".join(str(exc).split())]
        out.vehicles.append(entry)
    return out


# --------------------------------------------------------------------------- reports
_ORDER = {"error": 0, "changed": 1, "added": 2, "removed": 3, "unchanged": 4}


def render_repo_markdown(r: RepoReview, fail_on=DEFAULT_FAIL_ON, max_bytes: int | None = None) -> str:
    failed = r.failed_on(fail_on)
    counts = {s: sum(v.status == s for v in r.vehicles) for s in _ORDER}
    head = [f"## evbook: {len(r.vehicles)} vehicles against `{r.base}`", "",
            ("❌ errors: " if counts["error"] else ("❌ fails" if failed else "✅ passes"))
            + ("" if counts["error"] else f" `--fail-on {','.join(fail_on)}`" + (f" ({', '.join(failed)})"
                                                                               if failed else ""))
            + ": " + ", ".join(f"{n} {s}" for s, n in counts.items() if n) + ".", "",
            "| vehicle | status | verdicts changed (worse) | inputs | headline outputs | other results | snapshot |",
            "|---|---|---:|---:|---:|---:|---|"]
    entries = sorted(r.vehicles, key=lambda v: (_ORDER[v.status], v.path))
    for v in entries:
        c = v.review.counts() if v.review else None
        snap = ("" if not v.snapshot else ("**stale**" if v.snapshot_stale else "up to date"))
        cells = ([f"{c['verdicts']} ({c['regressions']})", str(c["inputs"]), str(c["headline"]), str(c["other"])]
                 if c else ["", "", "", ""])
        head.append(f"| {code_span(v.path)} | {v.status} | " + " | ".join(cells) + f" | {snap} |")
    sections = []
    for v in entries:
        if v.status == "error":
            sections.append(Section(0, f"### {code_span(v.path)}: error\n\n{v.error}", [], []))
        elif v.snapshot_stale:
            sections.append(Section(0, f"### {code_span(v.path)}: snapshot {code_span(v.snapshot)} is stale "
                                        f"({len(v.snapshot_stale)} lines; refresh: `evbook snapshot {v.path}`)",
                                     [], []))
        if v.review is not None and v.status == "changed":
            sections.append(Section(0, f"### {code_span(v.path)}: {summary_line(v.review)}", [], []))
            sections += report_sections(v.review)
    return bounded(head, sections, max_bytes)


def render_repo_json(r: RepoReview, fail_on=DEFAULT_FAIL_ON) -> str:
    doc = {"schema_version": SCHEMA_VERSION, "tool": "evbook review-repo", "base": r.base,
           "fail_on": list(fail_on), "failed_on": r.failed_on(fail_on), "exit_code": r.exit_code(fail_on),
           "tolerances": r.tolerances.to_json(), "vehicles": [v.to_json() for v in r.vehicles]}
    return json.dumps(doc, indent=1, ensure_ascii=False, allow_nan=False) + "\n"


def render_repo_text(r: RepoReview, fail_on=DEFAULT_FAIL_ON) -> str:
    failed = r.failed_on(fail_on)
    lines = [f"{len(r.vehicles)} vehicles against {r.base}: "
             + ("FAIL (" + ", ".join(failed) + ")" if failed else "OK") + f" (--fail-on {','.join(fail_on)})"]
    for v in sorted(r.vehicles, key=lambda v: (_ORDER[v.status], v.path)):
        lines.append(f"{v.path}: {v.status}" + (f": {v.error}" if v.error else "")
                     + (f"; snapshot {v.snapshot} stale ({len(v.snapshot_stale)} lines)" if v.snapshot_stale else ""))
        if v.review is not None and v.status == "changed":
            lines += ["  " + line if line else "" for line in render_text(v.review, fail_on).splitlines()]
    return "\n".join(lines) + "\n"
