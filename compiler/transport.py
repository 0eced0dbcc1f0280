"""The moving part of a SAS+ task, its roads, and the transport bound they give.

A task's moving part is an agent's position: the variables that only moves change, where the
moves read nothing else (a robot's room, place and location). Every other operator then happens
at positions, and between two of them a plan's moves cost at least the cheapest route: the
roads. benchmarks/direct_delivery.py searches over them; `transport_bound` bounds the optimum by
them.

The transport bound, for tasks where one variable (a hand) holds the objects a goal asks to move,
one at a time. Each misplaced object must be picked up where it lies (the first operator to set
the hand to it, which finds the object as it started) and put down by an operator that makes its
goal true. While the hand holds the object the agent walks; put down on the way, it is picked up
again where it was put, so those walks join into one from where it lay to where its goal is put:
at least the cheapest route between the two. The hand holds one object at a time, so these walks
are apart, and what the agent walks besides them is a flow from its start and each goal put to
each first pick and its end: at least the cheapest assignment of the one to the other (the
Hungarian method). The bound is the sum, with the cheapest pick and put of each object: sound
for any plan, putting down on the way included, and on rearrangement within a few steps of the
optimum where the state equation and landmarks see only the picks and puts, not the carrying.
"""

from __future__ import annotations

import heapq
import itertools
from collections import defaultdict

UNREACHABLE = 10**9  # an assignment's cost where no route exists
HELD_CHOICES = 64  # of the ways to choose, per goal, which fact its puts read says its object is held


def moving_part(operators) -> set[int] | None:
    """The variables of the effect component (variables that operators change together) that
    has the most operators, of those whose operators read only it and have no conditional
    effects; None where no component of two or more operators is such."""
    parent: dict[int, int] = {}

    def root(var: int) -> int:
        while parent.setdefault(var, var) != var:
            var = parent[var]
        return var

    for op in operators:
        changed = [var for _, var, _ in op.effects]
        for var in changed[1:]:
            parent[root(var)] = root(changed[0])
    members = defaultdict(list)  # an operator's effects all lie in one component
    for op in operators:
        members[root(op.effects[0][1])].append(op)

    def moves_alone(component: int, ops: list) -> bool:
        return len(ops) > 1 and all(
            all(root(var) == component for var in op.pre) and not any(c for c, _, _ in op.effects) for op in ops
        )

    moving = [ops for component, ops in members.items() if moves_alone(component, ops)]
    if not moving:
        return None
    return {var for op in max(moving, key=len) for _, var, _ in op.effects}


class Roads:
    """The positions (values of the moving part's variables, in `order`) the moves reach from
    the initial state, the moves between them, and the cheapest routes, found once per source."""

    def __init__(self, task, costs: list[int], position: set[int]):
        self.order = sorted(position)
        self.moves = [i for i, op in enumerate(task.operators) if {var for _, var, _ in op.effects} <= position]
        self.start = tuple(task.state[var] for var in self.order)
        self._operators = task.operators
        self.graph: dict[tuple, list[tuple[tuple, int]]] = {}
        frontier = [self.start]
        while frontier:
            at = frontier.pop()
            if at not in self.graph:
                self.graph[at] = [(to, costs[i]) for i in self.moves if (to := self.after(i, at)) is not None]
                frontier += [to for to, _ in self.graph[at] if to not in self.graph]
        self._routes: dict[tuple, dict[tuple, int]] = {}
        self._sites: dict[int, list[tuple]] = {}

    def after(self, i: int, at: tuple) -> tuple | None:
        """Where operator `i` leaves the agent from position `at`; None where it does not apply."""
        values = dict(zip(self.order, at))
        if any(values[var] != value for var, value in self._operators[i].pre.items() if var in values):
            return None
        values.update((var, value) for _, var, value in self._operators[i].effects if var in values)
        return tuple(values[var] for var in self.order)

    def sites(self, i: int) -> list[tuple]:
        """The positions where operator `i` (not a move) applies."""
        if i not in self._sites:
            self._sites[i] = [at for at in self.graph if self.after(i, at) == at]
        return self._sites[i]

    def route(self, source: tuple) -> dict[tuple, int]:
        """The cheapest routes' costs from `source` to every position it reaches (Dijkstra)."""
        if source not in self._routes:
            dist, heap = {source: 0}, [(0, source)]
            while heap:
                d, at = heapq.heappop(heap)
                if d == dist[at]:
                    for to, c in self.graph[at]:
                        if d + c < dist.get(to, d + c + 1):
                            dist[to] = d + c
                            heapq.heappush(heap, (d + c, to))
            self._routes[source] = dist
        return self._routes[source]

    def cheapest(self, sources, targets) -> int:
        """The cheapest route from any of `sources` to any of `targets` (UNREACHABLE where none)."""
        return min((self.route(a).get(b, UNREACHABLE) for a in sources for b in targets), default=UNREACHABLE)


def transport_bound(task, costs: list[int]) -> int | None:
    """The transport bound on the optimal cost of `task` (a tgc.backends.sas.PrunedTask) with
    these operator costs (see the module's docstring); None where the task is not so shaped: no
    moving part, conditional effects, no hand that every misplaced goal's put reads, an object
    picked up again where it was not put, or no route between what must be joined."""
    from scipy.optimize import linear_sum_assignment

    operators = task.operators
    position = moving_part(operators)
    if position is None or any(condition for op in operators for condition, _, _ in op.effects):
        return None
    goal = dict(task.goal)
    misplaced = {var: value for var, value in goal.items() if var not in position and task.state[var] != value}
    if not misplaced:
        return None
    puts_of = {
        var: [i for i, op in enumerate(operators) if (var, value) in _effects(op)] for var, value in misplaced.items()
    }
    roads = Roads(task, costs, position)
    held_facts = [sorted(f for f in _read_by_all(operators, puts) if f[0] not in position) for puts in puts_of.values()]
    choices = itertools.islice(itertools.product(*held_facts), HELD_CHOICES)
    objects = next((found for held in choices if (found := _objects(task, roads, puts_of, held)) is not None), None)
    if objects is None:
        return None
    sources, sinks, carried = [], [], 0
    swaps = {i for _, picks, _ in objects for i in picks} & {i for _, _, puts in objects for i in puts}
    for held_at_start, picks, puts in objects:
        pick_sites = [roads.start] if held_at_start else [at for i in picks for at in roads.sites(i)]
        put_sites = [at for i in puts for at in roads.sites(i)]
        carry = roads.cheapest(pick_sites, put_sites)
        if carry >= UNREACHABLE:
            return None
        picked = 0 if held_at_start or swaps else min(costs[i] for i in picks)  # a swap is one step, not two
        carried += carry + min(costs[i] for i in puts) + picked
        sources.append(put_sites)
        if not held_at_start:
            sinks.append(pick_sites)
    if len(sinks) == len(objects):  # the hand holds none of them at the start: the walk starts there
        sources.append([roads.start])
    ends = [at for at in roads.graph if all(at[roads.order.index(v)] == x for v, x in goal.items() if v in position)]
    matrix = [[roads.cheapest(s, t) for t in sinks] + [roads.cheapest(s, ends)] for s in sources]
    rows, columns = linear_sum_assignment(matrix)
    walked = sum(matrix[r][c] for r, c in zip(rows, columns))
    return None if walked >= UNREACHABLE else carried + int(walked)


def _effects(op) -> set[tuple[int, int]]:
    return {(var, value) for _, var, value in op.effects}


def _read_by_all(operators, chosen: list[int]) -> set[tuple[int, int]]:
    """The facts every one of the `chosen` operators reads (none where none is chosen)."""
    return set.intersection(*(set(operators[i].pre.items()) for i in chosen)) if chosen else set()


def _objects(task, roads: Roads, puts_of: dict[int, list[int]], held: tuple[tuple[int, int], ...]):
    """Per object (a fact that says it is held, `held`'s for each misplaced goal in turn, read by
    every put of it): whether it is held at the start, the picks that may come first (which
    make it held and read its own variables as they start) and the puts that make its goal
    true. None where the objects are not carried one at a time, or one picked up again may be
    picked where it was not put down."""
    operators = task.operators
    if not _one_at_a_time(task, set(held)):
        return None
    goals_of = defaultdict(list)
    for var, fact in zip(puts_of, held):
        goals_of[fact].append(var)
    changers = defaultdict(set)  # variable -> the operators that change it
    for i, op in enumerate(operators):
        for _, var, _ in op.effects:
            changers[var].add(i)
    found = []
    for (var, value), goal_vars in sorted(goals_of.items()):
        picks = [
            i for i in changers[var] if (var, value) in _effects(operators[i]) and operators[i].pre.get(var) != value
        ]
        drops = [i for i in changers[var] if operators[i].pre.get(var) == value]
        handled = set(picks) | set(drops)
        own = {v for i in handled for _, v, _ in operators[i].effects if changers[v] <= handled}
        if not _picked_where_put(task, roads, picks, drops, own):
            return None
        first = [i for i in picks if all(task.state[v] == x for v, x in operators[i].pre.items() if v in own)]
        found.append((task.state[var] == value, first, puts_of[goal_vars[0]]))
    return found


def _one_at_a_time(task, held: set[tuple[int, int]]) -> bool:
    """Whether no reachable state holds two of the `held` facts: they are values of one
    variable, or at most one of them and some other facts holds, an invariant checked as Fast
    Downward's invariant synthesis does (at most one holds at the start; an operator that makes
    one true makes one only, and reads and changes another). The other facts start as a token
    every operator that makes a held fact true reads and changes (a free hand) and grow by what
    an operator gives for the one it makes true (the free hand a put makes true for the object
    it holds)."""
    if len({var for var, _ in held}) <= 1:
        return True
    operators = task.operators
    making = [i for i, op in enumerate(operators) if any(f in held and op.pre.get(f[0]) != f[1] for f in _effects(op))]
    for token in [set()] + [{fact} for fact in sorted(_read_by_all(operators, making) - held)]:
        members = held | token
        if _closed(operators, members) and sum(task.state[var] == value for var, value in members) <= 1:
            return True
    return False


def _closed(operators, members: set[tuple[int, int]]) -> bool:
    """Grows `members` until every operator that makes one of them true makes one only and reads
    and changes another (adding what it reads and changes where that is one fact); False where
    an operator makes two true, or one and gives none for it."""
    grown = True
    while grown:
        grown = False
        for op in operators:
            added = [f for f in _effects(op) if f in members and op.pre.get(f[0]) != f[1]]
            deleted = [(var, op.pre[var]) for _, var, x in op.effects if op.pre.get(var, x) != x]
            if len(added) > 1:
                return False
            if not added or any(f in members for f in deleted):
                continue
            if len(deleted) != 1:
                return False
            members.add(deleted[0])
            grown = True
    return True


def _picked_where_put(task, roads: Roads, picks: list[int], drops: list[int], own: set[int]) -> bool:
    """Whether every pick that may follow a drop (its precondition on the object's own
    variables agrees with what the drop leaves there; nothing else changes them in between)
    applies at one position only, the one where the drop does: the walks the object is held
    on then join."""
    operators = task.operators

    def left(i: int) -> dict[int, int]:
        known = {var: value for var, value in operators[i].pre.items() if var in own}
        known.update((var, value) for _, var, value in operators[i].effects if var in own)
        return known

    for drop in drops:
        after = left(drop)
        for pick in picks:
            if all(after.get(var, value) == value for var, value in operators[pick].pre.items() if var in own):
                where = roads.sites(pick)
                if len(where) > 1 or roads.sites(drop) != where:
                    return False
    return True
