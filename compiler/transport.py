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
import time
from collections import defaultdict
from dataclasses import dataclass

UNREACHABLE = 10**9  # an assignment's cost where no route exists
MAX_STATES = 500_000  # that cheapest_plan keeps, at most (a state is a tuple of every variable's value)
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
        self.graph: dict[tuple, list[tuple[tuple, int, int]]] = {}  # position -> (to, cost, move)
        frontier = [self.start]
        while frontier:
            at = frontier.pop()
            if at not in self.graph:
                self.graph[at] = [(to, costs[i], i) for i in self.moves if (to := self.after(i, at)) is not None]
                frontier += [to for to, _, _ in self.graph[at] if to not in self.graph]
        self._routes: dict[tuple, tuple[dict, dict]] = {}  # source -> (cost to, last move to)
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
            dist, last, heap = {source: 0}, {}, [(0, source)]
            while heap:
                d, at = heapq.heappop(heap)
                if d == dist[at]:
                    for to, c, move in self.graph[at]:
                        if d + c < dist.get(to, d + c + 1):
                            dist[to], last[to] = d + c, (at, move)
                            heapq.heappush(heap, (d + c, to))
            self._routes[source] = dist, last
        return self._routes[source][0]

    def path(self, source: tuple, target: tuple) -> list[int]:
        """The moves of the cheapest route from `source` to `target` (which it reaches)."""
        self.route(source)
        last, moves = self._routes[source][1], []
        while target != source:
            target, move = last[target]
            moves.append(move)
        return moves[::-1]

    def cheapest(self, sources, targets) -> int:
        """The cheapest route from any of `sources` to any of `targets` (UNREACHABLE where none)."""
        return min((self.route(a).get(b, UNREACHABLE) for a in sources for b in targets), default=UNREACHABLE)


@dataclass(frozen=True)
class Carried:
    """One object the goal asks to move: the goal fact, the fact that says it is held, the
    operators that make that true (picks), the puts that make its goal true, the variables only
    its picks and drops change (its own), and the cheapest put."""

    goal: tuple[int, int]
    held: tuple[int, int]
    picks: tuple[int, ...]
    puts: tuple[int, ...]
    own: frozenset[int]
    put_cost: int


class Transport:
    """A task carried as the transport bound needs (see the module's docstring): its roads, the
    objects and the positions where it may end; `bound(state)` is the bound from any state."""

    def __init__(self, task, costs: list[int], roads: Roads, objects: list[Carried]):
        self.operators, self.costs, self.roads, self.objects = task.operators, costs, roads, objects
        at_goal = {var: value for var, value in task.goal if var in roads.order}
        self.ends = [at for at in roads.graph if all(at[roads.order.index(v)] == x for v, x in at_goal.items())]
        # an operator that is a put of one object and a pick of another is one step, not two
        picks = {i for o in objects for i in o.picks}
        self.count_picks = not picks & {i for o in objects for i in o.puts}

    def bound(self, state) -> int | None:
        """The transport bound on the cheapest way from `state` to the goal; None where no route
        joins what must be joined."""
        from scipy.optimize import linear_sum_assignment

        roads, operators = self.roads, self.operators
        here = tuple(state[var] for var in roads.order)
        sources, sinks, carried = [], [], 0
        for o in self.objects:
            if state[o.goal[0]] == o.goal[1]:
                continue
            held = state[o.held[0]] == o.held[1]
            first = [i for i in o.picks if all(state[v] == x for v, x in operators[i].pre.items() if v in o.own)]
            pick_sites = [here] if held else [at for i in first for at in roads.sites(i)]
            put_sites = [at for i in o.puts for at in roads.sites(i)]
            carry = roads.cheapest(pick_sites, put_sites)
            if carry >= UNREACHABLE:
                return None
            picked = min(self.costs[i] for i in first) if self.count_picks and not held else 0
            carried += carry + o.put_cost + picked
            sources.append(put_sites)
            if not held:
                sinks.append(pick_sites)
        if len(sinks) == len(sources):  # the hand holds none of them: the walk starts here
            sources.append([here])
        matrix = [[roads.cheapest(s, t) for t in sinks] + [roads.cheapest(s, self.ends)] for s in sources]
        rows, columns = linear_sum_assignment(matrix)
        walked = sum(matrix[r][c] for r, c in zip(rows, columns))
        return None if walked >= UNREACHABLE else carried + int(walked)


def transport(task, costs: list[int]) -> Transport | None:
    """`task` (a tgc.backends.sas.PrunedTask) with these operator costs as the transport bound
    needs it; None where it is not so shaped: no moving part, conditional effects, a misplaced
    goal whose puts read no fact that says an object is held, objects that may be held two at a
    time, or one picked up again where it was not put down."""
    operators = task.operators
    position = moving_part(operators)
    if position is None or any(condition for op in operators for condition, _, _ in op.effects):
        return None
    misplaced = [(var, value) for var, value in sorted(task.goal) if var not in position and task.state[var] != value]
    if not misplaced:
        return None
    puts_of = [[i for i, op in enumerate(operators) if fact in _effects(op)] for fact in misplaced]
    roads = Roads(task, costs, position)
    held_facts = [sorted(f for f in _read_by_all(operators, puts) if f[0] not in position) for puts in puts_of]
    for held in itertools.islice(itertools.product(*held_facts), HELD_CHOICES):
        objects = _objects(task, roads, costs, list(zip(misplaced, held, puts_of)))
        if objects is not None:
            return Transport(task, costs, roads, objects)
    return None


def transport_bound(task, costs: list[int]) -> int | None:
    """The transport bound on the optimal cost of `task` with these operator costs (see the
    module's docstring); None where `transport` finds it not so shaped."""
    shaped = transport(task, costs)
    return None if shaped is None else shaped.bound(task.state)


@dataclass(frozen=True)
class Search:
    """What `cheapest_plan` found: where it finished, the cheapest plan's operators (moves
    included) and cost, or no plan where the goal is out of reach; where its time or states ran
    out first, no plan, and `reached` the largest f it expanded: a lower bound on the optimum."""

    finished: bool
    plan: list[int] | None
    cost: int | None
    reached: int
    expanded: int


def cheapest_plan(task, shaped: Transport, deadline: float, states: int = MAX_STATES) -> Search:
    """A* over `task` with its moves contracted (a step goes by the cheapest route to a position
    where an operator that is not a move applies, and applies it) and the transport bound from
    each state as its heuristic: admissible, so with re-opening the first goal it expands is a
    cheapest plan, and every f it expands is at most the optimum. Stops at `deadline`
    (time.perf_counter()) or past `states` states kept."""
    roads, operators, costs = shaped.roads, task.operators, shaped.costs
    position, moving = set(roads.order), set(roads.moves)
    work = [i for i in range(len(operators)) if i not in moving]
    goal = [(var, value) for var, value in task.goal if var not in roads.order]
    start = tuple(task.state)
    first = shaped.bound(start)
    if first is None:
        return Search(True, None, None, 0, 0)
    best, came = {start: 0}, {}  # state -> cost so far, and (the state before, operator, site)
    tie = itertools.count()
    heap = [(first, next(tie), 0, start, False)]
    reached = expanded = 0
    while heap:
        f, _, g, state, ended = heapq.heappop(heap)
        reached = max(reached, f)
        if ended:  # the goal holds and the last route, where the goal names a position, is walked
            return Search(True, _steps(roads, came, state, shaped.ends), g, reached, expanded)
        if g > best[state]:
            continue
        expanded += 1
        if len(best) > states or (expanded % 256 == 0 and time.perf_counter() > deadline):
            return Search(False, None, None, reached, expanded)
        at = tuple(state[var] for var in roads.order)
        if all(state[var] == value for var, value in goal):
            total = g + roads.cheapest([at], shaped.ends)
            heapq.heappush(heap, (total, next(tie), total, state, True))
            continue
        distance = roads.route(at)
        for i in work:
            op = operators[i]
            if any(state[var] != value for var, value in op.pre.items() if var not in position):
                continue
            for site in roads.sites(i):
                if site not in distance:
                    continue
                after = list(state)
                for var, value in zip(roads.order, site):
                    after[var] = value
                for _, var, value in op.effects:
                    after[var] = value
                after = tuple(after)
                cost = g + distance[site] + costs[i]
                if cost < best.get(after, cost + 1) and (estimate := shaped.bound(after)) is not None:
                    best[after], came[after] = cost, (state, i, site)
                    heapq.heappush(heap, (cost + estimate, next(tie), cost, after, False))
    return Search(True, None, None, reached, expanded)


def _steps(roads: Roads, came: dict, state: tuple, ends: list[tuple]) -> list[int]:
    """The operators, moves included, of the cheapest way `came` records to `state`, and on by
    the cheapest route to the nearest of `ends`."""
    chain = []
    while state in came:
        before, i, site = came[state]
        chain.append((tuple(before[var] for var in roads.order), i, site))
        state = before
    steps = []
    for at, i, site in reversed(chain):
        steps += [*roads.path(at, site), i]
    at = chain[0][2] if chain else roads.start
    distance = roads.route(at)
    return steps + roads.path(at, min(ends, key=lambda end: distance.get(end, UNREACHABLE)))


def _effects(op) -> set[tuple[int, int]]:
    return {(var, value) for _, var, value in op.effects}


def _read_by_all(operators, chosen: list[int]) -> set[tuple[int, int]]:
    """The facts every one of the `chosen` operators reads (none where none is chosen)."""
    return set.intersection(*(set(operators[i].pre.items()) for i in chosen)) if chosen else set()


def _objects(task, roads: Roads, costs: list[int], goals: list) -> list[Carried] | None:
    """The objects of `goals` (each misplaced goal fact, the fact its puts read that says its
    object is held, its puts; goals with the same held fact are one object's, the first one
    standing for it); None where they may be held two at a time, or one picked up again may
    be picked where it was not put down."""
    operators = task.operators
    if not _one_at_a_time(task, {held for _, held, _ in goals}):
        return None
    changers = defaultdict(set)  # variable -> the operators that change it
    for i, op in enumerate(operators):
        for _, var, _ in op.effects:
            changers[var].add(i)
    found: dict[tuple[int, int], Carried] = {}
    for goal, (var, value), puts in goals:
        if (var, value) in found:
            continue
        picks = [
            i for i in changers[var] if (var, value) in _effects(operators[i]) and operators[i].pre.get(var) != value
        ]
        drops = [i for i in changers[var] if operators[i].pre.get(var) == value]
        handled = set(picks) | set(drops)
        own = frozenset(v for i in handled for _, v, _ in operators[i].effects if changers[v] <= handled)
        if not _picked_where_put(task, roads, picks, drops, own):
            return None
        found[(var, value)] = Carried(goal, (var, value), tuple(picks), tuple(puts), own, min(costs[i] for i in puts))
    return list(found.values())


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
