"""What every planner of tgc provides, and the result it hands back."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from tgc.backends.planners.runner import Run

STATUSES = ("solved", "timeout", "memout", "unsolvable", "error", "invalid")


@dataclass
class Result:
    status: str
    plan: str | None  # the plan in the usual text format, when the planner gave one
    wall: float
    expansions: int | None = None
    message: str = ""


class Planner:
    name: str
    engine: str
    optimal: bool
    needs_grounding = False  # True: it plans on tgc's ground task, which takes no disjunction over fluents
    cost_aware = False  # True: it reads action costs (an optimal one minimises them); else it gets none
    chooses_objects = False  # True: it plans on the IR itself (plan_ir), picking its own subproblems
    translates_ir = False  # True: it takes the IR itself (solve_ir) and translates it within its limits
    needs_model = False  # True: it runs a model of `tgc train` (with_model)

    @property
    def kind(self) -> str:
        return "optimal" if self.optimal else "satisficing"

    @property
    def accepts(self) -> str:
        """What of PDDL it plans on (tgc compiles the rest away, or refuses), for `tgc planners`."""
        reads = "ADL without fluent disjunctions" if self.needs_grounding else "ADL"
        if not self.cost_aware:
            costs = "costs refused" if self.optimal else "costs ignored"
        else:
            costs = "costs minimised" if self.optimal else "costs"
        return f"{reads}, {costs}"

    def prepare(self, domain, problem):
        """The domain and problem this planner is handed (a planner that reads less of PDDL
        compiles the rest away here); plans of the result are plans of the input."""
        return domain, problem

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
