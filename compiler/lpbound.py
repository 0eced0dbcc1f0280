"""An operator-counting lower bound (Pommerening, Röger, Helmert and Bonet 2014): the least cost of
operator counts Y ≥ 0 that hit every landmark LM-cut finds in the initial state (Σ over a
landmark's operators ≥ 1) and obey the state equation of every fact (what the operators may
produce, less what they surely consume, is at least what the goal asks beyond the initial state).
Each constraint holds for the counts of any plan, so the LP's optimum is at most the optimal
plan's cost; it is at least LM-cut's value (its cost partition is a solution of the dual), and
the state equation adds what LM-cut's delete relaxation loses: an agent that goes to a place
must leave it again to reach the next.

Read on tgc's SAS+ task (tgc.backends.sas), solved by HiGHS through scipy.
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass

INFINITY = math.inf


@dataclass
class Relaxation:
    """A SAS+ task's delete relaxation: its facts numbered, the initial ones, the goal's, and
    each operator's precondition and effect facts (an effect's condition dropped)."""

    facts: dict[tuple[int, int], int]
    init: set[int]
    goal: list[int]
    pre: list[list[int]]
    add: list[list[int]]


def delete_relaxation(task) -> Relaxation:
    """The relaxation of `task` (tgc.backends.sas.pruned_task's variables, state, goal and operators)."""
    facts: dict[tuple[int, int], int] = {}

    def fact(var: int, value: int) -> int:
        return facts.setdefault((var, value), len(facts))

    init = {fact(var, value) for var, value in enumerate(task.state)}
    goal = [fact(var, value) for var, value in sorted(task.goal)]
    pre = [[fact(v, x) for v, x in sorted(op.pre.items())] for op in task.operators]
    add = [sorted({fact(var, value) for _, var, value in op.effects}) for op in task.operators]
    return Relaxation(facts, init, goal, pre, add)


def operator_counting_bound(task, costs: list[int], deadline: float = INFINITY) -> int | None:
    """The LP bound of `task` (tgc.backends.sas.pruned_task's) with these operator costs,
    rounded up; None where the delete relaxation reaches no goal (no plan: the caller's search
    says so). LM-cut stops finding landmarks at `deadline` (time.perf_counter()): those found
    are landmarks still."""
    relaxed = delete_relaxation(task)
    cut = lm_cut(relaxed, costs, deadline)
    if cut is None:
        return None
    return _solve(task, relaxed, cut[0], costs, max(1.0, deadline - time.perf_counter()))


def lm_cut(relaxed: Relaxation, costs: list[int], deadline: float = INFINITY):
    """LM-cut's landmarks (sets of operators) of the delete relaxation from its initial facts,
    and its value (the sum of their costs): each round, h_max with the costs left, the cut
    between what the initial facts reach and the facts from which the goal is reached at no
    cost (along each operator's most costly precondition), its cheapest operator's cost taken
    off them all; until the goal costs nothing or `deadline`. None where h_max finds the goal
    unreachable."""
    count = len(relaxed.facts)
    top, goal_fact = count, count + 1  # a fact every operator's precondition holds, and the goal's
    pre = [p or [top] for p in relaxed.pre] + [relaxed.goal]
    add = [list(a) for a in relaxed.add] + [[goal_fact]]
    left = [float(c) for c in costs] + [0.0]
    achievers: list[list[int]] = [[] for _ in range(count + 2)]
    users: list[list[int]] = [[] for _ in range(count + 2)]
    for o, (p, a) in enumerate(zip(pre, add)):
        for f in a:
            achievers[f].append(o)
        for f in set(p):
            users[f].append(o)
    starts = [*relaxed.init, top]
    landmarks, value = [], 0.0
    while True:
        h, chosen = _h_max(count + 2, starts, pre, add, users, left)
        if h[goal_fact] == INFINITY:
            return None
        if h[goal_fact] == 0 or time.perf_counter() > deadline:
            return landmarks, value
        zone = {goal_fact}  # facts that reach the goal at zero cost, backwards along chosen preconditions
        stack = [goal_fact]
        while stack:
            f = stack.pop()
            for o in achievers[f]:
                p = chosen[o]
                if left[o] == 0 and p is not None and p not in zone:
                    zone.add(p)
                    stack.append(p)
        before = set(starts)  # what the initial facts reach without entering the zone
        stack = list(starts)
        cut: set[int] = set()
        while stack:
            f = stack.pop()
            for o in users[f]:
                if chosen[o] != f:
                    continue
                if any(g in zone for g in add[o]):
                    cut.add(o)
                    continue
                for g in add[o]:
                    if g not in before:
                        before.add(g)
                        stack.append(g)
        least = min(left[o] for o in cut)
        for o in cut:
            left[o] -= least
        value += least
        landmarks.append(sorted(o for o in cut if o < len(costs)))


def _h_max(count: int, starts, pre, add, users, cost):
    """h_max of every fact (a generalised Dijkstra), and each operator's precondition of the
    largest h_max (its choice in the justification graph; None where it is never applicable)."""
    h = [INFINITY] * count
    waiting = [len(set(p)) for p in pre]
    chosen: list[int | None] = [None] * len(pre)
    queue = [(0.0, f) for f in starts]
    for f in starts:
        h[f] = 0.0
    while queue:
        value, f = heapq.heappop(queue)
        if value > h[f]:
            continue
        for o in users[f]:
            waiting[o] -= 1
            if waiting[o]:
                continue
            chosen[o] = f  # the last of its preconditions to be reached has the largest h_max
            reached = value + cost[o]
            for g in add[o]:
                if reached < h[g]:
                    h[g] = reached
                    heapq.heappush(queue, (reached, g))
    return h, chosen


def _solve(task, relaxed: Relaxation, landmarks, costs, seconds: float) -> int | None:
    """The LP's optimum, rounded up (the costs are integers: so is any plan's); None where the
    solver finds no solution in `seconds`."""
    import numpy as np
    from scipy.optimize import linprog
    from scipy.sparse import coo_matrix

    rows, columns, values, lower = [], [], [], []

    def constraint(terms: dict[int, float], at_least: float) -> None:
        for o, v in terms.items():
            rows.append(len(lower))
            columns.append(o)
            values.append(v)
        lower.append(at_least)

    for landmark in landmarks:
        if landmark:
            constraint(dict.fromkeys(landmark, 1.0), 1.0)
    net: dict[int, dict[int, float]] = {f: {} for f in relaxed.facts.values()}
    for o, op in enumerate(task.operators):
        for condition, var, value in op.effects:
            net[relaxed.facts[(var, value)]][o] = 1.0  # it may make the fact true
            before = op.pre.get(var)
            if not condition and before is not None and before != value:
                net[relaxed.facts[(var, before)]][o] = -1.0  # it surely makes the fact it requires false
    wanted = set(relaxed.goal)
    for f, terms in net.items():
        need = (f in wanted) - (f in relaxed.init)
        if terms:  # need > 0 without terms: LM-cut found the goal unreachable already
            constraint(terms, float(need))
    if not lower:
        return 0
    matrix = coo_matrix((values, (rows, columns)), shape=(len(lower), len(task.operators))).tocsr()
    result = linprog(
        np.asarray(costs, dtype=float),
        A_ub=-matrix,
        b_ub=-np.asarray(lower),
        bounds=(0, None),
        method="highs",
        options={"time_limit": min(seconds, 1e6)},
    )
    if result.status != 0:  # infeasible (no counts fit: no plan, which the search proves), or stopped
        return None
    return math.ceil(result.fun - 1e-6)
