"""Action costs for planners that do not read them: the problem without its costs, and the
check that an optimal planner's guarantee still holds without them."""

from __future__ import annotations

import dataclasses

from tgc import ir
from tgc.errors import TgcError


def costs_differ(domain: ir.Domain, problem: ir.Problem) -> bool:
    """The problem minimises total-cost and its actions do not all cost the same, so its
    cheapest plans need not be its shortest."""
    if not ir.judged_by_cost(domain, problem):
        return False
    costs = {a.cost if a.cost is not None else 0 for a in domain.actions}
    return len(costs) > 1 or any(isinstance(c, ir.FunctionTerm) for c in costs)


def drop_costs(domain: ir.Domain, problem: ir.Problem | None) -> tuple[ir.Domain, ir.Problem | None]:
    """The domain and problem with unit costs: what a planner that reads no costs is handed."""
    actions = tuple(dataclasses.replace(a, cost=None) for a in domain.actions)
    domain = dataclasses.replace(domain, actions=actions, functions=())
    return domain, None if problem is None else dataclasses.replace(problem, metric=False, function_values=())


def for_planner(engine, domain: ir.Domain, problem: ir.Problem) -> tuple[ir.Domain, ir.Problem, str]:
    """What `engine` is handed of a problem with costs, and a note where it ignores them: an
    optimal planner that minimises length only is refused, as its plan would not be optimal."""
    if engine.cost_aware or not ir.judged_by_cost(domain, problem):
        return domain, problem, ""
    if engine.optimal and costs_differ(domain, problem):
        raise TgcError(
            f"planner '{engine.name}' minimises plan length, not action cost, and this problem's actions "
            "cost different amounts",
            hint="plan with a cost-optimal planner (fd-opt-lmcut, symk), or a satisficing one",
        )
    note = f"{engine.name} reads no action costs: it planned with unit costs" if costs_differ(domain, problem) else ""
    return (*drop_costs(domain, problem), note)
