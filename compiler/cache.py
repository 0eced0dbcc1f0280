"""A per-user cache of compiled built-in domains.

Reading a built-in spec (YAML, ~140 expression parses, checks) takes ~40 ms and its imports as
much again, on every `tgc plan`; a benchmark runs thousands. The compiled IR is stored as
JSON (data: nothing in it can run code) under $XDG_CACHE_HOME/tgc (or ~/.cache/tgc), keyed by the
spec's parameters and a fingerprint of tgc's own files (code and specs: size and mtime), so any
edit or upgrade misses the cache. TGC_CACHE=0 turns it off; a cache folder of another user's or
writable by others, or a file that is no IR of the kind asked for, is not used (a -v note says
so), as if the cache were empty.
"""

from __future__ import annotations

import hashlib
import logging
import os
import stat
from collections.abc import Callable
from functools import lru_cache
from pathlib import Path
from typing import TypeVar

from tgc import __version__
from tgc.ir import serialize
from tgc.resources import package_dir, specs_dir

log = logging.getLogger(__name__)

T = TypeVar("T")


def cache_dir() -> Path | None:
    if os.environ.get("TGC_CACHE", "1") == "0":
        return None
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "tgc"


@lru_cache(maxsize=1)
def _fingerprint() -> str:
    digest = hashlib.sha256(__version__.encode())
    for root in (package_dir(), specs_dir()):
        for path in sorted(root.rglob("*")):
            if path.suffix in (".py", ".lark", ".yaml", ".json") and path.is_file():
                stat = path.stat()
                digest.update(f"{path}:{stat.st_size}:{stat.st_mtime_ns}\n".encode())
    return digest.hexdigest()


def cached(kind: str, key: str, build: Callable[[], T], expected: type) -> T:
    """`build()`, or what it returned last time for the same kind, key and tgc files: IR stored
    as JSON (tgc.ir.serialize, which builds nothing but IR nodes), read back only from a folder
    this user owns that no one else may write to, and used only where it is an `expected`. A
    cache that cannot be used is skipped (a -v note says why): the value is built again."""
    folder = cache_dir()
    if folder is None:
        return build()
    name = hashlib.sha256(f"{_fingerprint()}\n{kind}\n{key}".encode()).hexdigest()[:32]
    path = folder / f"{kind}-{name}.json"
    trusted = _trusted(folder)
    if trusted and path.is_file():
        try:
            value = serialize.loads(path.read_text(encoding="utf-8"))
            if isinstance(value, expected):
                return value
            log.info("cache: %s holds no %s; building it again", path, expected.__name__)
        except (OSError, ValueError, TypeError, UnicodeDecodeError) as error:
            log.info("cache: %s cannot be used (%s); building it again", path, error)
    value = build()
    if trusted is not False:
        try:
            folder.mkdir(parents=True, exist_ok=True, mode=0o700)
            if _trusted(folder):
                partial = path.with_suffix(f".{os.getpid()}.tmp")
                partial.write_text(serialize.dumps(value), encoding="utf-8")
                os.replace(partial, path)  # readers see the whole file or none
        except (OSError, TypeError):
            pass
    return value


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
