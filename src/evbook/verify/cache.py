"""An optional cache of what is pure: results evbook computes from a vehicle's inputs alone.

Off unless the environment variable ``EVBOOK_CACHE`` turns it on: ``1`` (or ``on``, ``yes``, ``true``) for the
folder ``$XDG_CACHE_HOME/evbook`` (``~/.cache/evbook`` by default), or a folder's path. ``0``, ``off`` or
nothing leave it off, and it is off unless asked for in CI too, so a review never reads a result it did not
compute. ``evbook cache`` tells where it is and how big it is; ``evbook cache --clear`` empties it.

What it holds, each under its own kind:

``values``
    The named results of a vehicle file (:func:`evbook.verify.values.values_of`: ``evbook snapshot``,
    ``review``, ``diff`` of snapshots, each side of ``review-repo``).
``cells``
    The cells of the workbook a build writes from given inputs (``evbook check`` compares a workbook with the
    build its record names and, after an edit, with a build from the inputs as they stand).

An entry's key is the SHA-256 of

- its kind;
- the inputs whole, as loaded (their pickle, :class:`evbook.io.inputs.Inputs`): every value with its unit as
  typed, the text of every source column (a catalogue part's name), the file's name (the Summary and Key
  sheets show it), the lines of its keys, every drive cycle's samples as read. The vehicle file and its CSV
  files are read again by every command, so an edit of either changes the key (a comment that moves a key to
  another line too: a miss, never a wrong hit). A key of the whole object, not of the build record
  (:func:`evbook.io.export.to_data`), which leaves out a catalogue part's name (the Inputs sheet's source
  column shows it), the sign of a zero and a CSV cycle's samples;
- evbook's code (:func:`code_digest`): the content of every file of the package (its modules and its data:
  bundled drive cycles, the parts catalogue, the EPA list), so an edited checkout never reads an entry of its
  former code;
- the Python version, the platform and the name and version of every installed distribution (numpy, scipy,
  xlsxwriter and what they depend on), read from the folders of ``sys.path``.

Not in the key: a dependency patched in place under the same version, and the machine (a cache folder is for
the machine that made it: do not restore one across machines). After either, ``evbook cache --clear``.

An entry is a pickle: the folder must be the user's own and writable by nobody else, or the command stops
with one line that says so (a pickle from a folder others can write could run their code). An entry that
cannot be read is computed again and replaced; a folder that cannot be written leaves the command's result
as it is. Beyond :data:`MAX_ENTRIES` entries, the least recently used go.

Measured on the F-150, whole process, median of 4 alternating with the cache off (docs/checking.md):
``evbook snapshot`` 0.81 s -> 0.30 s, a ``check`` of an unchanged workbook 0.91 s -> 0.69 s, a check after a new
typed edit 1.23 s -> 1.00 s, ``review-repo`` of five changed templates 2.35 s -> 1.43 s with the base side in the
cache; a miss costs under 0.01 s.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import platform
import stat
import sys
import tempfile
from pathlib import Path
from typing import Callable, TypeVar

from ..errors import EvbookError

__all__ = ["ENVIRONMENT", "MAX_ENTRIES", "cache_folder", "cached", "clear", "code_digest", "entries", "key", "usable"]

T = TypeVar("T")

#: The environment variable that turns the cache on.
ENVIRONMENT = "EVBOOK_CACHE"

#: Entries kept (the least recently used beyond go): an F-150's entries are 0.04 MB (values) and 1.2-1.4 MB
#: (cells), so a full cache is a few hundred MB at most.
MAX_ENTRIES = 256

_OFF = ("", "0", "off", "no", "false")
_ON = ("1", "on", "yes", "true")
_HEADER = b"evbook cache 1\n"
_SUFFIX = ".evbook-cache"
_code_digest: list = []


def cache_folder() -> Path | None:
    """The cache's folder as ``EVBOOK_CACHE`` sets it, None when the cache is off (not created here)."""
    value = os.environ.get(ENVIRONMENT, "").strip()
    if value.lower() in _OFF:
        return None
    if value.lower() in _ON:
        base = os.environ.get("XDG_CACHE_HOME")
        if not base:
            try:
                base = str(Path.home() / ".cache")
            except (RuntimeError, KeyError):          # no home folder known (HOME unset, no passwd entry)
                raise EvbookError(f"{ENVIRONMENT}={value}: no home folder to keep the cache in; set "
                                  f"{ENVIRONMENT} to a folder") from None
        return Path(base) / "evbook"
    return Path(value).expanduser()


def usable(folder: Path) -> Path:
    """``folder``, created (mode 700) if missing; EvbookError if it is not a folder of this user's alone."""
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
        st = folder.stat()
    except OSError as exc:
        raise EvbookError(f"{ENVIRONMENT}={folder}: cannot use it as the cache's folder "
                          f"({exc.strerror or exc})") from None
    if not stat.S_ISDIR(st.st_mode):
        raise EvbookError(f"{ENVIRONMENT}={folder}: not a folder")
    if hasattr(os, "getuid") and st.st_uid != os.getuid() or st.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        raise EvbookError(f"{ENVIRONMENT}={folder}: the cache's folder must be yours and writable by you alone "
                          f"(its entries are pickles, which run code when read): chmod 700 it or name another")
    return folder


def code_digest(root: Path | None = None) -> str:
    """The digest of evbook's files under ``root`` (default: the package itself; modules and data), the Python
    version, the platform and every installed distribution's name and version; the package's once a process
    (about 0.01 s)."""
    if root is None and _code_digest:
        return _code_digest[0]
    folder = root if root is not None else Path(__file__).resolve().parents[1]       # the evbook package
    h = hashlib.sha256()
    for path in sorted(p for p in folder.rglob("*") if p.is_file() and "__pycache__" not in p.parts):
        data = path.read_bytes()
        h.update(f"{path.relative_to(folder).as_posix()}\0{len(data)}\0".encode())
        h.update(data)
    h.update(f"\0{sys.version}\0{sys.platform}\0{platform.machine()}".encode())
    for name in _distributions():
        h.update(f"\0{name}".encode())
    if root is None:
        _code_digest.append(h.hexdigest())
    return h.hexdigest()


def _distributions() -> list:
    """The installed distributions, ``name-version.dist-info`` (or ``.egg-info``) of every folder of
    ``sys.path`` (not the current folder), sorted: 0.3 ms, where :mod:`importlib.metadata` takes 20-50 ms."""
    found = set()
    for entry in sys.path:
        if not entry:
            continue
        try:
            names = os.listdir(entry)
        except OSError:
            continue
        found.update(f"{entry}/{n}" for n in names if n.endswith((".dist-info", ".egg-info")))
    return sorted(found)


def key(kind: str, inputs) -> str | None:
    """The key of ``kind``'s entry for ``inputs`` (:class:`evbook.io.inputs.Inputs`), a hexadecimal SHA-256;
    None for inputs that cannot be pickled (then nothing is cached)."""
    try:
        state = pickle.dumps(inputs, protocol=5)
    except (pickle.PicklingError, TypeError, AttributeError):
        return None
    h = hashlib.sha256(_HEADER)
    for part in (kind.encode(), state, code_digest().encode()):
        h.update(len(part).to_bytes(8, "little"))
        h.update(part)
    return h.hexdigest()


def _read(path: Path):
    """The entry's object, or raises (any failure is a miss)."""
    with open(path, "rb") as fh:
        data = fh.read()
    if not data.startswith(_HEADER):
        raise ValueError("not an entry")
    obj = pickle.loads(data[len(_HEADER):])
    os.utime(path)          # its time orders the least recently used
    return obj


def _write(folder: Path, path: Path, obj) -> None:
    """Store ``obj`` as ``path`` (atomically: a reader sees the whole entry or none), then prune; a failure to
    write leaves the cache as it was."""
    try:
        data = _HEADER + pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-", suffix=_SUFFIX)
        try:
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
            os.replace(tmp, path)
        except BaseException:
            os.unlink(tmp)
            raise
        _prune(folder)
    except (OSError, pickle.PicklingError, TypeError, AttributeError):
        pass


def entries(folder: Path) -> list:
    """The entries of the cache's folder, least recently used first."""
    out = []
    for p in folder.glob(f"*{_SUFFIX}"):
        if p.name.startswith(".tmp-"):
            continue
        try:
            out.append((p.stat().st_mtime_ns, p))
        except OSError:
            continue
    return [p for _, p in sorted(out)]


def _prune(folder: Path) -> None:
    for p in entries(folder)[:-MAX_ENTRIES]:
        try:
            p.unlink()
        except OSError:
            pass


def clear(folder: Path) -> int:
    """Remove every entry of the cache's folder (nothing else); returns how many."""
    n = 0
    for p in entries(folder):
        try:
            p.unlink()
            n += 1
        except OSError:
            pass
    return n


def cached(kind: str, inputs, compute: Callable[[], T]) -> T:
    """``compute()``, or what it gave before for the same ``kind``, inputs and code when the cache is on."""
    folder = cache_folder()
    if folder is None:
        return compute()
    folder = usable(folder)
    digest = key(kind, inputs)
    if digest is None:
        return compute()
    path = folder / f"{kind}-{digest}{_SUFFIX}"
    try:
        return _read(path)
    except Exception:                 # missing, truncated, of another format: computed again
        pass
    obj = compute()
    _write(folder, path, obj)
    return obj
