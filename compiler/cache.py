"""A per-user cache of compiled built-in domains.

Reading a built-in spec (YAML, ~140 expression parses, checks) takes ~40 ms and its imports as
much again, on every `tgc plan`; a benchmark runs thousands. The compiled IR is pickled under
$XDG_CACHE_HOME/tgc (or ~/.cache/tgc), keyed by the spec's parameters and a fingerprint of
tgc's own files (code and specs: size and mtime), so any edit or upgrade misses the cache.
TGC_CACHE=0 turns it off; a cache that cannot be read or written is skipped silently, as if
it were empty.
"""

from __future__ import annotations

import hashlib
import os
import pickle
from collections.abc import Callable
from functools import lru_cache
from pathlib import Path
from typing import TypeVar

from tgc import __version__
from tgc.resources import package_dir, specs_dir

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


def cached(kind: str, key: str, build: Callable[[], T]) -> T:
    """`build()`, or what it returned last time for the same kind, key and tgc files."""
    folder = cache_dir()
    if folder is None:
        return build()
    name = hashlib.sha256(f"{_fingerprint()}\n{kind}\n{key}".encode()).hexdigest()[:32]
    path = folder / f"{kind}-{name}.pickle"
    try:
        return pickle.loads(path.read_bytes())
    except Exception:  # missing, truncated or from another layout: build it again
        pass
    value = build()
    try:
        folder.mkdir(parents=True, exist_ok=True, mode=0o700)
        partial = path.with_suffix(f".{os.getpid()}.tmp")
        partial.write_bytes(pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL))
        os.replace(partial, path)  # readers see the whole file or none
    except OSError:
        pass
    return value
