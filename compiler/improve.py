"""Plan improvement on tgc's ground task: a plan found fast, made short.

First the order of the plan's work is searched (`_reorder`): most steps of a Taskography plan
only move the agent, so the plan is cut into its *moves* (the steps of the effect component
that holds most of the plan: fluents that only those actions change) and its *work* (every
other step), and blocks of work are moved to other places in the sequence, every stretch of moves
between two work steps re-planned as a cheapest route (Dijkstra over the moving fluents, the
rest of the state fixed, as the moves cannot change it), and a stretch of work that comes back to
a state it left (but for the position: an item put down and picked up again) cut out. Where
no block move helps, objects are swapped in the work (another item to carry where the goal
names a class, another receptacle to fill: in every step that names either, or in one), each
step then the action that names the new object and applies where it is reached; where no
swap helps, a block of later work is done while the item in hand is stashed away (a step that
applies anywhere and one that undoes it: courier's bag), so that two things travel at once. With
restarts, iterated local search goes on kicking the best order (block moves, a swap, a stash) and
descending again until the deadline. Then two classical post-processing steps, repeated while
they help and time is left:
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

import functools
import heapq
import itertools
import operator
import random
import time
from collections import defaultdict
from dataclasses import dataclass

from tgc.passes.ground import GroundAction, GroundProblem

MAX_DEPTH = 4
MAX_STATES = 300_000  # states one neighbourhood search may hold (~100 MB): past it, the plan stays
MAX_BLOCK = 4  # work steps moved together (a pick, its put and the openings between)
KICK_MOVES = 3  # random block moves before each restart of the descent
KICK_SWAP_TRIES = 20  # random swaps tried for the one each kick makes
MAX_ROUTE_STATES = 20_000  # states one route search may settle: past it, no route is known there


class Clock:
    """When improvement stops: at a wall `deadline` (a budget: what is found then depends on
    the machine and its load), after `work` units (states generated, steps replayed: the same
    input gives the same plan on any machine), or at the first of both; a `floor` of units is
    done whatever the deadline (a budget's plan is never worse than the default's), and `cap`
    ends it all (the default's limit on a slow machine); iterated local search, where it
    runs, has `restarts` units of work more. `timed_out` says whether the wall ended it,
    `capped` whether the cap did."""

    def __init__(
        self,
        deadline: float | None = None,
        work: int | None = None,
        floor: int = 0,
        cap: float | None = None,
        restarts: int = 0,
    ):
        self.deadline, self.work, self.floor, self.cap, self.restarts = deadline, work, floor, cap, restarts
        self.spent, self.timed_out, self.capped = 0, False, False

    def restarting(self) -> None:
        """Iterated local search starts: the `restarts` units of work it has besides the rest."""
        if self.work is not None:
            self.work, self.restarts = self.work + self.restarts, 0

    def over(self, units: int = 1) -> bool:
        self.spent += units
        if self.work is not None and self.spent > self.work:
            return True
        now = time.perf_counter()
        if self.deadline is not None and now > self.deadline and self.spent >= self.floor:
            self.timed_out = True
            return True
        if self.cap is not None and now > self.cap:
            self.timed_out = self.capped = True
            return True
        return False

    @property
    def waits_until(self) -> float | None:
        """How long a caller may wait for what improvement needs (the ground task): to the cap
        where work is owed (a floor, or work without a deadline), else to the deadline."""
        return self.cap if self.cap is not None and (self.floor or self.deadline is None) else self.deadline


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


def _bits(mask: int) -> list[int]:
    """The fluents set in `mask`, lowest first."""
    found = []
    while mask:
        low = mask & -mask
        found.append(low.bit_length() - 1)
        mask ^= low
    return found


def _changes(op: _Op) -> int:
    """Every fluent `op` may change, conditional effects included."""
    mask = op.add | op.delete
    for _, _, add, delete in op.conditional:
        mask |= add | delete
    return mask


def _reads(op: _Op) -> int:
    mask = op.pre | op.pre_false
    for when, when_false, _, _ in op.conditional:
        mask |= when | when_false
    return mask


class _Index:
    """Actions by their lowest positive precondition fluent, so a state's successors come from
    the lists of the fluents it holds (and those with no positive precondition)."""

    def __init__(self, ops):
        self.by_fact: dict[int, list[_Op]] = defaultdict(list)
        self.free: list[_Op] = []
        for op in ops:
            (self.by_fact[(op.pre & -op.pre).bit_length() - 1] if op.pre else self.free).append(op)

    def successors(self, task: _Task, state: int):
        for fluent in _bits(state):
            for op in self.by_fact.get(fluent, ()):
                if task.applies(op, state):
                    yield op, task.apply(op, state)
        for op in self.free:
            if task.applies(op, state):
                yield op, task.apply(op, state)


class _Task:
    def __init__(self, grounded: GroundProblem):
        self.ops: dict[tuple, _Op] = {}
        for a in grounded.actions:
            add = _mask(a.add)
            conditional = tuple(
                (_mask(c.when), _mask(c.when_false), _mask(c.add), _mask(c.delete) & ~_mask(c.add))
                for c in a.conditional
            )
            cost = a.cost if grounded.metric else 1
            op = _Op(a, _mask(a.pre), _mask(a.pre_false), add, _mask(a.delete) & ~add, conditional, cost)
            self.ops[(a.name, a.args)] = op
        self.index = _Index(self.ops.values())
        self.init = _mask(grounded.init)
        self.goal, self.goal_false = _mask(grounded.goal), _mask(grounded.goal_false)
        self.fluents = grounded.fluents
        self.goal_objects = {name for f in (*grounded.goal, *grounded.goal_false) for name in self.fluents[f][1:]}

    def holds(self, state: int, need: int, need_false: int) -> bool:
        return state & need == need and not state & need_false

    def applies(self, op: _Op, state: int) -> bool:
        return self.holds(state, op.pre, op.pre_false)

    def apply(self, op: _Op, state: int) -> int:
        add, delete = op.add, op.delete
        for when, when_false, c_add, c_delete in op.conditional:
            if self.holds(state, when, when_false):
                add, delete = add | c_add, delete | c_delete
        return (state & ~(delete & ~add)) | add

    def is_goal(self, state: int) -> bool:
        return self.holds(state, self.goal, self.goal_false)

    def successors(self, state: int):
        return self.index.successors(self, state)

    def run(self, plan: list[_Op]) -> list[int] | None:
        """The states the plan visits, or None where a step does not apply."""
        states = [self.init]
        for op in plan:
            if not self.applies(op, states[-1]):
                return None
            states.append(self.apply(op, states[-1]))
        return states


_step_cost = operator.attrgetter("cost")


def _cost(plan) -> int:
    return sum(map(_step_cost, plan))


def _neighbourhood(task: _Task, states: list[int], depth: int, clock: Clock) -> list[_Op] | None:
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
        if len(best) > MAX_STATES:
            return None
        distance = near[state]
        if distance >= depth:
            continue
        successors = list(task.successors(state))
        if clock.over(1 + len(successors)):  # work: the states generated
            return None
        for op, successor in successors:
            near[successor] = min(near.get(successor, depth), distance + 1)
            cost = g + op.cost
            if cost < best.get(successor, cost + 1):
                best[successor] = cost
                parent[successor] = (state, op)
                heapq.heappush(queue, (cost, next(tie), successor))
    return None


def _beyond_the_work(task: _Task, states: list[int], depth: int, clock: Clock) -> bool:
    """Whether the neighbourhood search to `depth` would generate more states than the work
    left of a clock of work (the plan's states times their mean branching to the power
    `depth`): finding nothing shorter, as it then must, it would spend all of it for nothing
    (assembly's tasks branch ~100 ways: depth 2 around a 130-step plan is 1.3 million states)."""
    if clock.work is None:
        return False
    branching = sum(1 for state in states for _ in task.successors(state)) / len(states)
    return len(states) * branching**depth > clock.work - clock.spent


def _eliminate(task: _Task, plan: list[_Op], clock: Clock) -> list[_Op]:
    """Greedy action elimination: each step in turn is dropped with the later steps that no
    longer apply, wherever what remains still reaches the goal at a lower cost (each try
    replays the plan: its steps count as work)."""
    i = 0
    while i < len(plan) and not clock.over(2 * len(plan)):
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


def _moving_part(task: _Task, plan: list[_Op]) -> tuple[int, list[_Op]]:
    """The fluents and actions of the effect component (fluents joined wherever one action
    changes both) that holds most of the plan's steps: the agent's position, in a Taskography
    plan. (0, []) where every step of the plan is in it, as there is then no work to reorder,
    and where the component is no position (see _positional)."""
    parent: dict[int, int] = {}

    def root(fluent: int) -> int:
        while parent.get(fluent, fluent) != fluent:
            parent[fluent] = parent.get(parent[fluent], parent[fluent])
            fluent = parent[fluent]
        return fluent

    for op in task.ops.values():
        first, *rest = _bits(_changes(op)) or [None]
        for fluent in rest:
            top, other = root(first), root(fluent)
            if top != other:
                parent[other] = top

    def component(op: _Op):
        changed = _changes(op)
        return root((changed & -changed).bit_length() - 1) if changed else None

    counts = defaultdict(int)
    for op in plan:
        counts[component(op)] += 1
    counts.pop(None, None)
    if not counts:
        return 0, []
    chosen = max(counts, key=counts.get)
    if counts[chosen] == len(plan):
        return 0, []
    moves = [op for op in task.ops.values() if component(op) == chosen]
    if not all(map(_positional, moves)):
        return 0, []
    moving = 0
    for op in moves:
        moving |= _changes(op)
    return moving, moves


def _positional(op: _Op) -> bool:
    """Whether `op` moves a position: unconditionally, it makes false what it requires and
    true no more fluents than that, so the fluents a route can make true never grow in number
    and its searches stay within the positions. An action that may make more true (IPC
    assembly's `assemble`, whose conditional effect completes the whole and makes it available)
    would have them search combinations of its fluents, for no route."""
    return not op.conditional and op.delete & ~op.pre == 0 and op.add.bit_count() <= op.delete.bit_count()


class _OutOfTime(Exception):
    """The deadline passed inside a route search."""


class _Search:
    """Dijkstra over the moves from one state, settled as far as queries need and kept for
    the next query from the same state."""

    def __init__(self, routes: _Routes, source: int):
        self.routes, self.source = routes, source
        self.settled: list[tuple[int, int]] = []  # (cost, state), cheapest first
        self.best = {source: 0}
        self.parent: dict[int, tuple[int, _Op]] = {}
        self.tie = itertools.count()
        self.queue = [(0, next(self.tie), source)]

    def path(self, state: int) -> tuple[_Op, ...]:
        steps = []
        while state != self.source:
            state, op = self.parent[state]
            steps.append(op)
        return tuple(steps[::-1])

    def nearest(self, need: int, need_false: int) -> tuple[int, int, tuple[_Op, ...]] | None:
        """The cheapest state where `need` holds and `need_false` does not: its cost, the
        state and the route there."""
        holds = self.routes.task.holds
        for cost, state in self.settled:
            if holds(state, need, need_false):
                return cost, state, self.path(state)
        while self.queue and len(self.settled) < MAX_ROUTE_STATES:
            cost, _, state = heapq.heappop(self.queue)
            if cost > self.best[state]:
                continue
            self.settled.append((cost, state))
            successors = list(self.routes.successors(state))
            if self.routes.clock.over(1 + len(successors)):  # work: the states generated
                raise _OutOfTime
            for op, successor in successors:
                reached = cost + op.cost
                if reached < self.best.get(successor, reached + 1):
                    self.best[successor] = reached
                    self.parent[successor] = (state, op)
                    heapq.heappush(self.queue, (reached, next(self.tie), successor))
            if holds(state, need, need_false):
                return cost, state, self.path(state)
        return None


class _Routes:
    """Cheapest routes of moves from a state to one where a condition on the moving fluents
    holds. A route depends only on the moving fluents and those the moves read, so searches and
    answers are shared by every state alike in those."""

    def __init__(self, task: _Task, moving: int, moves: list[_Op], clock: Clock):
        self.task, self.moving, self.clock = task, moving, clock
        self.index = _Index(moves)
        self.relevant = moving
        for op in moves:
            self.relevant |= _reads(op)
        self.searches: dict[int, _Search] = {}
        self.answers: dict[tuple[int, int, int], tuple | None] = {}

    def successors(self, state: int):
        """Of a state the searches hold: the relevant fluents only, which are all moves read."""
        return self.index.successors(self.task, state)

    def route(self, state: int, need: int, need_false: int) -> tuple[int, int, tuple[_Op, ...]] | None:
        """The cheapest route from `state` to a state where `need` holds and `need_false` does
        not (both within the moving fluents): its cost, the state reached and the moves."""
        seen = state & self.relevant
        key = (seen, need, need_false)
        if key not in self.answers:
            search = self.searches.get(seen) or self.searches.setdefault(seen, _Search(self, seen))
            found = search.nearest(need, need_false)
            self.answers[key] = found and (found[0], found[1] & self.moving, found[2])
        found = self.answers[key]
        return found and (found[0], (state & ~self.moving) | found[1], found[2])


@dataclass
class _Schedule:
    """Work steps in order, each reached by its cheapest route: `states[k]` and `spent[k]` are
    the state and the cost of the routes so far before work step k's route (the last entry:
    before the route to the goal), `legs[k]` the route to step k (the last: to the goal)."""

    work: list[_Op]
    states: list[int]
    spent: list[int]
    legs: list[tuple[_Op, ...]]
    seen: dict[int, int]  # each state but for the moving fluents -> its index (one each: cycles are cut)

    @functools.cached_property
    def cost(self) -> int:
        return self.spent[-1] + _cost(self.legs[-1]) + _cost(self.work)

    @functools.cached_property
    def work_spent(self) -> list[int]:
        """Per work step k, what the work steps before it cost (one more entry: all)."""
        return list(itertools.accumulate(map(_step_cost, self.work), initial=0))

    @functools.cached_property
    def needed_after(self) -> list[int]:
        """Per work step k, the fluents work steps k on need (one more entry: none)."""
        needed = [0]
        for op in reversed(self.work):
            needed.append(needed[-1] | op.pre)
        return needed[::-1]

    def plan(self) -> list[_Op]:
        steps = []
        for leg, op in zip(self.legs, self.work):
            steps += [*leg, op]
        return steps + list(self.legs[-1])


class _Options:
    """The actions a renamed step may become, and those of them that apply in a state but for
    the moves, kept per state of the fluents they read (where the new object lies, mostly)."""

    def __init__(self, task: _Task, moving: int, candidates: tuple[_Op, ...]):
        self.task, self.moving, self.candidates = task, moving, candidates
        self.reads = 0
        for op in candidates:
            self.reads |= (op.pre | op.pre_false) & ~moving
        self.cost = min((op.cost for op in candidates), default=0)  # a bound on what the step costs
        self.seen: dict[int, tuple[_Op, ...]] = {}

    def applying(self, state: int) -> tuple[_Op, ...]:
        key = state & self.reads
        if key not in self.seen:
            holds, moving = self.task.holds, self.moving
            self.seen[key] = tuple(op for op in self.candidates if holds(key, op.pre & ~moving, op.pre_false & ~moving))
        return self.seen[key]


@dataclass(frozen=True)
class _Renamed:
    """A work step with two objects swapped in its arguments (another item to carry, another
    receptacle to fill): which ground action it becomes is chosen where it is reached, as what
    the new object's other arguments are (where it lies, what it is) depends on the state then.
    Of the actions it may become (see _Reorderer.swapped) that apply there but for the moves,
    one of the step's own action where one applies, then one that keeps most of its other
    arguments in their places, then the one reached by the cheapest route."""

    name: str  # the step's action
    args: tuple[str, ...]  # its arguments, swapped
    options: _Options  # the actions it may become

    @property
    def cost(self) -> int:
        return self.options.cost

    def resolve(self, routes: _Routes, state: int) -> _Op | None:
        applying = self.options.applying(state)
        if not applying:
            return None
        kept = {
            op: (op.action.name == self.name, sum(a == b for a, b in zip(op.action.args, self.args))) for op in applying
        }
        most, moving, best = max(kept.values()), routes.moving, None
        for op in applying:
            if kept[op] == most:
                found = routes.route(state, op.pre & moving, op.pre_false & moving)
                if found is not None and (best is None or found[0] < best[0]):
                    best = (found[0], op)
        return best and best[1]


def _realize(task, routes, work, prefix: _Schedule | None, start: int, bound: float):
    """`work` in that order, its routes re-planned from work step `start` on (those before as in
    `prefix`), and every stretch of work that leads back to a state it started from (apart from
    the moving fluents: a put and the pick that undoes it) cut out: a _Schedule costing less than
    `bound`, else None (also where a step cannot be reached or does not apply)."""
    done = prefix.work[:start] if prefix else []
    states = prefix.states[: start + 1] if prefix else [task.init]
    spent = prefix.spent[: start + 1] if prefix else [0]
    legs = prefix.legs[:start] if prefix else []
    moving = routes.moving
    # the states before `limit` are the prefix's, found in its `seen`; those reached here in `seen`
    kept, limit = (prefix.seen, start) if prefix else ({}, -1)
    seen = {} if prefix else {task.init & ~moving: 0}
    done_cost = prefix.work_spent[start] if prefix else 0
    rest_cost = _cost(itertools.islice(work, start, None))  # a bound, as a cut may drop some
    for op in itertools.chain(itertools.islice(work, start, None), (None,)):
        state, cost = states[-1], spent[-1]
        if isinstance(op, _Renamed):
            op = op.resolve(routes, state)
            if op is None:
                return None
        need, need_false = (task.goal, task.goal_false) if op is None else (op.pre, op.pre_false)
        if not task.holds(state, need & ~moving, need_false & ~moving):
            return None
        found = routes.route(state, need & moving, need_false & moving)
        if found is None or cost + found[0] + done_cost + rest_cost >= bound:
            return None
        legs.append(found[2])
        if op is None:
            return _Schedule(done, states, spent, legs, {s & ~moving: k for k, s in enumerate(states)})
        rest_cost -= op.cost
        after = task.apply(op, found[1])
        key = after & ~moving
        back = seen.get(key)
        if back is None and kept.get(key, limit + 1) <= limit:
            back = kept[key]
        if back is not None:  # a cycle of work: back to the state before work step `back`
            if back <= limit:  # into the prefix's states: none reached here stays
                limit = back
                seen.clear()
            else:
                for s in states[back + 1 :]:
                    seen.pop(s & ~moving, None)
            del done[back:], states[back + 1 :], spent[back + 1 :], legs[back:]
            done_cost = _cost(done)
            continue
        done.append(op)
        done_cost += op.cost
        seen[key] = len(states)
        states.append(after)
        spent.append(cost + found[0])
    raise AssertionError("unreachable: the goal's entry returns")


class _Reorderer:
    """Orders of a plan's work, each realized with its cheapest routes (see _realize)."""

    def __init__(self, task: _Task, moving: int, moves: list[_Op], clock: Clock):
        self.task, self.routes = task, _Routes(task, moving, moves, clock)
        self.naming: dict[str | int, list[_Op]] = defaultdict(list)  # the work actions that name an object, or a fluent
        self.fillers: dict[tuple[str, int], set[str]] = defaultdict(set)  # (name, position): objects
        for op in task.ops.values():
            if not _changes(op) & moving:
                for position, name in enumerate(op.action.args):
                    self.fillers[(op.action.name, position)].add(name)
                for name in set(op.action.args):
                    self.naming[name].append(op)
                for fluent in _bits(op.pre | op.add):
                    self.naming[fluent].append(op)
        self.fluent_of = {atom: fluent for fluent, atom in enumerate(task.fluents)}
        self.listed: tuple[list, list] = ([], [])  # a kick's swaps: the work they were last listed for, and they
        self.named: dict[tuple, _Options] = {}  # options(), kept
        self.swap_rng = random.Random(0)
        self.undoing = _undoing(task.ops.values(), moving)
        self.stashing = _Options(task, moving, tuple(self.undoing))

    def schedule(self, work: list[_Op], bound: float) -> _Schedule | None:
        return _realize(self.task, self.routes, work, None, 0, bound)

    def descend(self, best: _Schedule) -> _Schedule:
        """First improvement over moves of blocks of 1 to MAX_BLOCK work steps, where none
        helps over swaps, and where none helps over stashes, while any helps and time is left."""
        self.descent = best  # the best order so far, kept should a route search run out of time
        try:
            return self._descend(best)
        except _OutOfTime:
            return self.descent

    def _descend(self, best: _Schedule) -> _Schedule:
        improving = True
        while improving:
            improving = False
            for size in range(1, MAX_BLOCK + 1):
                for i in range(len(best.work) - size + 1):
                    work = best.work
                    block, rest = work[i : i + size], work[:i] + work[i + size :]
                    for j in range(len(rest) + 1):
                        if self.routes.clock.over(len(rest)):  # a realization replays the work
                            return best
                        if j == i or not block or self._fails_at_once(best, min(i, j), block[0] if j < i else rest[i]):
                            continue
                        moved = rest[:j] + block + rest[j:]
                        found = _realize(self.task, self.routes, moved, best, min(i, j), best.cost)
                        if found is not None:
                            best = self.descent = found
                            improving = True
                            break
            if not improving:
                for one, other, only in self.swaps(best.work):
                    if self.routes.clock.over():
                        return best
                    swapped = self.swapped(best, one, other, only)
                    found = swapped and self._cheaper(best, *swapped)
                    if found is not None:
                        best = self.descent = found
                        improving = True
                        break
            if not improving:
                for moved, first in self.stashed(best):
                    found = self._cheaper(best, moved, first)
                    if found is not None:
                        best = self.descent = found
                        improving = True
                        break
        return best

    def _cheaper(self, best: _Schedule, work: list, first: int) -> _Schedule | None:
        """`work` (its first step that differs from `best`'s: `first`) realized, where it costs
        less than `best`; else None."""
        if self.routes.clock.over(len(work)):  # a realization replays the work
            raise _OutOfTime
        return _realize(self.task, self.routes, work, best, first, best.cost)

    def _fails_at_once(self, best: _Schedule, start: int, op: _Op) -> bool:
        """Whether a reorder of `best`'s work whose first changed step is `op`, at `start`, is
        none cheaper by that step already (what _realize finds there, without building the
        order): it does not apply there but for the moves, or its route and the work cost
        as much as `best`."""
        task, routes, state = self.task, self.routes, best.states[start]
        if not task.holds(state, op.pre & ~routes.moving, op.pre_false & ~routes.moving):
            return True
        found = routes.route(state, op.pre & routes.moving, op.pre_false & routes.moving)
        return found is None or best.spent[start] + found[0] + best.work_spent[-1] >= best.cost

    def stash_sites(self, schedule: _Schedule) -> list[tuple[int, _Op, _Op]]:
        """Where the schedule may stash something away before a work step: (the step, a step
        that applies anywhere, as it reads no moving fluent, and one that undoes it), such as
        stowing the item in hand in a bag and taking it out again; one stash per action name
        and step (a bag's slots are alike)."""
        sites = []
        for j in range(len(schedule.work)):
            chosen: dict[str, _Op] = {}
            for op in self.stashing.applying(schedule.states[j]):
                chosen.setdefault(op.action.name, op)
            sites += [(j, stash, self.undoing[stash]) for stash in chosen.values()]
        return sites

    def stashed(self, schedule: _Schedule):
        """Orders with a block of work done while something is stashed away: at each stash site,
        each later block of 1 to MAX_BLOCK work steps brought before the site's step, the stash
        before it and its undoing after (work with the first changed step). The two cost steps,
        and pay where carrying two things at once shortens the walk; where nothing comes
        between them, _realize cuts them out again."""
        work = schedule.work
        for j, stash, back in self.stash_sites(schedule):
            for i in range(j, len(work)):
                for size in range(1, min(MAX_BLOCK, len(work) - i) + 1):
                    yield _stashed(work, j, stash, back, i, size), j

    def swaps(self, work: list[_Op]):
        """Objects to swap in the work, (one, other, step): in every step (step None) that
        names either, each object the work names with every other that fills a place the first
        fills there (the step it becomes may be another action: see swapped); in one step,
        each object with every other that fills its place.
        Objects the goal names are never swapped: the goal needs their own facts."""
        fixed = self.task.goal_objects
        places: dict[str, set[tuple[str, int]]] = defaultdict(set)
        for op in work:
            for position, name in enumerate(op.action.args):
                places[name].add((op.action.name, position))
        for name, where in places.items():
            if name not in fixed:
                others = set().union(*(self.fillers[place] for place in where)) - fixed - {name}
                for other in sorted(others):
                    if other not in places or name < other:
                        yield name, other, None
        for k, op in enumerate(work):
            for position, name in enumerate(op.action.args):
                if name not in fixed:
                    for other in sorted(self.fillers[(op.action.name, position)] - fixed - {name}):
                        yield name, other, k

    def linked(self, op: _Op, needed: int, swap: dict[str, str]) -> tuple[int, int] | None:
        """What links `op` to the plan's other steps (but for the moves), with the objects of
        `swap` swapped, as the step that takes its place must keep it: the facts it needs that
        are false at first (an earlier step made them true) and name a swapped object (the item
        a put holds; a receptacle an earlier step opened is the new step's to need or not), and
        those it makes true that later steps need (`needed`). None where a swapped fact is no
        fluent of the task."""
        fluents, moving = self.task.fluents, self.routes.moving
        needs = [f for f in _bits(op.pre & ~self.task.init & ~moving) if not swap.keys().isdisjoint(fluents[f][1:])]
        pre, add = self.renamed(needs, swap), self.renamed(_bits(op.add & needed & ~moving), swap)
        return None if pre is None or add is None else (pre, add)

    def renamed(self, fluents: list[int], swap: dict[str, str]) -> int | None:
        """The mask of `fluents` with the objects of `swap` swapped; None where one is no fluent."""
        mask = 0
        for fluent in fluents:
            atom = self.task.fluents[fluent]
            found = self.fluent_of.get((atom[0], *(swap.get(name, name) for name in atom[1:])))
            if found is None:
                return None
            mask |= 1 << found
        return mask

    def options(self, named: frozenset[str], pre: int, add: int) -> _Options:
        """The work actions, of any name, that name each object of `named`, need the fluents
        of `pre` and make those of `add` true."""
        key = (named, pre, add)
        if key not in self.named:
            shortest = min((self.naming.get(by, ()) for by in (*named, *_bits(pre | add))), key=len)
            found = tuple(
                c for c in shortest if named <= set(c.action.args) and c.pre & pre == pre and c.add & add == add
            )
            self.named[key] = _Options(self.task, self.routes.moving, found)
        return self.named[key]

    def swapped(self, schedule: _Schedule, one: str, other: str, only: int | None) -> tuple[list, int] | None:
        """The schedule's work with `one` and `other` swapped in every step that names either
        (or in step `only`), each step then an action, of its own name or another, that names
        the swapped objects and keeps what links it to the plan's other steps (see linked and
        _Renamed: the item a pick holds for the put after it, picked from wherever it lies),
        and the first step changed; None where a step has no action to become, or none of the
        first's applies where it stands (but for the moves)."""
        swap = {one: other, other: one}
        changed, first = list(schedule.work), None
        for k, op in enumerate(schedule.work):
            args = op.action.args
            if (one not in args and other not in args) or (only is not None and k != only):
                continue
            new = tuple(swap.get(a, a) for a in args)
            links = self.linked(op, schedule.needed_after[k + 1], swap)
            if links is None:
                return None
            options = self.options(frozenset(swap[a] for a in args if a in swap), *links)
            if not options.candidates or (first is None and not options.applying(schedule.states[k])):
                return None
            first = k if first is None else first
            changed[k] = _Renamed(op.action.name, new, options)
        return (changed, first) if first is not None else None

    def kick(self, schedule: _Schedule, rng: random.Random, moves: int = KICK_MOVES) -> _Schedule:
        """`schedule` after `moves` random block moves, one random swap and one random stash (a
        tried few each: where none gives a plan, none) that keep it a plan, whatever they cost
        (fewer where time runs out): where iterated local search restarts its descent. The swap
        draws from a random stream of its own, and a task with no stash sites draws none, so a
        task with neither gets the block moves it always got."""
        try:
            return self._stash_kick(self._swap_kick(self._kick(schedule, rng, moves)), rng)
        except _OutOfTime:
            return schedule

    def _stash_kick(self, schedule: _Schedule, rng: random.Random) -> _Schedule:
        """`schedule` with one random stash (see stashed) that keeps it a plan, of a tried few."""
        sites, work = self.stash_sites(schedule), schedule.work
        for _ in range(KICK_SWAP_TRIES if sites else 0):
            j, stash, back = rng.choice(sites)
            i = rng.randrange(j, len(work))
            moved = _stashed(work, j, stash, back, i, rng.randint(1, min(MAX_BLOCK, len(work) - i)))
            if self.routes.clock.over(len(moved)):  # a realization replays the work
                raise _OutOfTime
            found = _realize(self.task, self.routes, moved, schedule, j, float("inf"))
            if found is not None:
                return found
        return schedule

    def _swap_kick(self, schedule: _Schedule) -> _Schedule:
        if self.listed[0] != schedule.work:  # kicks start from the best order, which seldom changes
            self.listed = (schedule.work, list(self.swaps(schedule.work)))
            if self.routes.clock.over(len(self.listed[1])):  # work: the swaps listed
                raise _OutOfTime
        swaps = self.listed[1]
        for _ in range(KICK_SWAP_TRIES if swaps else 0):
            swapped = self.swapped(schedule, *self.swap_rng.choice(swaps))
            if self.routes.clock.over() or swapped is None:
                continue
            moved = _realize(self.task, self.routes, swapped[0], schedule, swapped[1], float("inf"))
            if moved is not None:
                return moved
        return schedule

    def _kick(self, schedule: _Schedule, rng: random.Random, moves: int) -> _Schedule:
        for _ in range(moves * 20):
            if moves == 0 or len(schedule.work) < 2:
                break
            size = rng.randint(1, min(MAX_BLOCK, len(schedule.work) - 1))
            i = rng.randrange(len(schedule.work) - size + 1)
            rest = schedule.work[:i] + schedule.work[i + size :]
            j = rng.randrange(len(rest) + 1)
            if j == i:
                continue
            order = rest[:j] + schedule.work[i : i + size] + rest[j:]
            moved = _realize(self.task, self.routes, order, schedule, min(i, j), float("inf"))
            if moved is not None:
                schedule, moves = moved, moves - 1
        return schedule


def _stashed(work: list[_Op], j: int, stash: _Op, back: _Op, i: int, size: int) -> list[_Op]:
    """`work` with its steps i to i + size done before step j (i >= j), between `stash` and
    `back`."""
    return [*work[:j], stash, *work[i : i + size], back, *work[j:i], *work[i + size :]]


def _undoing(ops, moving: int) -> dict[_Op, _Op]:
    """Of the actions that neither read nor change a moving fluent and have no conditional
    effects, each that another such undoes (makes true what it makes false and false what it makes true), with one
    that does."""
    anywhere = [op for op in ops if op.add and not op.conditional and not (_reads(op) | _changes(op)) & moving]
    by_change: dict[tuple[int, int], _Op] = {}
    for op in anywhere:
        by_change.setdefault((op.add, op.delete), op)
    return {op: by_change[(op.delete, op.add)] for op in anywhere if (op.delete, op.add) in by_change}


def _reorderer(task: _Task, plan: list[_Op], clock: Clock) -> _Reorderer | None:
    """The reorderer of the plan's moves and work, or None where the plan has no moves."""
    moving, moves = _moving_part(task, plan)
    return _Reorderer(task, moving, moves, clock) if moving else None


def _reorder(reorderer: _Reorderer, plan: list[_Op], restarts: bool, patience: int | None = None) -> list[_Op]:
    """The plan with blocks of its work moved where the routes between them cost least: a
    descent, and with `restarts` iterated local search (kick the best order, descend again,
    keep what is cheaper) until the clock ends or, with `patience`, that many kicks in a row
    have found nothing cheaper."""
    moving = reorderer.routes.moving
    work = [op for op in plan if _changes(op) and not _changes(op) & moving]
    try:
        first = reorderer.schedule(work, _cost(plan) + 1)
    except _OutOfTime:
        return plan
    if first is None:
        return plan
    best = reorderer.descend(first)
    rng = random.Random(0)
    stale = 0
    while restarts and stale != patience and not reorderer.routes.clock.over():
        found = reorderer.descend(reorderer.kick(best, rng))
        stale = 0 if found.cost < best.cost else stale + 1
        if found.cost <= best.cost:
            best = found
    return best.plan()


def improve(
    grounded: GroundProblem,
    steps: list[tuple[str, tuple[str, ...]]],
    deadline: float | None = None,
    depth: int = MAX_DEPTH,
    restarts: bool = False,
    clock: Clock | None = None,
    patience: int | None = None,
    others: tuple[list[tuple], ...] = (),
) -> list[tuple] | None:
    """A plan of `grounded` no costlier than `steps` ((action, args) pairs, a plan of it): its
    work reordered, then neighbourhood searches to `depth` and action elimination, until
    `deadline` (perf_counter seconds; or `clock`'s end) or until nothing more helps; with
    `restarts`, the rest goes to iterated local search over the order (with `patience`: until
    that many kicks in a row find nothing cheaper). Where one of `others` (plans found another
    way) is a cheaper plan, it is improved instead. None where the steps are not a plan of this
    ground task."""
    clock = clock or Clock(deadline)
    task = _Task(grounded)
    plan = _plan_of(task, steps)
    if plan is None:
        return None
    for other in map(functools.partial(_plan_of, task), others):
        if other is not None and _cost(other) < _cost(plan):
            plan = other
    reorderer = _reorderer(task, plan, clock)
    if reorderer is not None:
        plan = _shorter(plan, _reorder(reorderer, plan, restarts=False))
    plan = _eliminate(task, plan, clock)
    states, level = task.run(plan), 1
    while level <= depth and not clock.over() and not _beyond_the_work(task, states, level, clock):
        found = _neighbourhood(task, states, level, clock)
        if found is None:
            break
        found = _eliminate(task, found, clock)
        if _cost(found) < _cost(plan):
            plan, states = found, task.run(found)
        else:
            level += 1
    if restarts and reorderer is not None:
        clock.restarting()
        plan = _eliminate(task, _shorter(plan, _reorder(reorderer, plan, restarts=True, patience=patience)), clock)
    return [(op.action.name, op.action.args) for op in plan]


def _plan_of(task: _Task, steps: list[tuple]) -> list[_Op] | None:
    """`steps` ((action, args) pairs) as the task's operators, where they are a plan of it."""
    plan = [task.ops[step] for step in steps if step in task.ops]  # the rest change nothing
    states = task.run(plan)
    return plan if states is not None and task.is_goal(states[-1]) else None


def _shorter(plan: list[_Op], other: list[_Op]) -> list[_Op]:
    return other if _cost(other) < _cost(plan) else plan
