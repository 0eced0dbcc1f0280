"""A per-user cache of compiled domains: the built-ins, and PDDL domain files.

Reading a built-in spec (YAML, ~140 expression parses, checks) takes ~40 ms and its imports as
much again, on every `tgc plan`; a PDDL domain file, the PDDL grammar's import (~30 ms) and its
comparison with the built-ins; a benchmark runs thousands. The compiled IR is stored as JSON
(data: nothing in it can run code) under $XDG_CACHE_HOME/tgc (or ~/.cache/tgc), keyed by the
spec's parameters (a PDDL file's path and text) and a fingerprint of tgc's own files (code and
specs: size and mtime), so any edit or upgrade misses the cache. TGC_CACHE=0 turns it off; a
cache folder of another user's or writable by others, or a file that is no IR of the kind asked
for, is not used (a -v note says so), as if the cache were empty.
"""

from __future__ import annotations

import contextlib
import hashlib
import logging
import os
import stat
from collections.abc import Callable
from functools import lru_cache
from pathlib import Path
from typing import TypeVar

from tgc import __version__
from tgc.errors import warnings_given
from tgc.ir import serialize
from tgc.resources import package_dir, specs_dir

log = logging.getLogger(__name__)

T = TypeVar("T")
ENTRIES = 2000  # the most files the cache keeps (each a few KB)


def cache_dir() -> Path | None:
    if os.environ.get("TGC_CACHE", "1") == "0":
        return None
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "tgc"


@lru_cache(maxsize=1)
def _fingerprint() -> str:
    digest = hashlib.sha256(__version__.encode())
    for root in (package_dir(), specs_dir()):
        for folder, _, names in sorted(os.walk(root)):  # os.walk: a third of pathlib.rglob's time, on every start
            for name in sorted(names):
                if name.endswith((".py", ".lark", ".yaml", ".json")):
                    found = os.stat(os.path.join(folder, name))
                    digest.update(f"{folder}/{name}:{found.st_size}:{found.st_mtime_ns}\n".encode())
    return digest.hexdigest()


def cached(kind: str, key: str, build: Callable[[], T], expected: type, check: Callable[[T], bool] | None = None) -> T:
    """`build()`, or what it returned last time for the same kind, key and tgc files: IR stored
    as JSON (tgc.ir.serialize, which builds nothing but IR nodes), read back only from a folder
    this user owns that no one else may write to, and used only where it is an `expected` (that
    passes `check`, where given: the items of a tuple, say). A cache that cannot be used is
    skipped (a -v note says why): the value is built again. A value whose building warned is not
    stored: read back, it would not warn again."""
    folder = cache_dir()
    if folder is None:
        return build()
    name = hashlib.sha256(f"{_fingerprint()}\n{kind}\n{key}".encode()).hexdigest()[:32]
    path = folder / f"{kind}-{name}.json"
    trusted = _trusted(folder)
    if trusted and path.is_file():
        try:
            value = serialize.loads(path.read_text(encoding="utf-8"))
            if isinstance(value, expected) and (check is None or check(value)):
                with contextlib.suppress(OSError):  # another tgc may have let go of it since
                    os.utime(path)  # used now: the last the cache lets go of
                return value
            log.info("cache: %s holds no %s; building it again", path, expected.__name__)
        except (OSError, ValueError, TypeError, UnicodeDecodeError) as error:
            log.info("cache: %s cannot be used (%s); building it again", path, error)
    warned = warnings_given()
    value = build()
    if trusted is not False and warnings_given() == warned:
        try:
            folder.mkdir(parents=True, exist_ok=True, mode=0o700)
            if _trusted(folder):
                partial = path.with_suffix(f".{os.getpid()}.tmp")
                partial.write_text(serialize.dumps(value), encoding="utf-8")
                os.replace(partial, path)  # readers see the whole file or none
                _let_go(folder)
        except (OSError, TypeError):
            pass
    return value


def _let_go(folder: Path) -> None:
    """Past ENTRIES files, the cache lets go of those used longest ago, down to three quarters:
    each edit of tgc and each PDDL domain file read adds entries, and none is ever read again
    once its file or tgc has changed."""
    entries = [entry for entry in os.scandir(folder) if entry.name.endswith(".json")]
    if len(entries) <= ENTRIES:
        return
    entries.sort(key=lambda entry: entry.stat().st_mtime_ns)
    for entry in entries[: len(entries) - ENTRIES * 3 // 4]:
        with contextlib.suppress(OSError):  # another tgc let go of it first
            os.unlink(entry.path)


def forget(kind: str) -> None:
    """Every entry of `kind` let go of (a benchmark's cold reads: `forget("pddl-domain")`)."""
    folder = cache_dir()
    if folder is not None and folder.is_dir():
        for entry in folder.glob(f"{kind}-*.json"):
            entry.unlink(missing_ok=True)


def _trusted(folder: Path) -> bool | None:
    """Whether the cache folder is this user's and writable by no one else (None: not there yet)."""
    try:
        found = folder.stat()
    except FileNotFoundError:
        return None
    except OSError:
        return False
    if not stat.S_ISDIR(found.st_mode) or found.st_uid != os.getuid() or found.st_mode & 0o022:
        log.info("cache: %s is not a folder of this user's that only it may write to; not used", folder)
        return False
    return True
