"""Where the built-in specs and templates are, in a source checkout and in an installed wheel.

The wheel puts specs/ and templates/ inside the package (tgc/specs, tgc/templates); a source
checkout or editable install keeps them beside compiler/. Both layouts are looked up here only.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def package_dir() -> Path:
    return _PACKAGE


def _data_dir(name: str) -> Path:
    for candidate in (_PACKAGE / name, _PACKAGE.parent / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"tgc is installed without its {name}/ folder (looked in {_PACKAGE})")


def specs_dir() -> Path:
    return _data_dir("specs")


def templates_dir() -> Path:
    return _data_dir("templates")


@lru_cache(maxsize=1)
def builtin_domains() -> dict[str, Path]:
    """Built-in domain specs by name (the file name without .yaml)."""
    return {p.stem: p for p in sorted((specs_dir() / "domains").glob("*.yaml"))}
