"""tgc's regression planner, as HSPr (Bonet & Geffner 1999): greedy best-first search backward
from the goal over tgc's ground actions, each regressed set of subgoals scored by h_add computed
once, forward, from the initial state; a set that holds two fluents of one mutex group (at most
one of which is ever true, `tgc.passes.ground.mutex_groups`) is never reached and is pruned, which
keeps regression out of impossible states.

A subgoal set is (fluents that must be true, fluents that must be false). An action regresses it
when it makes a subgoal true (or a false one false) and undoes none; its preconditions join the
set. Conditional effects are regressed where their conditions are single facts; an action whose
other conditional effects could undo a subgoal is not used (sound, and complete on the domains
tgc ships). The search runs in a child process (`python -m tgc.backends.planners.regression
DOMAIN PROBLEM`) under tgc's hard limits.
"""

from __future__ import annotations

import heapq
import itertools
import sys

from tgc.backends.planners.child import UNSOLVABLE_EXIT, ChildPlanner, search_main

GAVE_UP_EXIT = 12  # exhausted, but having passed over actions it cannot regress: no proof

Subgoals = tuple[frozenset[int], frozenset[int]]  # (must be true, must be false)


class Regression(ChildPlanner):
    engine = "tgc's HSPr: regression, h_add from the initial state, mutex pruning"
    module = "tgc.backends.planners.regression"

    def __init__(self, name: str):
        self.name, self.optimal, self.arguments = name, False, ()


def h_add(problem) -> list[float]:
    """The additive heuristic's cost of each fluent from the initial state (inf: unreachable)."""
    cost = [float("inf")] * len(problem.fluents)
    for f in problem.init:
        cost[f] = 0.0
    changed = True
    while changed:
        changed = False
        for a in problem.actions:
            before = sum(cost[f] for f in a.pre)
            if before == float("inf"):
                continue
            for effect in (a, *a.conditional):
                when = sum(cost[f] for f in getattr(effect, "when", ()))
                for f in effect.add:
                    if before + when + 1 < cost[f]:
                        cost[f] = before + when + 1
                        changed = True
    return cost


_PASSED_OVER = (frozenset(), frozenset())  # regress's answer where it cannot regress the action


def regress(action, goal: Subgoals) -> Subgoals | None:
    """The subgoals before `action` for `goal` after it; None where the action does not help or
    would undo a subgoal; _PASSED_OVER where a conditional effect would need a disjunction."""
    true, false = goal
    adds, deletes = set(action.add), set(action.delete) - set(action.add)
    needs_true, needs_false = set(action.pre), set(action.pre_false)
    made_true, made_false = adds & true, deletes & false
    for c in action.conditional:
        condition = (set(c.when), set(c.when_false))
        c_adds, c_deletes = set(c.add), set(c.delete) - set(c.add)
        undone = c_deletes & true or c_adds & false
        if (c_adds & true or c_deletes & false) and not undone:
            needs_true |= condition[0]
            needs_false |= condition[1]
            made_true |= c_adds & true
            made_false |= c_deletes & false
        elif undone:
            if len(condition[0]) + len(condition[1]) != 1:
                return _PASSED_OVER  # keeping it from firing needs a disjunction
            needs_false |= condition[0]
            needs_true |= condition[1]
    if not (made_true or made_false) or deletes & true or adds & false:
        return None
    before_true = (true - made_true) | needs_true
    before_false = (false - made_false) | needs_false
    if before_true & before_false:
        return None
    return frozenset(before_true), frozenset(before_false)


def search(problem) -> tuple[list[str] | None, bool]:
    """A plan by greedy best-first regression from the goal (or None), and whether the search
    was complete (no action passed over for a conditional effect it cannot regress)."""
    if not problem.goal_reachable:
        return None, True
    cost = h_add(problem)
    group_of: dict[int, list[int]] = {}
    from tgc.passes.ground import mutex_groups

    for index, group in enumerate(mutex_groups(problem)):
        for f in group:
            group_of.setdefault(f, []).append(index)

    def impossible(true: frozenset[int]) -> bool:
        seen: set[int] = set()
        for f in true:
            for g in group_of.get(f, ()):
                if g in seen:
                    return True
                seen.add(g)
        return False

    def holds_initially(goal: Subgoals) -> bool:
        return goal[0] <= problem.init and not goal[1] & problem.init

    complete = True
    start: Subgoals = (frozenset(problem.goal), frozenset(problem.goal_false))
    counter = itertools.count()
    frontier = [(sum(cost[f] for f in start[0]), next(counter), start)]
    parent: dict[Subgoals, tuple[Subgoals, object] | None] = {start: None}
    while frontier:
        _, _, goal = heapq.heappop(frontier)
        if holds_initially(goal):
            steps = []
            while parent[goal] is not None:
                after, action = parent[goal]
                steps.append(str(action))
                goal = after
            return steps, True  # regression found the plan from its first step to its last
        for action in problem.actions:
            before = regress(action, goal)
            if before is _PASSED_OVER:
                complete = False
                continue
            if before is None or before in parent or impossible(before[0]):
                continue
            h = sum(cost[f] for f in before[0])
            if h == float("inf"):
                continue
            parent[before] = (goal, action)
            heapq.heappush(frontier, (h, next(counter), before))
    return None, complete


def _search(grounded):
    plan, complete = search(grounded)
    if complete:
        return plan, UNSOLVABLE_EXIT, "regression exhausted the reachable subgoal sets: unsolvable"
    return plan, GAVE_UP_EXIT, "regression exhausted what it can regress; some conditional effects it cannot"


if __name__ == "__main__":
    sys.exit(search_main(_search))
