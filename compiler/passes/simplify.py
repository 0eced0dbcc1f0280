"""TRUE and FALSE folded out of every condition of a domain and problem (`ir.simplified`): what a
planner is handed, as some readers (LAPKT's) fail on `(imply (and) (and))` or a negated `(and)`."""

from __future__ import annotations

import dataclasses

from tgc import ir


def simplify(domain: ir.Domain, problem: ir.Problem) -> tuple[ir.Domain, ir.Problem]:
    def effect(e):
        if isinstance(e, ir.When):
            return dataclasses.replace(e, condition=ir.simplified(e.condition), effects=tuple(map(effect, e.effects)))
        if isinstance(e, ir.ForallEffect):
            return dataclasses.replace(e, effects=tuple(map(effect, e.effects)))
        return e

    actions = tuple(
        dataclasses.replace(a, precondition=ir.simplified(a.precondition), effects=tuple(map(effect, a.effects)))
        for a in domain.actions
    )
    derived = tuple(dataclasses.replace(d, body=ir.simplified(d.body)) for d in domain.derived)
    if actions != domain.actions or derived != domain.derived:
        domain = dataclasses.replace(domain, actions=actions, derived=derived)
    goal = ir.simplified(problem.goal)
    return domain, problem if goal == problem.goal else dataclasses.replace(problem, goal=goal)
