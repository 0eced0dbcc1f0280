"""An operator-counting lower bound (Pommerening, Röger, Helmert and Bonet 2014): the least cost of
operator counts Y ≥ 0 that hit every landmark LM-cut finds in the initial state (Σ over a
landmark's operators ≥ 1) and obey the state equation of every fact (what the operators may
produce, less what they surely consume, is at least what the goal asks beyond the initial state).
Each constraint holds for the counts of any plan, so the LP's optimum is at most the optimal
plan's cost; it is at least LM-cut's value (its cost partition is a solution of the dual), and
the state equation adds what LM-cut's delete relaxation loses: an agent that goes to a place
must leave it again to reach the next.

Its integer version (Imai and Fukunaga 2015) adds a delete-relaxed plan among the operators
counted, so that the places the counts visit are reached from the start, not loops apart; any
plan gives a solution of that too. HiGHS's branch and bound proves a bound on it however soon it
is stopped.

Read on tgc's SAS+ task (tgc.backends.sas), solved by HiGHS through scipy.
"""

from __future__ import annotations

import heapq
import logging
import math
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

INFINITY = math.inf
CHILD_START = 3.0  # seconds the solver's process may take to start (Python, numpy, scipy) past its limits
log = logging.getLogger(__name__)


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


@dataclass(frozen=True)
class Budget:
    """What the counting bound may spend: LM-cut `landmark_seconds` from its start (the
    landmarks found then are landmarks still), all of it until `until` (time.perf_counter();
    the LP has a second at least), the integer program too where `integer`, its solver's
    process `memory_mb` at most; `stop` (a threading.Event) ends that process early."""

    landmark_seconds: float = INFINITY
    until: float = INFINITY
    integer: bool = False
    memory_mb: int | None = None
    stop: threading.Event | None = None


def counting_bounds(task, costs: list[int], budget: Budget = Budget()) -> tuple[int | None, int | None]:
    """The LP bound of `task` (tgc.backends.sas.pruned_task's) with these operator costs, and
    what its integer program (_add_relaxed_plan) proves within the budget (None where not asked
    or nothing proved), each rounded up; (None, None) where the delete relaxation reaches no
    goal (no plan: the caller's search says so). HiGHS solves them in a process of its own
    (see _solve)."""
    relaxed = delete_relaxation(task)
    cut = lm_cut(relaxed, costs, time.perf_counter() + budget.landmark_seconds)
    if cut is None:
        return None, None
    return _solve(task, relaxed, cut[0], costs, budget)


def operator_counting_bound(task, costs: list[int], budget: Budget = Budget()) -> int | None:
    """The larger of counting_bounds' two (None where the LP has none)."""
    lp, integer = counting_bounds(task, costs, budget)
    return None if lp is None else max(lp, integer or 0)


def lm_cut(relaxed: Relaxation, costs: list[int], deadline: float = INFINITY):
    """LM-cut's landmarks (sets of operators) of the delete relaxation from its initial facts,
    and its value (the sum of their costs): each round, h_max with the costs left, the cut
    between what the initial facts reach and the facts from which the goal is reached at no
    cost (along each operator's most costly precondition), its cheapest operator's cost taken
    off them all; until the goal costs nothing or `deadline`. None where h_max finds the goal
    unreachable."""
    count = len(relaxed.facts)
    top, goal_fact = count, count + 1  # a fact every operator's precondition holds, and the goal's
    pre = [p or [top] for p in [*relaxed.pre, relaxed.goal]]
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


class _Program:
    """Linear constraints `lower ≤ Σ terms ≤ upper` over numbered columns, built row by row."""

    def __init__(self, columns: int):
        self.columns = columns
        self.rows: list[int] = []
        self.entries: list[int] = []
        self.values: list[float] = []
        self.lower: list[float] = []
        self.upper: list[float] = []

    def add(self, terms: dict[int, float], lower: float, upper: float = INFINITY) -> None:
        for column, value in terms.items():
            self.rows.append(len(self.lower))
            self.entries.append(column)
            self.values.append(value)
        self.lower.append(lower)
        self.upper.append(upper)

    def column(self) -> int:
        self.columns += 1
        return self.columns - 1

    def save(self, path: Path, objective: list[float], bounds, integral: list[bool], **more) -> None:
        import numpy as np

        np.savez(
            path,
            rows=np.asarray(self.rows, dtype=np.int64),
            entries=np.asarray(self.entries, dtype=np.int64),
            values=np.asarray(self.values),
            lower=np.asarray(self.lower),
            upper=np.asarray(self.upper),
            objective=np.asarray(objective, dtype=float),
            bounds=np.asarray(bounds, dtype=float),
            integral=np.asarray(integral, dtype=int),
            **{key: np.asarray(value) for key, value in more.items()},
        )


def _minimise(matrix, lower, upper, objective, bounds, integral, seconds: float) -> float | None:
    """HiGHS's optimum of `objective`, or where stopped at `seconds` the bound its branch and
    bound had proved (None where it proved none or found the program infeasible)."""
    from scipy.optimize import Bounds, LinearConstraint, milp

    result = milp(
        objective,
        constraints=LinearConstraint(matrix, lower, upper) if matrix.shape[0] else None,
        integrality=integral,
        bounds=Bounds(*bounds),
        options={"time_limit": min(max(seconds, 0.1), 1e6)},
    )
    if not integral.any():  # an LP stopped early has no bound; infeasible: no counts fit, no plan
        return result.fun if result.status == 0 else None
    if result.status not in (0, 1):  # infeasible, as the LP
        return None
    proved = getattr(result, "mip_dual_bound", None)  # the branch and bound's, stopped or not
    return proved if proved is not None and math.isfinite(proved) else None


def _solve(task, relaxed: Relaxation, landmarks, costs, budget: Budget):
    """counting_bounds' two bounds: the LP's optimum (a second at least) and, where the budget
    leaves time, the integer program's proved bound, rounded up (the costs are integers: so is
    any plan's). HiGHS runs in a child process (`python -m tgc.lpbound PROGRAM`), whose output
    is its own: it prints to the standard output on some limits, which would land in tgc's
    (`tgc plan --json`)."""
    from tgc.backends.planners.runner import run_limited

    program = _counting_program(task, relaxed, landmarks)
    if not program.lower:  # nothing asks for an operator: the goal holds
        return 0, 0
    operators, counted_rows = program.columns, len(program.lower)
    now = time.perf_counter()
    seconds = max(1.0, budget.until - now)
    integer_seconds = budget.until - now if budget.integer else 0.0
    bounds, integral = ([0.0] * operators, [INFINITY] * operators), [False] * operators
    if integer_seconds > 0:
        bounds, integral = _add_relaxed_plan(program, relaxed)
    objective = list(costs) + [0.0] * (program.columns - operators)
    with tempfile.TemporaryDirectory(prefix="tgc-counting-") as tmp:
        saved = Path(tmp) / "program.npz"
        program.save(saved, objective, bounds, integral, operators=operators, counted_rows=counted_rows)
        ends = time.time() + integer_seconds  # the clock the child shares: its start-up is inside
        command = [sys.executable, "-m", "tgc.lpbound", str(saved), str(seconds), repr(ends)]
        limit = seconds + CHILD_START
        limit = limit if math.isfinite(limit) else None
        run = run_limited(command, Path(tmp), limit, budget.memory_mb, stop=budget.stop)
    found = dict(line.split() for line in run.stdout.splitlines() if line.startswith(("lp ", "integer ")))
    lp, integer = (found.get(key, "none") for key in ("lp", "integer"))
    if lp == "none":
        if not run.timed_out and run.returncode != 0:
            log.debug("the counting bound's solver failed (exit %s): %s", run.returncode, run.tail())
        return None, None
    return math.ceil(float(lp) - 1e-6), None if integer == "none" else math.ceil(float(integer) - 1e-6)


def _counting_program(task, relaxed: Relaxation, landmarks) -> _Program:
    """The LP's constraints over one count per operator: a landmark's operators sum to one at
    least; for every fact, what may make it true less what surely makes it false covers what
    the goal asks beyond the initial state."""
    program = _Program(len(task.operators))
    for landmark in landmarks:
        if landmark:
            program.add(dict.fromkeys(landmark, 1.0), 1.0)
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
            program.add(terms, float(need))
    return program


def _solve_saved(path: str, seconds: float, integer_ends: float) -> None:
    """In the child: the saved program's LP (its counts and their rows), then, until
    `integer_ends` (time.time()) where that is later, the whole as an integer program; each
    value printed as it is found."""
    import numpy as np
    from scipy.sparse import coo_matrix

    saved = np.load(path)
    shape = (len(saved["lower"]), len(saved["objective"]))
    matrix = coo_matrix((saved["values"], (saved["rows"], saved["entries"])), shape=shape).tocsr()
    operators, rows = int(saved["operators"]), int(saved["counted_rows"])
    objective, lower, upper, bounds = saved["objective"], saved["lower"], saved["upper"], saved["bounds"]
    lp = _minimise(
        matrix[:rows, :operators],
        lower[:rows],
        upper[:rows],
        objective[:operators],
        bounds[:, :operators],
        np.zeros(operators, dtype=int),
        seconds,
    )
    print("lp", "none" if lp is None else repr(lp), flush=True)
    integer_seconds = integer_ends - time.time()
    if lp is not None and integer_seconds > 0 and saved["integral"].any():
        proved = _minimise(matrix, lower, upper, objective, bounds, saved["integral"], integer_seconds)
        print("integer", "none" if proved is None else repr(proved), flush=True)


def _add_relaxed_plan(program: _Program, relaxed: Relaxation):
    """Add to the program over operator counts a delete-relaxed plan among the operators
    counted (Imai and Fukunaga 2015): each operator used (counted at least once) has its
    preconditions achieved, each fact achieved and not initial has a first achiever used, and
    times order every first achiever before its fact and every fact before its users (no
    circular support). Any plan gives one: its counts, the operators it uses, the facts it
    makes, and the order in which it first uses each. Returns the columns' bounds and which are
    integers (all but the times); the counts (the program's first columns) stay ≥ 0."""
    operators, count = len(relaxed.pre), len(relaxed.facts)
    latest = operators + 1  # no first use comes later: the times of a plan's first uses rank them
    used = [program.column() for _ in range(operators)]
    made = [program.column() for _ in range(count)]
    fact_time = [program.column() for _ in range(count)]
    use_time = [program.column() for _ in range(operators)]
    first: dict[int, list[int]] = {f: [] for f in range(count)}
    for o in range(operators):
        program.add({o: 1.0, used[o]: -1.0}, 0.0)  # counted where used
        for f in relaxed.pre[o]:
            program.add({made[f]: 1.0, used[o]: -1.0}, 0.0)
            program.add({use_time[o]: 1.0, fact_time[f]: -1.0}, 0.0)
        for f in relaxed.add[o]:
            if f in relaxed.init:
                continue
            achiever = program.column()
            first[f].append(achiever)
            program.add({used[o]: 1.0, achiever: -1.0}, 0.0)
            program.add({fact_time[f]: 1.0, use_time[o]: -1.0, achiever: -latest}, 1.0 - latest)
    for f, achievers in first.items():
        if f not in relaxed.init:
            program.add(dict.fromkeys(achievers, 1.0) | {made[f]: -1.0}, 0.0)
    lower = [0.0] * program.columns
    upper = [INFINITY] * operators + [1.0] * (program.columns - operators)
    integral = [True] * program.columns
    for f in (*relaxed.goal, *relaxed.init):
        lower[made[f]] = 1.0
    for column in (*fact_time, *use_time):
        upper[column] = latest
        integral[column] = False
    return (lower, upper), integral


if __name__ == "__main__":
    _solve_saved(sys.argv[1], float(sys.argv[2]), float(sys.argv[3]))
