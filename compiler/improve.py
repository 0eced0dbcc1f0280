"""Plan improvement on tgc's ground task: a plan found fast, made short.

Two classical post-processing steps, repeated while they help and time is left:
- plan-neighbourhood graph search (Nakhost & Müller, ICAPS 2010): a cheapest-path search from the
  initial state over the states the plan visits and every state within `depth` steps of them,
  so detours, cycles and roundabout routes the first search took are cut wherever a shortcut
  lies that near the plan; depth grows while time is left and nothing shorter is found;
- greedy action elimination (Fink & Yang 1992, as Nakhost & Müller combine them): drop a step and
  the later steps that no longer apply, keep the rest where it still reaches the goal.

States are Python ints (one bit per ground fluent), so applying an action is two mask
operations. The result is a plan of the same ground task, never longer or costlier, and the
caller validates it on the full problem as every plan.
"""

from __future__ import annotations

import heapq
import itertools
import time
from collections import defaultdict
from dataclasses import dataclass

from tgc.passes.ground import GroundAction, GroundProblem

MAX_DEPTH = 4
MAX_STATES = 300_000  # states one neighbourhood search may hold (~100 MB): past it, the plan stays


@dataclass(frozen=True)
class _Op:
    action: GroundAction
    pre: int
    pre_false: int
    add: int
    delete: int  # deletes that do not also add (add wins, as in PDDL)
    conditional: tuple[tuple[int, int, int, int], ...]
    cost: int


def _mask(fluents) -> int:
    return sum(1 << f for f in set(fluents))


class _Task:
    def __init__(self, grounded: GroundProblem):
        self.ops: dict[tuple, _Op] = {}
        self.by_fact: dict[int, list[_Op]] = defaultdict(list)  # by the lowest precondition fluent
        self.free: list[_Op] = []  # no positive precondition
        for a in grounded.actions:
            add = _mask(a.add)
            conditional = tuple(
                (_mask(c.when), _mask(c.when_false), _mask(c.add), _mask(c.delete) & ~_mask(c.add))
                for c in a.conditional
            )
            cost = a.cost if grounded.metric else 1
            op = _Op(a, _mask(a.pre), _mask(a.pre_false), add, _mask(a.delete) & ~add, conditional, cost)
            self.ops[(a.name, a.args)] = op
            (self.by_fact[min(a.pre)] if a.pre else self.free).append(op)
        self.init = _mask(grounded.init)
        self.goal, self.goal_false = _mask(grounded.goal), _mask(grounded.goal_false)

    def applies(self, op: _Op, state: int) -> bool:
        return state & op.pre == op.pre and not state & op.pre_false

    def apply(self, op: _Op, state: int) -> int:
        add, delete = op.add, op.delete
        for when, when_false, c_add, c_delete in op.conditional:
            if state & when == when and not state & when_false:
                add, delete = add | c_add, delete | c_delete
        return (state & ~(delete & ~add)) | add

    def is_goal(self, state: int) -> bool:
        return state & self.goal == self.goal and not state & self.goal_false

    def successors(self, state: int):
        rest = state
        while rest:
            low = rest & -rest
            for op in self.by_fact.get(low.bit_length() - 1, ()):
                if self.applies(op, state):
                    yield op, self.apply(op, state)
            rest ^= low
        for op in self.free:
            if self.applies(op, state):
                yield op, self.apply(op, state)

    def run(self, plan: list[_Op]) -> list[int] | None:
        """The states the plan visits, or None where a step does not apply."""
        states = [self.init]
        for op in plan:
            if not self.applies(op, states[-1]):
                return None
            states.append(self.apply(op, states[-1]))
        return states


def _cost(plan: list[_Op]) -> int:
    return sum(op.cost for op in plan)


def _neighbourhood(task: _Task, states: list[int], depth: int, deadline: float) -> list[_Op] | None:
    """The cheapest plan through the plan's states and those within `depth` steps of them
    (uniform-cost search, stopping at the first goal state taken off the queue); None when
    the deadline passes or MAX_STATES are held first."""
    near = dict.fromkeys(states, 0)  # steps from the plan's states
    best = {task.init: 0}
    parent: dict[int, tuple[int, _Op]] = {}
    tie = itertools.count()
    queue = [(0, next(tie), task.init)]
    while queue:
        g, _, state = heapq.heappop(queue)
        if g > best[state]:
            continue
        if task.is_goal(state):
            plan = []
            while state in parent:
                state, op = parent[state]
                plan.append(op)
            return plan[::-1]
        if time.perf_counter() > deadline or len(best) > MAX_STATES:
            return None
        distance = near[state]
        if distance >= depth:
            continue
        for op, successor in task.successors(state):
            near[successor] = min(near.get(successor, depth), distance + 1)
            cost = g + op.cost
            if cost < best.get(successor, cost + 1):
                best[successor] = cost
                parent[successor] = (state, op)
                heapq.heappush(queue, (cost, next(tie), successor))
    return None


def _eliminate(task: _Task, plan: list[_Op]) -> list[_Op]:
    """Greedy action elimination: each step in turn is dropped with the later steps that no
    longer apply, wherever what remains still reaches the goal at a lower cost."""
    i = 0
    while i < len(plan):
        states = task.run(plan)
        state, kept = states[i], plan[:i]
        for op in plan[i + 1 :]:
            if task.applies(op, state):
                state = task.apply(op, state)
                kept.append(op)
        if task.is_goal(state) and _cost(kept) < _cost(plan):
            plan = kept
        else:
            i += 1
    return plan


def improve(grounded: GroundProblem, steps: list[tuple[str, tuple[str, ...]]], deadline: float) -> list[tuple] | None:
    """A plan of `grounded` no costlier than `steps` ((action, args) pairs, a plan of it),
    improved until `deadline` (perf_counter seconds) or until the neighbourhood search finds
    nothing shorter at MAX_DEPTH; None where the steps are not a plan of this ground task."""
    task = _Task(grounded)
    plan = [task.ops[step] for step in steps if step in task.ops]  # the rest change nothing
    states = task.run(plan)
    if states is None or not task.is_goal(states[-1]):
        return None
    depth = 1
    while depth <= MAX_DEPTH and time.perf_counter() < deadline:
        found = _neighbourhood(task, states, depth, deadline)
        if found is None:
            break
        found = _eliminate(task, found)
        if _cost(found) < _cost(plan):
            plan, states = found, task.run(found)
        else:
            depth += 1
    return [(op.action.name, op.action.args) for op in plan]
