"""Lower bounds on a problem's optimal cost (its length where it is judged by length): what
`tgc plan --bound` and `tgc bench --bound` report beside a plan, so that its distance from the
optimum is a measured number.

Every bound here is sound for the full problem. Each searches the problem of a SCRUB mode the
domain declares to keep an optimal plan (`scrub: optimal:`, which `tgc scrub --check` tests):
the same optimum on fewer objects, so deeper in the same time; else the full problem. Where one
hand carries the goal's objects one at a time (rearrangement; tgc.transport says when), A* over
the task with its moves contracted into routes and the transport bound as heuristic goes first,
for three quarters of the seconds at most (its f-layers outgrow LM-cut's): where it finishes,
and the full problem accepts its plan at the same cost, that is the optimum (official
rearrangement(10): seconds). Else Fast Downward's A*
with LM-cut, an admissible heuristic, searches with re-opening, so every state it expands has
f = g + h no greater than the optimal cost: where it finishes, its plan's cost is the optimum;
where its time ends, the largest f it reached (at least h of the initial state) is a lower
bound. Features LM-cut takes no part of are compiled away first, as for fd-opt-lmcut (the one
action a goal that is not a conjunction adds is taken off the bound); where they cannot be
(recursive derived predicates), A* searches blind (h = 0: its f-layers are the costs it has
explored to). Where neither finishes, the bound is the largest of their f-layers (the transport
search's first is the transport bound) and two bounds on the same problem's SAS+ task, found
beside the search on the other core: tgc.transport's tour bound (where a bag carries more than
the hand, as in courier), then tgc.lpbound's operator-counting bound (LM-cut's landmarks and the state
equation, a quarter of the seconds at most going to the landmarks, then the integer program with
relaxed plans for the seconds left; its solver stops where A* decides the problem first).
"""

from __future__ import annotations

import dataclasses
import re
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from tgc import ir
from tgc.errors import Source, TgcError

BOUND_PLANNER = "fd-opt-lmcut"
BLIND_PLANNER = "fd-lama-first"  # only what it is handed (all of ADL): the search is blind A*
LP_SHARE = 0.25  # of the bound's seconds, at most, for LM-cut's landmarks of the counting bound
COUNTING_SOURCE = "the operator-counting bound (LM-cut's landmarks, the state equation, relaxed plans)"
TOUR_SOURCE = "the tour bound (the cheapest order of each object's first pick and goal put, and letting go between)"
TRANSPORT_SHARE = 0.75  # of the bound's seconds, at most, for the transport search (before A* with LM-cut)
TRANSPORT_SEARCH = "A* over the moves contracted, with the transport bound"
STATES_PER_MB = 1000  # states the transport search keeps per MB it may use (about a kilobyte each)
LATE = 5.0  # seconds past the deadline the counting bound may take before it is not waited for
F_LAYER = re.compile(r"\bf = (\d+)")
ROOT = re.compile(r"Initial heuristic value for \w+: (\d+|infinity)")


@dataclass(frozen=True)
class Bound:
    """A lower bound on the optimal cost (None where there is no plan to bound: unsolvable, or
    the search failed before its first heuristic value), whether it is the optimum itself, how
    it was found, and its seconds."""

    value: int | None
    optimum: bool
    source: str
    seconds: float


def gap(cost: int | None, bound: int | None) -> float | None:
    """How far a plan's cost lies above a lower bound, as a share of the bound (0.05 is 5 %)."""
    if cost is None or bound is None:
        return None
    if bound == 0:
        return 0.0 if cost == 0 else None
    return (cost - bound) / bound


def lower_bound(domain: ir.Domain, problem: ir.Problem, seconds: float, memory_mb: int | None = None) -> Bound:
    """The best lower bound A* with LM-cut reaches on `problem` within `seconds` (see the
    module's docstring)."""
    from tgc.backends.planners import planner
    from tgc.passes.costs import drop_costs
    from tgc.passes.scrub import optimal_mode, scrub
    from tgc.validate import validate_plan

    start = time.perf_counter()
    if validate_plan(domain, problem, []):
        return Bound(0, True, "the goal holds initially", 0.0)
    mode = optimal_mode(domain)
    try:
        target = scrub(domain, problem, mode) if mode else problem
    except TgcError:  # the relations do not apply to this problem: the full one, then
        mode, target = None, problem
    where = (
        f"the SCRUBbed problem ({mode}: {len(target.objects)} of {len(problem.objects)} objects; the domain's "
        "scrub: optimal: declares its optimum the full problem's)"
        if mode
        else "the full problem"
    )
    searched = (domain, target) if ir.judged_by_cost(domain, target) else drop_costs(domain, target)
    engine, heuristic, search = planner(BOUND_PLANNER), "lmcut()", "A* with LM-cut"
    try:
        handed = engine.prepare(*searched)
    except TgcError:  # what LM-cut takes no part of cannot be compiled away: blind A* takes it all
        engine, heuristic, search = planner(BLIND_PLANNER), "blind()", "blind A*"
        handed = engine.prepare(*searched)
    offset = _goal_action_cost(handed.domain)
    deadline = start + seconds
    counted = counted_task(*searched)
    optimum, reached = _transport_search(domain, problem, counted, start + seconds * TRANSPORT_SHARE, memory_mb)
    if optimum is not None:
        return Bound(optimum, True, f"optimum: {TRANSPORT_SEARCH} solved {where}", time.perf_counter() - start)
    if reached is None and (met := _tour_met(domain, problem, counted, deadline)) is not None:
        how = f"optimum: {TOUR_SOURCE}, met by a walk of its order, of {where}"
        return Bound(met, True, how, time.perf_counter() - start)
    found = (reached, f"{TRANSPORT_SEARCH}: the f-layer reached") if reached else (None, None)
    counting = _Counting(counted, found, seconds * LP_SHARE, deadline, memory_mb)

    def options() -> list[str]:  # called once the task is translated: the search's time is what is left
        left = max(1, int(deadline - time.perf_counter()))
        return ["--search", f"astar({heuristic}, max_time={left})"]

    try:  # however the bound ends (an answer, a solver past its time, an interrupt), the solver goes
        with tempfile.TemporaryDirectory(prefix="tgc-bound-") as tmp:
            work = Path(tmp)
            run = engine.run_ir(handed.domain, handed.problem, work, seconds + 5, memory_mb, options)
            result = engine.result_of(run, work, memory_mb)
        spent = time.perf_counter() - start
        if result.status == "solved" and result.plan is not None:
            from tgc.validate import parse_plan

            steps = handed.restore(parse_plan(Source("bound plan", result.plan)))
            verdict = validate_plan(domain, problem, steps)
            if verdict:
                return Bound(verdict.cost, True, f"optimum: {search} solved {where}", spent)
        if result.status == "unsolvable":
            return Bound(None, True, f"none: {search} proved {where} unsolvable", spent)
        root = ROOT.search(run.stdout)
        if root and root.group(1) == "infinity":
            return Bound(None, True, f"none: {search} proved {where} unsolvable at the initial state", spent)
        reached = [int(f) for f in F_LAYER.findall(run.stdout)] + ([int(root.group(1))] if root else [])
        value = max(0, max(reached) - offset) if reached else None
        counted, counted_source = counting.value(deadline + LATE)
        spent = time.perf_counter() - start
        if counted is not None and (value is None or counted > value):
            beyond = f"beyond {search}'s {value}" if reached else f"{search} reached no heuristic value"
            return Bound(counted, False, f"{counted_source} of {where} ({beyond})", spent)
        if value is None:
            ended = "its time ended" if result.status == "timeout" else f"it ended in {result.status}"
            return Bound(None, False, f"none: {search} reached no heuristic value on {where} ({ended})", spent)
        how = "f-layer" if len(reached) > 1 else "heuristic value of the initial state"
        return Bound(value, False, f"{search}: the {how} reached on {where}", spent)
    finally:
        counting.stop()


class _Counting(threading.Thread):
    """task_bounds of the problem, found while A* runs (its process has a core of its own, as
    has the counting bound's solver). What it runs is imported first, here: a thread that holds
    a module's import lock when the planner is forked would leave the child waiting on it.
    `stop()` ends its solver: lower_bound calls it however it ends."""

    def __init__(self, counted, found: tuple, landmark_seconds: float, until: float, memory_mb: int | None):
        import numpy  # noqa: F401 - imported before the fork, as all task_bounds runs
        import scipy.optimize  # noqa: F401

        from tgc import lpbound, transport  # noqa: F401
        from tgc.backends import sas  # noqa: F401
        from tgc.backends.planners import runner  # noqa: F401
        from tgc.passes import ground  # noqa: F401

        super().__init__(daemon=True)
        self.counted, self.found, self.failed = counted, found, None
        self.budget = lpbound.Budget(landmark_seconds, until, True, memory_mb, threading.Event())
        self.start()

    def run(self) -> None:
        try:
            for value, source in task_bounds(self.counted, self.budget):
                if self.found[0] is None or value > self.found[0]:
                    self.found = value, source
        except Exception as exc:  # raised in the caller's thread
            self.failed = exc

    def value(self, until: float) -> tuple[int | None, str | None]:
        """The largest bound found by `until` (time.perf_counter(), waited for) and what found it;
        (None, None) where none is."""
        self.join(max(0.0, until - time.perf_counter()))
        if self.failed is not None:
            raise self.failed
        return self.found

    def stop(self) -> None:
        self.budget.stop.set()


def task_bounds(counted, budget=None):
    """Yields bounds on `counted` (counted_task's: a SAS+ task and its costs, or None where tgc
    cannot ground or translate the problem), each as it is found with what found it:
    tgc.transport's tour bound, then tgc.lpbound's operator-counting bound within `budget` (a
    tgc.lpbound.Budget: by default the LP alone); nothing where none finds one (the relaxation
    reaches no goal: the search decides that case). The transport bound is not among them: where
    it holds, lower_bound's transport search has already reached at least it (its first f)."""
    from tgc.lpbound import Budget, operator_counting_bound
    from tgc.transport import tour_bound

    if counted is None:
        return
    task, costs = counted
    if task.verdict is not None:  # decided without a search: the goal holds, or is out of reach
        yield from [(0, COUNTING_SOURCE)] if task.verdict == "solved" else []
        return
    if (toured := tour_bound(task, costs)) is not None:
        yield toured, TOUR_SOURCE
    if (counting := operator_counting_bound(task, costs, budget or Budget())) is not None:
        yield counting, COUNTING_SOURCE


def _transport_search(domain: ir.Domain, problem: ir.Problem, counted, until: float, memory_mb: int | None):
    """tgc.transport's cheapest_plan on `counted` where it is so shaped, until `until`: (the
    optimum, None) where it finishes with a plan the full problem accepts at the same cost, else
    (None, the largest f it reached, or None where it is not so shaped)."""
    from tgc.transport import MAX_STATES, cheapest_plan, transport
    from tgc.validate import parse_plan, validate_plan

    if counted is None or counted[0].verdict is not None or (shaped := transport(*counted)) is None:
        return None, None
    task = counted[0]
    states = MAX_STATES if memory_mb is None else min(MAX_STATES, memory_mb * STATES_PER_MB)
    found = cheapest_plan(task, shaped, until, states)
    if found.plan is not None:
        text = "\n".join(f"({task.operators[i].name})" for i in found.plan)
        verdict = validate_plan(domain, problem, parse_plan(Source("the transport search's plan", text)))
        if verdict and verdict.cost == found.cost:
            return found.cost, None
    return None, found.reached


def _tour_met(domain: ir.Domain, problem: ir.Problem, counted, until: float) -> int | None:
    """The tour bound of `counted` where tgc.transport's tour_plan walks its order by `until` in
    a plan the full problem accepts at that cost (the bound is then the optimum); else None."""
    from tgc.transport import tour_bound, tour_plan
    from tgc.validate import Step, validate_plan

    if counted is None or counted[0].verdict is not None or (bound := tour_bound(*counted)) is None:
        return None
    walked = tour_plan(counted, until)
    verdict = walked is not None and validate_plan(domain, problem, [Step(*step) for step in walked])
    return bound if verdict and verdict.cost == bound else None


def counted_task(domain: ir.Domain, problem: ir.Problem):
    """tgc's SAS+ task of the problem and its operators' costs (see counted_of); None where
    tgc cannot ground or translate it."""
    from tgc.passes.ground import ground

    try:
        grounded = ground(domain, problem)
    except TgcError:
        return None
    return counted_of(grounded)


def counted_of(grounded):
    """The SAS+ task of a ground task (tgc.backends.sas.pruned_task) and its operators' costs
    (the actions' own where it is judged by cost, else steps); None where tgc cannot translate
    it."""
    from tgc.backends.sas import pruned_task

    try:
        task = pruned_task(grounded)
    except TgcError:
        return None
    return task, [op.cost if grounded.metric else 1 for op in task.operators]


def _goal_action_cost(domain: ir.Domain) -> int:
    """What the action a goal that is not a conjunction compiles to (tgc.passes.strips) adds to
    every plan's cost: 0 where the domain has costs (it costs nothing), else a step."""
    from tgc.passes.strips import GOAL_ACTION

    if not any(a.name == GOAL_ACTION for a in domain.actions):
        return 0
    return 0 if domain.has_costs else 1


def as_fields(bound: Bound | None, cost: int | None) -> dict:
    """The report's fields of `bound` for a plan of `cost`: the keys of `tgc plan --json` and
    of bench rows (lower_bound, lower_bound_optimum, _source, _seconds, and the gap)."""
    if bound is None:
        return {}
    fields = {f"lower_bound_{key}": value for key, value in dataclasses.asdict(bound).items()}
    fields["lower_bound"] = fields.pop("lower_bound_value")
    fields["lower_bound_seconds"] = round(bound.seconds, 3)
    return fields | {"gap": gap(cost, bound.value)}
