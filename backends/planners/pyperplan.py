"""pyperplan's searches and heuristics (the package up-pyperplan ships) on tgc's ground task.

pyperplan's own PDDL reader takes STRIPS with typing only, and its grounder is most of its run
on a Taskography problem (a SCRUBbed medium rearrangement(1) problem timed out at 60 s). pyperplan
is a library, so the child process grounds with tgc's grounder, prunes with h² as the SAS+ writer
does, and hands pyperplan's search a STRIPS `Task` of that: negative conditions become facts
that say a fluent is false, and conditional effects are split into one operator per case (up to
MAX_CASES per action). The search is pyperplan's own, unchanged.
"""

from __future__ import annotations

import importlib.util
import itertools
import logging
import sys

from tgc.backends.planners.child import UNSOLVABLE_EXIT, ChildPlanner, search_main

MAX_CASES = 64  # operators one ground action with conditional effects may become
ERROR_EXIT = 3


class Pyperplan(ChildPlanner):
    engine = "pyperplan (up-pyperplan) on tgc's grounding"
    module = __name__
    expansions_pattern = r"(\d+) Nodes expanded"

    def __init__(self, name: str, search: str, heuristic: str, optimal: bool):
        self.name, self.optimal = name, optimal
        self.arguments = (search, heuristic)

    def unavailable(self) -> str | None:
        return (
            None if importlib.util.find_spec("pyperplan") else "pyperplan is not installed (pip install up-pyperplan)"
        )


def _cases(action, negation: dict[int, int]):
    """(pre, add, delete) of each STRIPS operator the ground action becomes: one per choice of
    which conditional effects fire, each non-firing one by one of its literals being false."""
    base_pre = {*action.pre, *(negation[f] for f in action.pre_false)}
    choices = []
    for c in action.conditional:
        fires = ({*c.when, *(negation[f] for f in c.when_false)}, c)
        fails = [({negation[f]}, None) for f in c.when] + [({f}, None) for f in c.when_false]
        choices.append([fires, *fails])
    for choice in itertools.product(*choices):
        pre, add, delete = set(base_pre), set(action.add), set(action.delete)
        for condition, effect in choice:
            pre |= condition
            if effect is not None:
                add |= set(effect.add)
                delete |= set(effect.delete)
        delete -= add  # an atom both added and deleted ends up true, as in PDDL
        if any(negation.get(f) in pre for f in pre):  # a fluent both true and false
            continue
        yield (
            pre,
            add | {negation[f] for f in delete if f in negation},
            delete | {negation[f] for f in add if f in negation},
        )


def strips_task(grounded):
    """pyperplan's Task of a ground problem, its operators named as plan steps."""
    from pyperplan.task import Operator, Task

    negated = set(grounded.goal_false)
    for a in grounded.actions:
        negated.update(a.pre_false)
        for c in a.conditional:
            negated.update(c.when, c.when_false)
    count = len(grounded.fluents)
    negation = {f: count + i for i, f in enumerate(sorted(negated))}  # the fact "f is false"
    operators = []
    for a in grounded.actions:
        name = str(a)
        cases = list(itertools.islice(_cases(a, negation), MAX_CASES + 1))
        if len(cases) > MAX_CASES:
            raise ValueError(f"{name} has more than {MAX_CASES} cases of conditional effects")
        operators += [Operator(name, pre, add, delete) for pre, add, delete in cases]
    init = set(grounded.init) | {n for f, n in negation.items() if f not in grounded.init}
    goal = {*grounded.goal, *(negation[f] for f in grounded.goal_false)}
    return Task("tgc", set(range(count + len(negation))), frozenset(init), frozenset(goal), operators)


def _search(grounded, search: str, heuristic: str):
    from pyperplan.planner import HEURISTICS, SEARCHES

    from tgc.backends.sas import useful_actions

    if not grounded.goal_reachable or (grounded := useful_actions(grounded)) is None:
        return None, UNSOLVABLE_EXIT, "the goal is unreachable (relaxed reachability or h²)"
    try:
        task = strips_task(grounded)
    except ValueError as too_many:
        return None, ERROR_EXIT, f"pyperplan takes STRIPS: {too_many}; plan with a Fast Downward planner"
    print(f"pyperplan's task: {len(task.facts)} facts, {len(task.operators)} operators", flush=True)
    logging.basicConfig(level=logging.INFO, format="%(message)s", stream=sys.stdout)
    solution = SEARCHES[search](task, HEURISTICS[heuristic](task))
    if solution is None:
        return None, UNSOLVABLE_EXIT, "pyperplan's search found no plan (its searches are complete)"
    return [op.name for op in solution], 0, ""


if __name__ == "__main__":
    sys.exit(search_main(_search))
