"""tgc, the Taskography compiler: planning domains in YAML and PDDL, compiled through one IR.

The Python API (tgc.api), imported on first use so that `import tgc` stays cheap:
`load_domain`, `load_problem`, `load_scene`, `bind_scene`, `to_pddl`, `to_up`, `scrub`, `plan`, `validate_plan`,
`sample`, `bench`, `report`; `Session`, a resident planner (tgc.session); and `TgcError`, the
error bad input raises."""

from __future__ import annotations

from typing import TYPE_CHECKING

__version__ = "0.1.0"
__all__ = [
    "Session",
    "TgcError",
    "bench",
    "bind_scene",
    "load_domain",
    "load_problem",
    "load_scene",
    "plan",
    "report",
    "sample",
    "scrub",
    "to_pddl",
    "to_up",
    "validate_plan",
]

if TYPE_CHECKING:
    from tgc.api import (
        bench,
        bind_scene,
        load_domain,
        load_problem,
        load_scene,
        plan,
        report,
        sample,
        scrub,
        to_pddl,
        to_up,
        validate_plan,
    )
    from tgc.errors import TgcError
    from tgc.session import Session


def __getattr__(name: str):
    if name == "TgcError":
        from tgc.errors import TgcError

        return TgcError
    if name == "Session":
        from tgc.session import Session

        return Session
    if name in __all__:
        from tgc import api

        return getattr(api, name)
    raise AttributeError(f"module 'tgc' has no attribute {name!r}")


def __dir__() -> list[str]:
    """What `dir(tgc)` and tab completion show: the API too, not only what is imported yet (PEP 562)."""
    return sorted({*globals(), *__all__} - {"TYPE_CHECKING", "annotations"})
