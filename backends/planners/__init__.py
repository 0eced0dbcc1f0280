"""Planners tgc runs, by name. Each is a `Planner` (base.py): it says whether it runs on this
machine and solves a PDDL domain and problem under hard time and memory limits."""

from __future__ import annotations

import importlib.util

from tgc.backends.planners.base import STATUSES, Planner, Result
from tgc.backends.planners.fast_downward import FastDownward
from tgc.backends.planners.lapkt import Bfws
from tgc.backends.planners.learned import LEARNED
from tgc.backends.planners.mcts import Mcts
from tgc.backends.planners.not_distributed import NotDistributed
from tgc.backends.planners.policy import RelationalPolicy
from tgc.backends.planners.portfolio import Portfolio
from tgc.backends.planners.pyperplan import Pyperplan
from tgc.backends.planners.regression import Regression
from tgc.backends.planners.sat import SatPlanner
from tgc.backends.planners.up_engine import UpEngine
from tgc.errors import TgcError, did_you_mean
from tgc.ir.features import ALL, COMPLEX_GOALS, FLUENT_DISJUNCTIONS

LMCUT_TAKES = (
    ALL
    - {":conditional-effects", ":universal-preconditions", ":derived-predicates"}
    - {
        FLUENT_DISJUNCTIONS,
        COMPLEX_GOALS,
    }
)
FF_SEARCH = (
    "iterated([ehc(ff(), preferred=[ff()]), lazy_greedy([ff()], preferred=[ff()])], "
    "continue_on_solve=false, pass_bound=false, repeat_last=false)"
)
PLANNERS: dict[str, Planner] = {
    p.name: p
    for p in (
        FastDownward("fd-lama-first", ["--alias", "lama-first"], optimal=False),
        FastDownward("fd-lama", ["--alias", "lama"], optimal=False, anytime=True),
        # LM-cut takes no conditional effects, nor the axioms Fast Downward's translator makes of
        # universal conditions, derived predicates and goals that are not conjunctions where it,
        # not tgc, translates (tgc's grounder declines disjunctions over fluents)
        FastDownward("fd-opt-lmcut", ["--alias", "seq-opt-lmcut"], optimal=True, takes=LMCUT_TAKES),
        FastDownward("symk", ["--search", "sym_bd()"], optimal=True, wheel="up-symk"),
        # FF (Hoffmann & Nebel 2001) from Fast Downward's parts: enforced hill-climbing on h_FF with
        # helpful actions, and where it fails, complete greedy best-first search, as FF does
        FastDownward("ff", ["--search", FF_SEARCH], optimal=False),
        Pyperplan("pyperplan-gbfs-hff", "gbf", "hff", optimal=False),
        Pyperplan("pyperplan-astar-hmax", "astar", "hmax", optimal=True),
        Bfws("bfws", "DUAL-BFWS"),
        Bfws("bfws-f5", "BFWS-f5"),
        SatPlanner("sat", "sequential", optimal=True),
        SatPlanner("sat-exists-step", "exists-step", optimal=False),
        Regression("regression"),
        Mcts("mcts"),
        UpEngine("lpg", "lpg", "up_lpg", imports="pkg_resources"),
        UpEngine("enhsp", "enhsp", "up_enhsp", needs="java"),
        UpEngine("aries", "aries", "up_aries"),
        UpEngine("tamer", "tamer", "up_tamer"),
        *LEARNED,
        RelationalPolicy("relational-policy"),
        # fd-lama's anytime search and BFWS, one per core: the best plan either has at the limit
        Portfolio("portfolio", ("fd-lama", "bfws")),
        NotDistributed("cerberus", "Cerberus (IPC 2018)", optimal=False),
        NotDistributed("decstar", "DecStar (IPC 2018, satisficing)", optimal=False),
        NotDistributed("decstar-opt", "DecStar (IPC 2018, optimal)", optimal=True),
        NotDistributed("delfi", "Delfi (IPC 2018)", optimal=True),
    )
}


UP_PREFIX = "up:"  # up:NAME: the engine NAME of unified-planning's factory


def planner(name: str) -> Planner:
    if name.startswith(UP_PREFIX):
        return _up_planner(name[len(UP_PREFIX) :])
    if name not in PLANNERS:
        raise TgcError(f"unknown planner '{name}'", hint=did_you_mean(name, PLANNERS) or "see `tgc planners`")
    found = PLANNERS[name]
    reason = found.unavailable()
    if reason:
        raise TgcError(f"planner '{name}' does not run here: {reason}")
    return found


def _up_planner(up_name: str) -> Planner:
    if importlib.util.find_spec("unified_planning") is None:
        raise TgcError("up: planners need unified-planning (pip install unified-planning)")
    from tgc.backends.planners.up_engine import installed_engines

    engines = installed_engines()
    if up_name not in engines:
        raise TgcError(
            f"unified-planning has no one-shot planner '{up_name}' here",
            hint=did_you_mean(up_name, engines) or "see `tgc planners` for the installed ones",
        )
    return UpEngine.from_factory(up_name)


def planners_table() -> str:
    """docs/planners.md's table of what each planner takes (tests/test_capabilities.py checks
    the page holds exactly this)."""
    rows = [
        "| planner | kind | reads as given | compiled away for it | refused | action costs |",
        "|---|---|---|---|---|---|",
    ]
    for p in PLANNERS.values():
        if not p.declared():
            rows.append(f"| `{p.name}` | {p.kind} | - | - | - | - (not installed: `tgc planners` says why) |")
            continue
        said = p.capabilities()
        rows.append(
            f"| `{p.name}` | {p.kind} | {said['given']} | {said['compiled']} | {said['refused']} | {said['costs']} |"
        )
    return "\n".join(rows) + "\n"


__all__ = ["PLANNERS", "STATUSES", "Planner", "Result", "planner", "planners_table"]
