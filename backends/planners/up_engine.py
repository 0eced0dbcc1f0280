"""Planners reached through unified-planning's factory: LPG, ENHSP, Aries and Tamer by tgc
names, and any installed engine as `up:NAME` (`up:fast-downward`, `up:enhsp`, ...).

Each runs in a child process of its own (`python -m tgc.backends.planners.up_engine ENGINE
DOMAIN PROBLEM PLAN [TIMEOUT]`), so tgc's hard limits hold even for engines that ignore UP's
timeout (Tamer does; the others are handed it): the child reads tgc's PDDL with tgc's reader,
builds the UP problem from the IR and asks UP's factory for the engine by name.
"""

from __future__ import annotations

import functools
import importlib.util
import shutil
import sys
import warnings
from pathlib import Path

from tgc.backends.planners.base import Handed, Planner, Result, finish, limits_status
from tgc.backends.planners.runner import run_limited
from tgc.ir.features import ALL

# what of tgc's features each kind of UP's problem kinds says an engine takes (derived predicates
# are inlined in the UP problem tgc builds; disjunctions over fluents are disjunctive conditions)
UP_KINDS = {
    ":negative-preconditions": ("NEGATIVE_CONDITIONS",),
    ":disjunctive-preconditions": ("DISJUNCTIVE_CONDITIONS",),
    ":equality": ("EQUALITIES",),
    ":existential-preconditions": ("EXISTENTIAL_CONDITIONS",),
    ":universal-preconditions": ("UNIVERSAL_CONDITIONS",),
    ":conditional-effects": ("CONDITIONAL_EFFECTS", "FORALL_EFFECTS"),
}


CHECKED_KINDS = {"HIERARCHICAL_TYPING", *(kind for kinds in UP_KINDS.values() for kind in kinds)}


class UpEngine(Planner):
    one_namespace = True  # unified-planning's names

    def __init__(
        self,
        name: str,
        engine: str,
        package: str,
        optimal: bool = False,
        needs: str | None = None,
        imports: str | None = None,
    ):
        self.name, self.up_name, self.package, self.optimal, self.needs = name, engine, package, optimal, needs
        self.imports = imports  # a module the engine's package imports that may be missing
        self.engine = f"{engine} through unified-planning ({package.replace('_', '-')})"

    @classmethod
    def from_factory(cls, up_name: str) -> "UpEngine":
        """`up:NAME`: an engine of UP's factory, optimal and cost-aware as the engine says."""
        from unified_planning.engines import OptimalityGuarantee

        engine = installed_engines()[up_name]
        found = cls(f"up:{up_name}", up_name, engine.__module__.split(".")[0])
        found.engine = f"{up_name} through unified-planning ({engine.__name__})"
        found.optimal = bool(engine.satisfies(OptimalityGuarantee.SOLVED_OPTIMALLY))
        found.cost_aware = "ACTIONS_COST" in engine.supported_kind().features
        return found

    def declared(self) -> bool:
        return self.unavailable() is None

    def factory_engine(self):
        """The engine's class in UP's factory."""
        return installed_engines()[self.up_name]

    @functools.cached_property
    def flat_types_only(self) -> bool:
        return (
            self.unavailable() is None and "HIERARCHICAL_TYPING" not in self.factory_engine().supported_kind().features
        )

    @functools.cached_property
    def takes(self) -> frozenset[str]:
        """What the engine's `supported_kind` says it takes (nothing where it does not import)."""
        if self.unavailable() is not None:
            return frozenset()
        kind = set(self.factory_engine().supported_kind().features)
        return ALL - {feature for feature, needed in UP_KINDS.items() if not kind.issuperset(needed)}

    def prepare(self, domain, problem) -> Handed:
        """As every planner's, then UP's own check: the UP problem's kind is one the engine
        supports (its typing, say), else a TgcError before the engine's process starts."""
        from tgc.backends.up import to_up
        from tgc.errors import TgcError

        handed = super().prepare(domain, problem)
        kind = to_up(handed.domain, handed.problem).kind
        engine = self.factory_engine()
        # engines under-claim how costs may be written (UP's fast-downward-opt solves static real
        # costs it does not claim): what is checked is the typing, conditions and effects
        lacking = sorted((set(kind.features) - set(engine.supported_kind().features)) & CHECKED_KINDS)
        if lacking:
            raise TgcError(
                f"planner '{self.name}' does not support this problem: the engine's supported_kind lacks "
                + ", ".join(lacking),
                hint="plan with fd-lama-first, or with another engine of `tgc planners`",
            )
        return handed

    def unavailable(self) -> str | None:
        if importlib.util.find_spec(self.package) is None:
            return f"{self.package.replace('_', '-')} is not installed (pip install 'tgc[up-engines]')"
        if self.imports and importlib.util.find_spec(self.imports) is None:
            return (
                f"{self.package.replace('_', '-')} imports {self.imports}, which this Python lacks "
                "(setuptools 81 and newer no longer ship pkg_resources)"
            )
        if self.needs and shutil.which(self.needs) is None:
            return f"it needs `{self.needs}` on PATH"
        if self.up_name not in installed_engines():
            return f"unified-planning's factory has no engine '{self.up_name}' here"
        return None

    def solve(self, domain: Path, problem: Path, workdir: Path, timeout: float | None, memory_mb: int | None) -> Result:
        plan = workdir / "plan"
        command = [sys.executable, "-m", __name__, self.up_name, str(domain), str(problem), str(plan)]
        if timeout is not None:
            command.append(str(timeout))
        run = run_limited(command, workdir, timeout, memory_mb)
        status = limits_status(run, memory_mb)
        reported = run.stdout.strip().splitlines()[-1] if run.stdout.strip() else ""
        if status is None:
            status = reported if reported in ("solved", "unsolvable", "timeout", "memout") else "error"
        text = plan.read_text() if status == "solved" and plan.is_file() else None
        return finish(run, status, text, [])


@functools.cache
def installed_engines() -> dict:
    """UP's one-shot planners that import here, by factory name (tgc's own left out)."""
    from unified_planning.engines.mixins import OneshotPlannerMixin
    from unified_planning.shortcuts import get_environment

    factory = get_environment().factory
    engines = {name: factory.engine(name) for name in factory.engines if not name.startswith("tgc-")}
    return {name: engine for name, engine in engines.items() if issubclass(engine, OneshotPlannerMixin)}


def _child(engine: str, domain_file: str, problem_file: str, plan_file: str, timeout: str | None = None) -> None:
    from unified_planning.shortcuts import OneshotPlanner, get_environment

    from tgc.backends.up import to_up
    from tgc.loading import load_domain, load_problem

    get_environment().credits_stream = None
    domain = load_domain(domain_file)
    up_problem = to_up(domain, load_problem(problem_file, domain))
    with OneshotPlanner(name=engine) as planner, warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*does not support timeout.*")  # tgc's limit holds
        result = planner.solve(up_problem, timeout=float(timeout) if timeout else None)
    name = result.status.name
    if result.plan is not None and name.startswith("SOLVED"):
        lines = [f"({a.action.name} {' '.join(str(p) for p in a.actual_parameters)})" for a in result.plan.actions]
        Path(plan_file).write_text("\n".join(lines) + "\n")
        print("solved")
    elif name.startswith("UNSOLVABLE"):
        print("unsolvable")
    else:
        print({"TIMEOUT": "timeout", "MEMOUT": "memout"}.get(name, f"error: {name}"))


if __name__ == "__main__":
    _child(*sys.argv[1:6])
