"""What every planner of tgc provides, and the result it hands back."""

from __future__ import annotations

import dataclasses
import logging
import re
from dataclasses import dataclass, field
from pathlib import Path

from tgc.backends.planners.runner import Run
from tgc.ir.features import ALL, NEGATIVE_GOALS, describe, features

log = logging.getLogger(__name__)

NO_PLAN_AFTER_SCRUB = "no-plan-after-scrub"  # SCRUB's problem had none, the full one is undecided
STATUSES = ("solved", "timeout", "memout", "unsolvable", NO_PLAN_AFTER_SCRUB, "error", "invalid")


@dataclass
class Result:
    status: str
    plan: str | None  # the plan in the usual text format, when the planner gave one
    wall: float
    expansions: int | None = None
    message: str = ""


@dataclass(frozen=True)
class Handed:
    """What a planner is handed of a problem: the domain and problem in the features it takes,
    which features tgc compiled away for it, and the way back from its plans' names."""

    domain: object
    problem: object
    compiled: frozenset[str] = frozenset()
    objects: dict[str, str] = field(default_factory=dict)  # a name the planner saw → the problem's

    def restore(self, steps: list) -> list:
        """Plan steps of the handed problem as steps of the input: STRIPS cases (`NAME--caseK`)
        are their action, renamed objects their own names."""
        if not self.compiled and not self.objects:
            return steps
        from tgc.passes.strips import GOAL_ACTION

        actions = [re.sub(r"--case\d+$", "", s.action) for s in steps]
        return [
            dataclasses.replace(s, action=action, args=tuple(self.objects.get(a, a) for a in s.args))
            for s, action in zip(steps, actions)
            if action != GOAL_ACTION
        ]

    @property
    def note(self) -> str:
        return f"it takes no {describe(self.compiled)}: tgc compiled them away" if self.compiled else ""


class Planner:
    name: str
    engine: str
    optimal: bool
    # the features of PDDL it reads as given (tgc.ir.features; costs are costs.py's); tgc compiles
    # the rest away for it (STRIPS: derived predicates inlined, quantifiers expanded, one action per
    # case of disjunctions and conditional effects), or refuses the problem where that fails
    takes: frozenset[str] = ALL
    one_namespace = False  # True: its reader takes an object named like a type for a second definition
    flat_types_only = False  # True: it refuses a type below another than `object`
    cost_aware = False  # True: it reads action costs (an optimal one minimises them); else it gets none
    chooses_objects = False  # True: it plans on the IR itself (plan_ir), picking its own subproblems
    translates_ir = False  # True: it takes the IR itself (solve_ir) and translates it within its limits
    needs_model = False  # True: it runs a model of `tgc train` (with_model)

    @property
    def kind(self) -> str:
        return "optimal" if self.optimal else "satisficing"

    @property
    def accepts(self) -> str:
        """What of PDDL it plans on, in one line for `tgc planners`."""
        if self.unavailable() is not None:
            return "-"
        said = self.capabilities()
        away = f" ({said['compiled']} compiled away)" if said["compiled"] != "-" else ""
        flat = "; flat types only" if self.flat_types_only else ""
        return f"ADL{away}{flat}, costs {said['costs']}"

    def declared(self) -> bool:
        """Whether what it takes is known on this machine (a UP engine's, only where it imports):
        what docs/planners.md's table shows does not depend on whether it runs here."""
        return True

    def capabilities(self) -> dict[str, str]:
        """What it reads as given, what tgc compiles away for it, what is refused, and what it
        does with costs: the columns of docs/planners.md's table, from the declarations
        `prepare` and `tgc.passes.costs` check."""
        from tgc.passes.strips import MAX_CASES

        away = ALL - self.takes - {":action-costs"}
        refused = ["recursive derived predicates"] if ":derived-predicates" in away else []  # no finite inlining
        if away:
            refused.append(f"actions of more than {MAX_CASES} STRIPS cases")
        if self.flat_types_only:
            refused.append("types below types")
        if not self.cost_aware:
            costs = "refused where they differ (it minimises length)" if self.optimal else "ignored"
        else:
            costs = "minimised" if self.optimal else "searched on"
        return {
            "given": "all" if not away else "all others",
            "compiled": describe(away) or "-",
            "refused": ", ".join(refused) or "-",
            "costs": costs,
        }

    def prepare(self, domain, problem) -> Handed:
        """What this planner is handed of `domain` and `problem`: as they are where it takes all
        they use, else with the rest compiled away, and objects named apart where its reader
        needs that (plans of the result are plans of the input, once `Handed.restore`d); a
        TgcError naming the feature where that cannot be done."""
        handed = self._compiled(domain, problem)
        if not self.one_namespace:
            return handed
        from tgc.passes.names_apart import names_apart

        apart_domain, apart_problem, objects = names_apart(handed.domain, handed.problem)
        return dataclasses.replace(handed, domain=apart_domain, problem=apart_problem, objects=objects)

    def _compiled(self, domain, problem) -> Handed:
        from tgc.passes.simplify import simplify

        domain, problem = simplify(domain, problem)
        missing = features(domain, problem) - self.takes - {":action-costs"}
        if not missing:
            return Handed(domain, problem)
        from tgc.errors import TgcError
        from tgc.passes.inline_derived import inline_derived
        from tgc.passes.strips import to_strips

        try:
            if missing == {":derived-predicates"}:  # inlined, they may be all it needs
                inlined = inline_derived(domain, problem)
                if not features(*inlined) - self.takes - {":action-costs"}:
                    log.info("%s: derived predicates inlined", self.name)
                    return Handed(*inlined, frozenset(missing))
            positive_goal = NEGATIVE_GOALS not in self.takes
            compiled_domain, compiled_problem = to_strips(
                domain, problem, goal_action=True, keep=self.takes, positive_goal=positive_goal
            )
        except TgcError as cannot:
            takers = [p.name for p in _planners() if missing <= p.takes and p.unavailable() is None]
            raise TgcError(
                f"planner '{self.name}' does not take {describe(missing)}, and they cannot be compiled away for "
                f"this problem: {cannot.message}",
                cannot.span,
                f"plan with {', '.join(takers[:4])}, which take{'s' if len(takers) == 1 else ''} them"
                if takers
                else "no planner here takes them",
            ) from None
        log.info(
            "%s: %s compiled away (STRIPS: %d actions)", self.name, describe(missing), len(compiled_domain.actions)
        )
        return Handed(compiled_domain, compiled_problem, frozenset(missing))

    def unavailable(self) -> str | None:
        """None when the planner runs on this machine, else why not."""
        raise NotImplementedError

    def solve(self, domain: Path, problem: Path, workdir: Path, timeout: float | None, memory_mb: int | None) -> Result:
        raise NotImplementedError

    def solve_ir(self, domain, problem, workdir: Path, timeout: float | None, memory_mb: int | None) -> Result:
        raise NotImplementedError

    def with_model(self, domain, model_path) -> "Planner":
        """This planner running the model at `model_path`, checked against `domain`."""
        raise NotImplementedError

    def plan_ir(self, domain, problem, timeout, memory_mb, model, start):
        """For planners that choose their own objects: the PlanReport of planning `problem`."""
        raise NotImplementedError


def _planners() -> list["Planner"]:
    from tgc.backends.planners import PLANNERS

    return list(PLANNERS.values())


def finish(run: Run, status: str, plan: str | None, expansions: list[str]) -> Result:
    """The result of a run: its plan where it solved the problem (or an anytime search's best
    at the timeout), the last expansion count it logged, and its output's tail when it failed."""
    keep = status == "solved" or (status == "timeout" and plan is not None)
    return Result(
        status,
        plan if keep else None,
        run.wall,
        int(expansions[-1]) if expansions else None,
        run.tail() if status == "error" else "",
    )


def limits_status(run: Run, memory_mb: int | None) -> str | None:
    """'timeout' or 'memout' when a hard limit ended the run, else None."""
    if run.timed_out:
        return "timeout"
    text = run.stderr + run.stdout
    if memory_mb and ("MemoryError" in text or "std::bad_alloc" in text or "memory limit" in text.lower()):
        return "memout"
    return None
