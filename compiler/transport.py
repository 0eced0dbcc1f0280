"""The moving part of a SAS+ task, its roads, and the bounds and search they give.

A task's moving part is an agent's position: the variables that only moves change, where the
moves read nothing else (a robot's room, place and location). Every other operator then happens
at positions, and between two of them a plan's moves cost at least the cheapest route: the
roads. benchmarks/direct_delivery.py searches over them; tgc.bounds bounds the optimum by them.

The transport bound, for tasks where one hand carries what the goal asks to move, one object at
a time (a fact says which object the hand holds; no two such facts hold at once). Each misplaced
goal is made true by putting an object down, and the object was carried there: from where it
lay (its first pick, which finds it as it started) or from the goal it served before, unless
picking it up again undoes that goal (lifted rearrangement's picks undo a class relation): then
the put that serves a goal last is its object's last, and no other goal's object comes from
it, so a kind's goals are not all served by one object carried on from one to the next. Put down
on the way, it is picked up again where it was put, so the walks it is held on join into one
from that start to the goal's put: at least the cheapest route between the two. The hand holds
one object at a time, so these walks are apart, and what the agent walks besides them is a
flow from its start and each goal's put to each carry's start and its end. So the optimum is at
least the cheapest assignment (the Hungarian method) of each goal to where the walk before it
comes from, costing the cheapest route from there through where its object is picked up to its
put, with the picks and puts, and what those read that only steps the bound does not count
make true (Prerequisites: a receptacle opened): sound for any plan, putting down on the way
included, and on rearrangement within a few steps of the optimum, where the state equation and
landmarks see only the picks and puts, not the carrying. `cheapest_plan` is A* with it as
heuristic over the task with the moves contracted; it proves rearrangement(10) optima in seconds.

The tour bound, for objects that travel in more than a hand (a bag): the agent's walk passes
each object's first pick and goal put in an order where the put follows the pick (Held-Karp's
dynamic program), and where the hand holds one object at a time, an object whose put does not
follow its pick at once is let go of and picked up again in between; what those picks and puts
need that neither they nor the walk make (a receptacle opened) is paid besides. `tour_plan`
walks the cheapest such order as a plan (courier's: within a step or two of the bound), where
a full bag cannot, an order that keeps apart what it could not carry at once.
"""

from __future__ import annotations

import heapq
import itertools
import time
from collections import defaultdict
from dataclasses import dataclass

import numpy

UNREACHABLE = 10**9  # an assignment's cost where no route exists
TOUR_EVENTS = 20  # of the tour bound's dynamic program (an array of 3^(n/2) sets by n events: 4.7 MB at 20)
ANYTIME_WEIGHTS = (2, 1.5, 1.25, 1)  # anytime_plan's weighted A* runs, in turn
MAX_STATES = 500_000  # that cheapest_plan keeps, at most (a state is a tuple of every variable's value)
HELD_CHOICES = 64  # of the ways to choose, per goal, which fact its puts read says its object is held
TOUR_PLAN_TRIES = 8  # orders tour_plan walks, each keeping apart the objects the one before could not carry
ARRANGE_STATES = 5_000  # that tour_plan's search for the steps before a pick or put settles, at most
UNION_CHOICES = 4096  # of the ways to choose an option per goal that Prerequisites.cheapest tries, at most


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
        self.positions = list(self.graph)
        self.place = {at: n for n, at in enumerate(self.positions)}  # position -> its index in `positions`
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

    def away(self, sources) -> numpy.ndarray:
        """The cheapest route's cost from any of `sources` to each position, by index in
        `positions` (UNREACHABLE where none)."""
        costs = numpy.full(len(self.graph), UNREACHABLE, dtype=numpy.int64)
        for source in sources:
            route = self.route(source)
            costs = numpy.minimum(costs, [route.get(at, UNREACHABLE) for at in self.positions])
        return costs

    def towards(self, targets) -> numpy.ndarray:
        """The cheapest route's cost from each position, by index in `positions`, to any of
        `targets`."""
        return numpy.array([self.cheapest([at], targets) for at in self.positions], dtype=numpy.int64)

    def cheapest(self, sources, targets) -> int:
        """The cheapest route from any of `sources` to any of `targets` (UNREACHABLE where none)."""
        return min((self.route(a).get(b, UNREACHABLE) for a in sources for b in targets), default=UNREACHABLE)


@dataclass(frozen=True)
class Carried:
    """An object the hand carries: the fact that says it is held, the operators that make that
    true (picks) and those that read it and end it (drops), the variables only they change (its
    own), the facts only they make true (so false until its first pick where false at the
    start), and its cheapest pick."""

    held: tuple[int, int]
    picks: tuple[int, ...]
    drops: tuple[int, ...]
    own: frozenset[int]
    unmade: frozenset[tuple[int, int]]
    pick_cost: int

    def first_picks(self, operators, state) -> list[int]:
        """The picks that may come first from `state`: those that read no fact only its picks
        and drops make true that is false there."""
        return [
            i
            for i in self.picks
            if all(state[v] == x or (v, x) not in self.unmade for v, x in operators[i].pre.items())
        ]


@dataclass(frozen=True)
class Served:
    """A misplaced goal fact and the puts that make it true, by the object (an index into the
    task's objects) each holds: per object, its puts, the cheapest, and whether they all let it
    go (so that it is picked up again before it serves another goal)."""

    goal: tuple[int, int]
    puts: tuple[tuple[int, tuple[int, ...], int, bool], ...]


class Transport:
    """A task carried as the transport bound needs (see the module's docstring): its roads, the
    objects, the goals they serve and the positions where it may end; `bound(state)` is the
    bound from any state."""

    def __init__(self, task, costs: list[int], roads: Roads, objects: list[Carried], goals: list[Served]):
        self.operators, self.costs, self.roads, self.objects, self.goals = task.operators, costs, roads, objects, goals
        self.ends = _ends(task, roads)
        self.count_picks = _picks_count(objects, {i for g in goals for _, ops, _, _ in g.puts for i in ops})
        self._watched = [sorted({var for var, _ in o.unmade}) for o in objects]  # what decides its first picks
        self._firsts: dict[tuple, tuple | None] = {}
        self._away: dict[tuple, numpy.ndarray] = {}  # position -> the cheapest routes from it
        counted = {i for o in objects for i in (*o.picks, *o.drops)}
        counted.update(i for g in goals for _, ops, _, _ in g.puts for i in ops)
        self.needs = Prerequisites(task, costs, counted | set(roads.moves), counted)
        # per goal and object, the puts that read different prerequisites (one of each kind)
        self._put_kinds = [
            [(k, list({tuple(self.needs.reads[i]): i for i in ops}.values())) for k, ops, _, _ in g.puts] for g in goals
        ]
        self._prerequisites: dict[tuple, int] = {}  # the goals' options -> their cost
        put_sites = {
            (g.goal, k): [roads.place[at] for i in ops for at in roads.sites(i)]
            for g in goals
            for k, ops, _, _ in g.puts
        }
        # per (goal, object): the cheapest route from every position to one of its puts; per goal:
        # from one of its puts to every position; to an end from every position
        self.to_put = {key: roads.towards([roads.positions[n] for n in sites]) for key, sites in put_sites.items()}
        self.from_puts = [
            roads.away([roads.positions[n] for k, _, _, _ in g.puts for n in put_sites[(g.goal, k)]]) for g in goals
        ]
        self.to_end = roads.towards(self.ends)
        # per goal, its puts' objects as rows: what each row's put costs, the route from every
        # position to one of its puts, and the row of each object (-1: none)
        self.put_costs = [numpy.array([c for _, _, c, _ in g.puts], dtype=numpy.int64) for g in goals]
        self.to_puts = [
            numpy.array([self.to_put[(g.goal, k)] for k, _, _, _ in g.puts], dtype=numpy.int64).reshape(
                len(g.puts), len(roads.positions)
            )
            for g in goals
        ]
        self.put_row = []
        for g in goals:
            row = numpy.full(len(objects), -1, dtype=numpy.int64)
            row[[k for k, _, _, _ in g.puts]] = numpy.arange(len(g.puts))
            self.put_row.append(row)
        # per goal, the ways its object may come from another goal's put, all at once: that
        # goal, where it is picked up again (one of that goal's put positions), and the route
        # on to this goal's put with the pick again and the put it costs; none from a goal that
        # picking the object up again undoes (it served that goal last by no such put)
        self.after = []
        for g in goals:
            ways = [
                (h, site, self.to_put[(g.goal, k)][site] + self._picked_again(k, lets_go) + put_cost)
                for k, _, put_cost, _ in g.puts
                for h, before in enumerate(goals) if before is not g
                for other, puts, _, lets_go in before.puts
                if other == k and not _undone_when_picked(self.operators, objects[k], puts, before.goal)
                for site in put_sites[(before.goal, k)]
            ]  # fmt: skip
            self.after.append(tuple(numpy.array([way[i] for way in ways], dtype=numpy.int64) for i in range(3)))

    def _first(self, k: int, state):
        """Where object `k` may be picked up first from `state` (position indices), the
        cheapest such pick and the picks, found once per value of the variables that decide
        them; None where nowhere."""
        o = self.objects[k]
        key = (k, tuple(state[var] for var in self._watched[k]))
        if key not in self._firsts:
            first = o.first_picks(self.operators, state)
            picked = min((self.costs[i] for i in first), default=0) if self.count_picks else 0
            sites = numpy.array([self.roads.place[at] for i in first for at in self.roads.sites(i)], dtype=numpy.int64)
            self._firsts[key] = (sites, picked, first) if len(sites) else None
        return self._firsts[key]

    def _picked_again(self, k: int, lets_go: bool) -> int:
        return self.objects[k].pick_cost if lets_go and self.count_picks else 0

    def bound(self, state) -> int | None:
        """The transport bound on the cheapest way from `state` to the goal: the cheapest
        assignment of each goal to where the walk before it comes from (here, or another goal's
        put), each costing the cheapest route from there to where the goal's object is picked
        up (where it lies, or where it served another goal) and on to the goal's put; None
        where no route joins what must be joined."""
        roads = self.roads
        here = tuple(state[var] for var in roads.order)
        left = [n for n, g in enumerate(self.goals) if state[g.goal[0]] != g.goal[1]]
        is_left = numpy.zeros(len(self.goals), dtype=bool)
        is_left[left] = True
        # where each object is picked up first from here, and what that costs: (object, site, cost) rows
        owners, sites, picks = [], [], []
        for k, o in enumerate(self.objects):
            if state[o.held[0]] == o.held[1]:
                found = numpy.array([roads.place[here]]), 0
            elif (found := self._first(k, state)) is None:
                continue
            owners += [k] * len(found[0])
            sites.append(found[0])
            picks += [found[1]] * len(found[0])
        owners, picks = numpy.array(owners, dtype=numpy.int64), numpy.array(picks, dtype=numpy.int64)
        sites = numpy.concatenate(sites) if sites else numpy.zeros(0, dtype=numpy.int64)
        if here not in self._away:
            self._away[here] = roads.away([here])
        sources = numpy.array([self._away[here]] + [self.from_puts[n] for n in left])
        columns = []
        for n in left:
            # every way at once: to where a goal's object is picked up (where it lies, or
            # again where it served another goal still to be served), and on to its put
            rows = self.put_row[n][owners]
            served = rows >= 0
            rows, at = rows[served], sites[served]
            onward = self.to_puts[n][rows, at] + picks[served] + self.put_costs[n][rows]
            before, again, again_onward = self.after[n]
            still = is_left[before]
            at, onward = numpy.concatenate([at, again[still]]), numpy.concatenate([onward, again_onward[still]])
            if not len(at):
                columns.append(numpy.full(len(sources), UNREACHABLE, dtype=numpy.int64))
                continue
            columns.append((sources[:, at] + onward).min(axis=1))
        columns.append((sources + self.to_end).min(axis=1))
        matrix = numpy.minimum(numpy.stack(columns, axis=1), UNREACHABLE)
        assigned = _assigned(matrix.tolist())
        return None if assigned is None else assigned + self._prerequisite_cost(state, left)

    def _prerequisite_cost(self, state, left: list[int]) -> int:
        """What the prerequisites of serving the `left` goals cost at least (Prerequisites): per
        goal, one of its puts, and the first pick of the object it puts (none where held)."""
        needs, choices = self.needs, []
        for n in left:
            options = set()
            for k, puts in self._put_kinds[n]:
                o = self.objects[k]
                if state[o.held[0]] == o.held[1]:
                    picked = [frozenset()]
                else:
                    found = self._first(k, state)
                    picked = [needs.needed(i, state) for i in found[2]] if found else []
                options.update(pick | needs.needed(i, state) for pick in picked for i in puts)
                if frozenset() in options:
                    break  # this goal may be served with nothing more
            else:
                choices.append(frozenset(options))
        key = tuple(choices)
        if key not in self._prerequisites:
            self._prerequisites[key] = needs.cheapest(choices)
        return self._prerequisites[key]


def _assigned(matrix: list[list[int]]) -> int | None:
    """The cost of the cheapest assignment of the rows to distinct columns (the Hungarian
    method); None where even it takes an UNREACHABLE entry (no assignment avoids one)."""
    from scipy.optimize import linear_sum_assignment

    if not matrix:
        return 0
    rows, columns = linear_sum_assignment(matrix)
    total = sum(matrix[r][c] for r, c in zip(rows, columns))
    return None if any(matrix[r][c] >= UNREACHABLE for r, c in zip(rows, columns)) else int(total)


def transport(task, costs: list[int]) -> Transport | None:
    """`task` (a tgc.backends.sas.PrunedTask) with these operator costs as the transport bound
    needs it; None where it is not so shaped: no moving part, conditional effects, a misplaced
    goal some put of which reads no fact that says an object is held, objects that may be held
    two at a time, or one picked up again where it was not put down."""
    shaped = _misplaced(task)
    if shaped is None:
        return None
    position, goals = shaped
    roads = Roads(task, costs, position)
    for holding in _holdings(task.operators, goals, position):
        held = set(holding.values())
        exclusive = _exclusive(task, held)
        if exclusive is None:
            continue
        objects = _carried(task, costs, held)
        if not all(_seen_going(task.operators, o, exclusive) and _picked_where_put(task, roads, o) for o in objects):
            continue
        index = {o.held: k for k, o in enumerate(objects)}
        served = []
        for fact, _, puts in goals:
            by_object = defaultdict(list)
            for i in puts:
                by_object[index[holding[i]]].append(i)
            served.append(Served(fact, tuple(
                (k, tuple(ops), min(costs[i] for i in ops), all(_lets_go(task.operators[i], objects[k]) for i in ops))
                for k, ops in sorted(by_object.items())
            )))  # fmt: skip
        return Transport(task, costs, roads, objects, served)
    return None


def _holdings(operators, goals: list, position: set[int]):
    """Ways to say which fact says the object each put holds: per goal, a fact all its puts
    read (HELD_CHOICES of the combinations at most), or per put its value of a variable every
    put reads (a hand that holds one of many objects, any of which may serve a goal)."""
    puts = [i for _, _, goal_puts in goals for i in goal_puts]
    for held in itertools.islice(itertools.product(*(facts for _, facts, _ in goals)), HELD_CHOICES):
        yield {i: fact for (_, _, goal_puts), fact in zip(goals, held) for i in goal_puts}
    shared = set.intersection(*(set(operators[i].pre) for i in puts)) - position if puts else set()
    for var in sorted(shared):
        yield {i: (var, operators[i].pre[var]) for i in puts}


def _lets_go(op, carried: Carried) -> bool:
    return any(var == carried.held[0] and value != carried.held[1] for _, var, value in op.effects)


def transport_bound(task, costs: list[int]) -> int | None:
    """The transport bound on the optimal cost of `task` with these operator costs (see the
    module's docstring); None where `transport` finds it not so shaped."""
    shaped = transport(task, costs)
    return None if shaped is None else shaped.bound(task.state)


def tour_bound(task, costs: list[int]) -> int | None:
    """The tour bound on the optimal cost of `task` with these operator costs, which holds
    where objects travel in more than a hand (a bag): each misplaced object's first pick and
    goal put happen at positions of their own, the pick first, so the agent's walk passes them
    in some such order: at least the cheapest such order's routes (a dynamic program over the
    events, at most TOUR_EVENTS of them, of the objects with the longest carries), plus every
    object's cheapest pick and put. Where the hand holds one object at a time, an object whose
    pick and put are not next to each other in that order is let go of and picked up again in
    between (the hand holds another at the event between): its cheapest drop and pick more.
    And what the first pick of each object and the put of each goal read that only operators
    the bound does not count make true (the receptacle it lies in or goes to, opened) costs the
    least of what their options need (Prerequisites). None where there is no moving part or no
    misplaced object with positions of its own."""
    tour = _tour(task, costs)
    ordered = None if tour is None else _TourOrders(task, costs, tour).cheapest()
    if ordered is None:
        return None
    objects, goals = tour.objects, tour.goals
    groups = [first for first in tour.firsts if first is not None] + [puts for _, _, puts in goals]
    counted = {i for o in objects for i in (*o.picks, *o.drops)} | {i for _, _, puts in goals for i in puts}
    needs = Prerequisites(task, costs, counted | set(tour.roads.moves), {i for group in groups for i in group})
    return ordered[0] + needs.cheapest([{needs.needed(i, task.state) for i in group} for group in groups])


class _TourOrders:
    """The events of a tour's objects with one pick and one put position (the TOUR_EVENTS of
    them with the longest carries at most) and the cheapest orders of them: per event its
    position, its pick's event (None for a pick or the put of one held at the start), the cost
    of letting go of its object where its put does not follow its pick at once, and its object
    (`owners`: an index into the tour's); `complete` where every object's events are in it."""

    def __init__(self, task, costs: list[int], tour: _Tour):
        operators, roads, objects = task.operators, tour.roads, tour.objects
        exclusive = _exclusive(task, {o.held for o in objects})
        count_picks = _picks_count(objects, {i for puts in tour.puts for i in puts})
        # a drop counts where every operator that lets an object go is one, and none picks another up
        picks = {i for o in objects for i in o.picks}
        clean_drops = exclusive is not None and all(_seen_going(operators, o, exclusive) for o in objects)
        clean_drops = clean_drops and not picks & {i for o in objects for i in o.drops}
        self.steps, kept = 0, []  # the objects' picks and puts
        for k, (o, first, puts) in enumerate(zip(objects, tour.firsts, tour.puts)):
            held = first is None
            self.steps += min(costs[i] for i in puts)
            self.steps += min(costs[i] for i in first) if count_picks and not held else 0
            picked = {roads.start} if held else {at for i in first for at in roads.sites(i)}
            put = {at for i in puts for at in roads.sites(i)}
            if len(picked) == 1 and len(put) == 1:
                let_go = (min(costs[i] for i in o.drops) if clean_drops else 0) + (o.pick_cost if count_picks else 0)
                let_go = let_go if exclusive is not None else 0  # two may be held at once: none let go
                kept.append((roads.cheapest(picked, put), k, held, picked.pop(), put.pop(), let_go))
        kept.sort(key=lambda object_: -object_[0])
        self.events, self.owners = [], []
        for _, k, held, picked, put, let_go in kept:
            if len(self.events) + (1 if held else 2) > TOUR_EVENTS:
                break
            if not held:
                self.events.append((picked, None, 0))
                self.owners.append(k)
            self.events.append((put, None if held else len(self.events) - 1, let_go))
            self.owners.append(k)
        self.complete = len(set(self.owners)) == len(objects)
        self.putting = [j for j, k in enumerate(self.owners) if self.events[j][1] is not None or tour.firsts[k] is None]
        self._walks = _event_walks(roads, self.events, _ends(task, roads))

    def cheapest(self, apart: tuple[frozenset[int], ...] = ()) -> tuple[int, list[int]] | None:
        """The cheapest order's cost (its walk, the letting go and the objects' picks and
        puts) and its events, where no set of objects in `apart` is carried all at once; None
        where no order reaches an end."""
        together = [[j for j in self.putting if self.owners[j] in carried] for carried in apart]
        found = _cheapest_order(self.events, self._walks, together)
        return None if found is None else (found[0] + self.steps, found[1])


@dataclass(frozen=True)
class _Tour:
    """What the tour bound and plan walk by: the roads, the misplaced goals (as _misplaced
    gives them), and per object that serves one, its first picks (None where held at the
    start) and the puts of the goal it serves."""

    roads: Roads
    goals: list
    objects: list[Carried]
    firsts: list[list[int] | None]
    puts: list[list[int]]


def _tour(task, costs: list[int]) -> _Tour | None:
    """`task` as a tour walks it; None where there is no moving part, no misplaced object
    with positions of its own, or one that cannot be picked up (the search decides)."""
    shaped = _misplaced(task)
    if shaped is None:
        return None
    position, goals = shaped
    puts_of = {}  # the fact that says an object is held -> the puts of the (first) goal all of whose puts read it
    for _, facts, puts in goals:
        if facts:
            puts_of.setdefault(facts[0], puts)
    if not puts_of:
        return None
    objects = _carried(task, costs, set(puts_of))
    firsts = []
    for o in objects:
        first = None if task.state[o.held[0]] == o.held[1] else o.first_picks(task.operators, task.state)
        if first == []:
            return None
        firsts.append(first)
    return _Tour(Roads(task, costs, position), goals, objects, firsts, [puts_of[o.held] for o in objects])


class Prerequisites:
    """What the steps a bound counts read that only steps it does not count make true (a
    receptacle opened, for a pick from it or a put into it): such facts, false in a state, are
    made true after it by one of their makers, whose costs the bound has not paid. The facts are
    grouped so that no two groups share a maker, each group costing its cheapest maker: a plan
    that makes facts of some groups true pays at least the sum of those groups' costs, beside
    all the bound counts."""

    def __init__(self, task, costs: list[int], counted: set[int], readers):
        operators, adders = task.operators, _changers(task.operators)[1]
        facts = sorted(
            {f for i in readers for f in operators[i].pre.items() if adders.get(f) and not adders[f] & counted}
        )
        parent = {f: f for f in facts}  # facts that share a maker, joined

        def root(fact):
            while parent[fact] != fact:
                fact = parent[fact]
            return fact

        owner = {}
        for fact in facts:
            for maker in adders[fact]:
                if maker in owner:
                    parent[root(fact)] = root(owner[maker])
                owner.setdefault(maker, fact)
        index = {r: n for n, r in enumerate(sorted({root(f) for f in facts}))}
        self.group = {f: index[root(f)] for f in facts}
        self.cost = [UNREACHABLE] * len(index)
        for fact, group in self.group.items():
            self.cost[group] = min(self.cost[group], *(costs[i] for i in adders[fact]))
        self.reads = {i: [(f, self.group[f]) for f in operators[i].pre.items() if f in self.group] for i in readers}

    def needed(self, i: int, state) -> frozenset[int]:
        """The groups of what operator `i` reads that `state` lacks."""
        return frozenset(group for (var, value), group in self.reads[i] if state[var] != value)

    def cheapest(self, choices: list[set[frozenset[int]]]) -> int:
        """The least cost of the groups that one option of each choice needs (of each, one
        happens: an object's first picks, a goal's puts); exact over the combinations where
        there are at most UNION_CHOICES, else the dearest choice's cheapest option."""
        kept = []
        for options in choices:
            if options and frozenset() not in options:
                kept.append([o for o in options if not any(other < o for other in options)])
        if not kept:
            return 0
        if numpy.prod([len(options) for options in kept], dtype=float) > UNION_CHOICES:
            return max(min(self._paid(o) for o in options) for options in kept)
        return min(self._paid(frozenset().union(*chosen)) for chosen in itertools.product(*kept))

    def _paid(self, groups: frozenset[int]) -> int:
        return sum(self.cost[group] for group in groups)


def _event_walks(roads: Roads, events: list, ends: list[tuple]) -> tuple:
    """The cheapest routes from the agent's start to each event's position, from each to each
    (with the cost of letting go of an object whose put does not come right after its pick, or,
    held at the start, is not the first event) and from each to the nearest of `ends`; of the
    integer type no sum of them overflows, and its sentinel for no route."""
    where = [at for at, _, _ in events]
    start = numpy.array([roads.cheapest([roads.start], [at]) for at in where], dtype=numpy.int64)
    step = numpy.array([[roads.cheapest([a], [b]) for b in where] for a in where], dtype=numpy.int64)
    for j, (_, pick, let_go) in enumerate(events):
        if pick is not None or let_go:  # a put: letting go is paid unless its pick comes just before
            step[:, j] += let_go
            if pick is not None:
                step[pick, j] -= let_go
    last = numpy.array([roads.cheapest([at], ends) for at in where], dtype=numpy.int64)
    # 32-bit where no sum of finite costs can reach the sentinel (half the memory), else 64-bit
    finite = [a[a < UNREACHABLE] for a in (start, step, last)]
    longest = sum(int(a.max(initial=0)) for a in finite) + int(finite[1].max(initial=0)) * len(events)
    kind, infinite = (numpy.int32, 2**29) if longest < 2**28 else (numpy.int64, 2**61)
    return *(numpy.minimum(a, infinite).astype(kind) for a in (start, step, last)), kind, infinite


def _cheapest_order(events: list, walks: tuple, apart=()) -> tuple[int, list[int]] | None:
    """The cheapest walk from the agent's start through every event's position in an order
    where each put comes after its pick, and on to an end (`walks`: _event_walks'): its cost
    and the events in that order; None where no such walk exists. Held-Karp's dynamic program
    over the sets of events done that hold each put's pick (3^n of them for n objects, not
    2^2n), an array of them by the last event; no set is done where the objects of a list of
    puts in `apart` are all picked up and none put down."""
    count = len(events)
    if count == 0:
        return 0, []
    start, step, last, kind, infinite = walks
    sets = _precedent_sets(events)  # sorted: a set's row is its index here
    for puts in apart:
        carried = numpy.ones(len(sets), dtype=bool)
        for j in puts:
            if events[j][1] is not None:
                carried &= (sets >> events[j][1]) & 1 == 1
            carried &= (sets >> j) & 1 == 0
        sets = sets[~carried]
    best = numpy.full((len(sets), count), infinite, dtype=kind)

    def rows(masks):  # the rows of these sets, and which of them are rows (not kept apart)
        at = numpy.minimum(numpy.searchsorted(sets, masks), len(sets) - 1)
        return at, sets[at] == masks

    for j, (_, pick, _) in enumerate(events):
        row, kept = rows(numpy.array([1 << j]))
        if pick is None and kept[0]:  # a pick, or the put of an object held at the start
            best[row[0], j] = start[j]
    size = numpy.zeros(len(sets), dtype=numpy.int64)
    for bit in range(count):
        size += (sets >> bit) & 1
    for layer in range(1, count):
        subsets = sets[size == layer]
        for j, (_, pick, _) in enumerate(events):
            chosen = subsets[(subsets >> j) & 1 == 0]
            if pick is not None:
                chosen = chosen[(chosen >> pick) & 1 == 1]
            grown, kept = rows(chosen | (1 << j))
            chosen, grown = chosen[kept], grown[kept]
            if len(chosen):
                reached = (best[numpy.searchsorted(sets, chosen)] + step[:, j]).min(axis=1)
                best[grown, j] = numpy.minimum(best[grown, j], reached)
    ended = best[-1] + last
    walked = int(ended.min())
    if walked >= infinite:
        return None
    order, done, j = [], int(sets[-1]), int(ended.argmin())
    while True:  # back from the last event, each time to one before it that the table's cost came by
        order.append(j)
        before = done ^ (1 << j)
        if not before:
            return walked, order[::-1]
        row, came = best[numpy.searchsorted(sets, before)], best[numpy.searchsorted(sets, done), j]
        j = next(i for i in range(count) if before >> i & 1 and row[i] + step[i, j] == came)
        done = before


def _precedent_sets(events: list) -> numpy.ndarray:
    """The sets of events (as bit masks, sorted) that hold the pick of every put they hold."""
    sets = numpy.zeros(1, dtype=numpy.int64)
    for j, (_, pick, _) in enumerate(events):
        if pick is None and any(other == j for _, other, _ in events):
            continue  # a pick: added with its put
        grown = [sets, sets | (1 << j)]
        if pick is not None:
            grown = [sets, sets | (1 << pick), sets | (1 << pick) | (1 << j)]
        sets = numpy.concatenate(grown)
    return numpy.sort(sets)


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


def cheapest_plan(task, shaped: Transport, deadline: float, states: int = MAX_STATES, weight: float = 1) -> Search:
    """A* over `task` with its moves contracted (a step goes by the cheapest route to a position
    where an operator that is not a move applies, and applies it) and the transport bound from
    each state as its heuristic: admissible, so with re-opening the first goal it expands is a
    cheapest plan, and every f it expands is at most the optimum. The heuristic is evaluated
    only where a state is taken from the queue (most states generated never are): until then
    its key has the parent's less the step's cost, as admissible (h(parent) ≤ cost + h*(state)),
    and once evaluated, a state whose key grew goes back in its place. Stops at `deadline`
    (time.perf_counter()) or past `states` states kept. With a `weight` above 1, weighted A*
    (f = g + weight · h): a plan sooner, at most `weight` times the optimum's cost, and no
    bound (`reached` is 0)."""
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
    heap = [(weight * first, next(tie), 0, start, False, first)]  # (f, tie, g, state, ended, h or None)
    reached = expanded = 0
    while heap:
        f, _, g, state, ended, h = heapq.heappop(heap)
        reached = max(reached, f) if weight == 1 else 0
        if ended:  # the goal holds and the last route, where the goal names a position, is walked
            return Search(True, _steps(roads, came, state, shaped.ends), g, reached, expanded)
        if g > best[state]:
            continue
        if h is None:
            if (h := shaped.bound(state)) is None:
                continue  # no route joins what must be joined from here
            if g + weight * h > f:
                heapq.heappush(heap, (g + weight * h, next(tie), g, state, False, h))
                continue
        expanded += 1
        if len(best) > states or (expanded % 16 == 0 and time.perf_counter() > deadline):
            return Search(False, None, None, reached, expanded)
        at = tuple(state[var] for var in roads.order)
        if all(state[var] == value for var, value in goal):
            if (last := roads.cheapest([at], shaped.ends)) < UNREACHABLE:  # else no end is reached from here
                heapq.heappush(heap, (g + last, next(tie), g + last, state, True, 0))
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
                step = distance[site] + costs[i]
                if g + step < best.get(after, g + step + 1):
                    best[after], came[after] = g + step, (state, i, site)
                    estimate = max(0, h - step)
                    heapq.heappush(heap, (g + step + weight * estimate, next(tie), g + step, after, False, None))
    return Search(True, None, None, reached, expanded)


def anytime_plan(counted, deadline: float) -> list[tuple[str, tuple[str, ...]]] | None:
    """The cheapest plan of `counted` (a SAS+ task and its costs: tgc.bounds.counted_of) that
    weighted A* over its moves contracted finds by `deadline`, with the weights ANYTIME_WEIGHTS
    in turn (the last, 1, is A*: where it finishes, its plan is the task's optimum), as (action,
    args) steps, moves included; None where there is no task, it is not shaped as the transport
    bound needs, or no plan is found in time."""
    if counted is None:
        return None
    task, costs = counted
    shaped = transport(task, costs)
    best = None
    for weight in ANYTIME_WEIGHTS if shaped is not None else ():
        if time.perf_counter() >= deadline:
            break
        found = cheapest_plan(task, shaped, deadline, weight=weight)
        if found.plan is not None and (best is None or found.cost < best.cost):
            best = found
        if not found.finished:
            break  # a lower weight would take longer still
    if best is None:
        return None
    return _named(task, best.plan)


def _named(task, plan: list[int]) -> list[tuple[str, tuple[str, ...]]]:
    """A plan of the task's operators as (action, args) steps."""
    names = [task.operators[i].name.split() for i in plan]
    return [(name[0], tuple(name[1:])) for name in names]


def tour_plan(counted, deadline: float) -> list[tuple[str, tuple[str, ...]]] | None:
    """A plan of `counted` (a SAS+ task and its costs: tgc.bounds.counted_of) that walks the
    tour bound's cheapest order of the objects' picks and puts: before each, the cheapest steps
    after which it applies (moves, an opening, stowing what the hand holds, taking the object
    out of a bag: of the steps that pick up or let go of an object, only those that apply
    anywhere), then it; where no steps do (the bag is full), the order again with the objects
    then carried kept apart, TOUR_PLAN_TRIES orders at most. As (action, args) steps; None where
    there is no task, it is not so shaped, or no order is walked by `deadline`."""
    if counted is None:
        return None
    task, costs = counted
    if (tour := _tour(task, costs)) is None:
        return None
    orders, apart = _TourOrders(task, costs, tour), []
    helping = _helpers(task, tour) if orders.complete else None
    for _ in range(TOUR_PLAN_TRIES if orders.complete else 0):
        if time.perf_counter() >= deadline or (ordered := orders.cheapest(tuple(apart))) is None:
            return None
        walked = _walked(task, costs, tour, orders, ordered[1], helping, deadline)
        if not isinstance(walked, frozenset):
            return None if walked is None else _named(task, walked)
        apart.append(walked)
    return None


def _helpers(task, tour: _Tour) -> tuple[list[int], dict]:
    """The steps a tour's walk may take before a pick or put: the hand's variables, and per
    position and what a step reads of them (None: nothing), the steps that may apply there: the
    moves, and of the picks and drops those that apply anywhere (a bag's)."""
    operators, roads = task.operators, tour.roads
    carried_ops = {i for o in tour.objects for i in (*o.picks, *o.drops)} | {i for puts in tour.puts for i in puts}
    hands, helpers = sorted({o.held[0] for o in tour.objects}), defaultdict(list)
    for at, ways in roads.graph.items():
        helpers[(at, None)] += [move for _, _, move in ways]
    for i in range(len(operators)):
        if i not in roads.moves and (i not in carried_ops or len(roads.sites(i)) > 1):
            read = next(((var, operators[i].pre[var]) for var in hands if var in operators[i].pre), None)
            for at in roads.sites(i):
                helpers[(at, read)].append(i)
    return hands, helpers


def _walked(task, costs: list[int], tour: _Tour, orders: _TourOrders, order: list[int], helping, deadline: float):
    """The operators of the walk through the events in `order` (see tour_plan) with the steps
    `helping` gives (_helpers); where a pick or put cannot be made to apply, the objects then
    carried (that one among them: a frozenset); None where the goal does not hold at the end."""
    operators, roads = task.operators, tour.roads
    state, plan = tuple(task.state), []
    carried = {k for k, first in enumerate(tour.firsts) if first is None}  # held at the start
    for j in order:
        k = orders.owners[j]
        targets = tour.puts[k] if j in orders.putting else tour.firsts[k]
        way = _arranged(task, costs, roads, state, helping, targets, deadline)
        if way is None:
            return frozenset(carried | {k})
        for i in way:
            state = _applied(state, operators[i])
        plan += way
        carried.symmetric_difference_update({k})
    at = tuple(state[var] for var in roads.order)
    distance = roads.route(at)
    end = min(_ends(task, roads), key=lambda end: distance.get(end, UNREACHABLE))
    if distance.get(end, UNREACHABLE) >= UNREACHABLE:
        return None
    for i in roads.path(at, end):
        state = _applied(state, operators[i])
    plan += roads.path(at, end)
    return plan if all(state[var] == value for var, value in task.goal) else None


def _applied(state: tuple, op) -> tuple:
    after = list(state)
    for _, var, value in op.effects:
        after[var] = value
    return tuple(after)


def _arranged(task, costs: list[int], roads: Roads, state: tuple, helping: tuple, targets, deadline: float):
    """The cheapest steps of the helpers from `state` after which one of `targets` applies, and
    that one: A* with the cheapest route to where one applies as its heuristic, ARRANGE_STATES
    states at most; None where none is found. `helping`: the hand's variables, and the helpers
    per position and what they read of them."""
    operators, (hands, helpers) = task.operators, helping
    to_target = roads.towards([at for i in targets for at in roads.sites(i)])

    def applies(i: int, here: tuple) -> bool:
        return all(here[var] == value for var, value in operators[i].pre.items())

    def position(here: tuple) -> tuple:
        return tuple(here[var] for var in roads.order)

    def estimate(here: tuple) -> int:
        return int(to_target[roads.place[position(here)]])

    best, came, tie = {state: 0}, {}, itertools.count()
    heap = [(estimate(state), next(tie), 0, state)]
    while heap and len(best) <= ARRANGE_STATES and time.perf_counter() < deadline:
        _, _, g, here = heapq.heappop(heap)
        if g > best[here]:
            continue
        if (done := next((i for i in targets if applies(i, here)), None)) is not None:
            way = [done]
            while here in came:
                here, i = came[here]
                way.append(i)
            return way[::-1]
        at = position(here)
        for i in (i for read in [None, *((var, here[var]) for var in hands)] for i in helpers.get((at, read), ())):
            if applies(i, here):
                after = _applied(here, operators[i])
                if g + costs[i] < best.get(after, g + costs[i] + 1) and (h := estimate(after)) < UNREACHABLE:
                    best[after], came[after] = g + costs[i], (here, i)
                    heapq.heappush(heap, (g + costs[i] + h, next(tie), g + costs[i], after))
    return None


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


def _picks_count(objects: list[Carried], puts: set[int]) -> bool:
    """Whether each pick costs a step of its own in the bounds: no operator is both a pick and
    one of the `puts`, nor a pick of two objects (one step, not two)."""
    picks = [i for o in objects for i in o.picks]
    return len(set(picks)) == len(picks) and set(picks).isdisjoint(puts)


def _effects(op) -> set[tuple[int, int]]:
    return {(var, value) for _, var, value in op.effects}


def _read_by_all(operators, chosen: list[int]) -> set[tuple[int, int]]:
    """The facts every one of the `chosen` operators reads (none where none is chosen)."""
    return set.intersection(*(set(operators[i].pre.items()) for i in chosen)) if chosen else set()


def _misplaced(task):
    """The moving part of `task` and its misplaced goals, each with the facts every put of it
    (operator that makes it true) reads off the moving part (one may say its object is held)
    and the puts; None where there is no moving part, the task has conditional effects, or no
    goal is misplaced. Of goals an operator makes true together only the first is kept: the
    bounds count a put per goal."""
    operators = task.operators
    position = moving_part(operators)
    if position is None or any(condition for op in operators for condition, _, _ in op.effects):
        return None
    misplaced = [(var, value) for var, value in sorted(task.goal) if var not in position and task.state[var] != value]
    goals, taken = [], set()
    for fact in misplaced:
        puts = [i for i, op in enumerate(operators) if fact in _effects(op)]
        if taken.isdisjoint(puts):  # one step that makes two goals true serves one of them here
            goals.append((fact, sorted(f for f in _read_by_all(operators, puts) if f[0] not in position), puts))
            taken.update(puts)
    return (position, goals) if goals else None


def _ends(task, roads: Roads) -> list[tuple]:
    """The positions where the agent may end: those the goal asks of the moving part."""
    asked = {roads.order.index(var): value for var, value in task.goal if var in roads.order}
    return [at for at in roads.graph if all(at[k] == value for k, value in asked.items())]


def _changers(operators) -> tuple[dict[int, set[int]], dict[tuple[int, int], set[int]]]:
    """Per variable, the operators that change it; per fact, those that make it true (from
    another value)."""
    changers, adders = defaultdict(set), defaultdict(set)
    for i, op in enumerate(operators):
        for _, var, value in op.effects:
            changers[var].add(i)
            if op.pre.get(var) != value:
                adders[(var, value)].add(i)
    return changers, adders


def _carried(task, costs: list[int], held: set[tuple[int, int]]) -> list[Carried]:
    """The object each of the `held` facts says the hand holds."""
    operators = task.operators
    changers, adders = _changers(operators)
    found = []
    for var, value in sorted(held):
        picks = tuple(sorted(adders[(var, value)]))
        drops = tuple(i for i in sorted(changers[var]) if operators[i].pre.get(var) == value)
        handled = set(picks) | set(drops)
        own = frozenset(v for i in handled for _, v, _ in operators[i].effects if changers[v] <= handled)
        unmade = frozenset(f for i in handled for f in _effects(operators[i]) if adders[f] <= handled)
        cheapest = min((costs[i] for i in picks), default=UNREACHABLE)
        found.append(Carried((var, value), picks, drops, own, unmade, cheapest))
    return found


def _exclusive(task, held: set[tuple[int, int]]) -> set[tuple[int, int]] | None:
    """Facts, the `held` ones among them, no two of which any reachable state holds; None where
    none are found. Found as Fast Downward's invariant synthesis finds them (at most one holds at
    the start; an operator that makes one true makes one only, and reads and changes another),
    from the held facts and a token every operator that makes one of them true reads and changes
    (a free hand), grown by what an operator gives for the one it makes true (the free hand a
    put makes true for the object it holds); else, where the held facts are values of one
    variable, those alone."""
    operators = task.operators
    making = [i for i, op in enumerate(operators) if any(f in held and op.pre.get(f[0]) != f[1] for f in _effects(op))]
    for token in [{fact} for fact in sorted(_read_by_all(operators, making) - held)] + [set()]:
        members = held | token
        if _closed(operators, members) and sum(task.state[var] == value for var, value in members) <= 1:
            return members
    return set(held) if len({var for var, _ in held}) <= 1 else None


def _seen_going(operators, carried: Carried, exclusive: set[tuple[int, int]]) -> bool:
    """Whether every operator that may end the fact that says `carried` is held reads it (is one
    of its drops): an operator that changes its variable, unless it reads another value of it or
    another of the `exclusive` facts (then the object is not held)."""
    var, value = carried.held
    for op in operators:
        if any(v == var and x != value for _, v, x in op.effects) and op.pre.get(var) != value:
            if op.pre.get(var) is None and not any(f in exclusive and f != carried.held for f in op.pre.items()):
                return False
    return True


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


def _picked_where_put(task, roads: Roads, carried: Carried) -> bool:
    """Whether every pick of the object that may follow a drop of it applies at one position
    only, the one where the drop does: the walks the object is held on then join."""
    for drop in carried.drops:
        for pick in _next_picks(task.operators, carried, drop):
            where = roads.sites(pick)
            if len(where) > 1 or roads.sites(drop) != where:
                return False
    return True


def _next_picks(operators, carried: Carried, drop: int) -> list[int]:
    """The picks of the object that may be the next after `drop`: those whose precondition on
    the object's own variables agrees with what the drop leaves there (nothing else changes
    them until the object is picked up again)."""
    left = {var: value for var, value in operators[drop].pre.items() if var in carried.own}
    left.update((var, value) for _, var, value in operators[drop].effects if var in carried.own)
    return [
        pick
        for pick in carried.picks
        if all(left.get(var, value) == value for var, value in operators[pick].pre.items() if var in carried.own)
    ]


def _undone_when_picked(operators, carried: Carried, puts, goal: tuple[int, int]) -> bool:
    """Whether the object, put down by any of `puts` (which make `goal` true), makes the goal
    false again when next picked up: then the put that serves the goal last is the object's
    last, and the object serves no other goal after it."""
    var, value = goal
    return all(
        any(v == var and x != value for _, v, x in operators[pick].effects)
        for put in puts
        for pick in _next_picks(operators, carried, put)
    )
