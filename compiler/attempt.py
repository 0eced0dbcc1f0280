"""One planner run on one problem: its report, the run (the planner handed what it takes), the
plan's improvement (tgc.improve, on a ground task made while the planner runs) and its
validation on the full problem. Below both `tgc.planning` and the learned planners, which
plan one subproblem after another with it."""

from __future__ import annotations

import logging
import tempfile
import threading
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

from tgc import ir
from tgc.bounds import Bound, as_fields, counted_of
from tgc.errors import Source, TgcError
from tgc.validate import parse_plan, validate_plan

log = logging.getLogger(__name__)

# how much a plan is improved without a budget (with one: to the budget's end), and how deep
# the neighbourhood searches go (deeper ones rarely help after reordering)
IMPROVE_WORK, IMPROVE_DEPTH = 1_000_000, 2  # the default improvement's work at most (tgc.improve.Clock), its depth
IMPROVE_WORK_PER_STEP = 4_000  # and per step of the plan: a short plan of a small task is not held up
# the default's iterated local search ends where this many kicks in a row found nothing shorter
# (on the official and generated rearrangement(10) and lifted rearrangement(5) problems of
# benchmarks/plan_quality.py every shorter order came within 2 kicks of the last): a small problem's
# plan, often optimal already, is not held up by kicks to the end of its work
IMPROVE_PATIENCE = 4
# and has this many times the improvement's work besides (its kicks are what shorten courier's
# plans, where its patience ends them on rearrangement's; the rest of the improvement, where no
# order is searched, does not wait for it)
RESTART_WORK = 5
# with a budget, where one hand carries (tgc.transport), weighted A* over the moves contracted
# gets this share of what is left of it before iterated local search improves the better plan,
# where that share is at least BUDGET_SEARCH_LEAST seconds (its SAS+ task alone takes 0.1-0.3 s)
BUDGET_SEARCH_SHARE, BUDGET_SEARCH_LEAST = 0.5, 0.25
# with a budget, the ground actions at most of a task the grounding thread makes a SAS+ task of and
# walks a tour of, as the plan's improvement waits for it: the SAS+ task takes ~0.1 s per 1,000
# (courier's medium problems SCRUBbed: 5,000 to 6,000 actions, 0.3-0.6 s, and 0.1-0.6 s the walk)
TOUR_ACTIONS = 10_000
IMPROVE_CAP = 10.0  # seconds: where the default improvement's work takes longer, it stops, and says so
VALIDATE_RESERVE = 0.03  # with a budget: the time left to validate the improved plan


@dataclass
class PlanReport:
    """How planning one problem ended: the status ('solved', 'timeout', 'memout',
    'unsolvable', 'error', 'invalid'), the plan validated on the full problem, and where the
    time went; its fields are the keys of `tgc plan --json` (docs/cli.md)."""

    status: str
    planner: str
    plan: list[str] = field(default_factory=list)
    length: int | None = None
    cost: int | None = None  # the plan's total cost where the problem minimises it, else its length
    compile_seconds: float = 0.0
    planner_seconds: float = 0.0
    improve_seconds: float = 0.0  # plan improvement (tgc.improve)
    validate_seconds: float = 0.0
    expansions: int | None = None
    scrub: str | None = None  # the SCRUB mode of the problem the plan came from
    scrub_fallback: bool = False  # the instance mode failed and the complete SCRUB planned
    objects_kept: int | None = None
    objects_total: int | None = None
    facts_kept: int | None = None
    facts_total: int | None = None
    stats: dict | None = None  # with --stats: the full and the planned problem's sizes (Fig. 4)
    replanning_steps: int | None = None  # learned planners: planner calls of the incremental loop
    objects_used: int | None = None  # learned planners: objects of the last attempt
    message: str = ""
    first_length: int | None = None  # where it was improved: the planner's own plan's length
    bound: Bound | None = None  # with --bound: a lower bound on the optimal cost (tgc.bounds)

    def plan_objects(self) -> set[str]:
        """The objects the plan's steps name."""
        return {arg for step in self.plan for arg in step.strip("()").split()[1:]}

    @property
    def wall_seconds(self) -> float:
        return self.compile_seconds + self.planner_seconds + self.improve_seconds + self.validate_seconds

    def as_json(self) -> dict:
        fields = {key: value for key, value in asdict(self).items() if key != "bound"}
        return {**fields, **as_fields(self.bound, self.cost), "wall_seconds": round(self.wall_seconds, 4)}


class _Grounding(threading.Thread):
    """The target's ground task, made while the planner runs (its process has a core of its own),
    for improving the plan it returns, and with a budget (`budgeted`) its SAS+ task; where that
    is carried in a bag (no transport bound's shape, a tour's), the walk of the tour's cheapest
    order (tgc.transport's tour_plan), improved in place of the planner's where cheaper: within
    the default's cap however early the budget ends, as the default's work is. What it runs is
    imported first, here: a thread that holds a module's import lock when the planner is forked
    would leave the child waiting on it."""

    def __init__(self, domain: ir.Domain, target: ir.Problem, budgeted: bool):
        from tgc import improve  # noqa: F401 - imported before the fork, as the grounder is
        from tgc.passes.ground import ground

        if budgeted:  # and what the budget's walk runs (numpy's import: 0.1-0.3 s the default saves)
            from tgc import transport  # noqa: F401
            from tgc.backends import sas  # noqa: F401

        super().__init__(daemon=True)  # a run that ends without a plan does not wait for it
        self.domain, self.target, self.grounded, self.ground = domain, target, None, ground
        self.counted, self.toured, self.budgeted = None, None, budgeted
        self.start()

    def run(self) -> None:
        try:
            self.grounded = self.ground(self.domain, self.target)
        except TgcError:
            return  # the grounder declines the problem: the plan stays as it is
        if not self._translates():
            return
        from tgc.transport import tour_plan, transport

        self.counted = counted_of(self.grounded)
        if self.counted is not None and transport(*self.counted) is None:
            self.toured = tour_plan(self.counted, time.perf_counter() + IMPROVE_CAP)

    def _translates(self) -> bool:
        """Whether the thread makes the SAS+ task (with a budget, of at most TOUR_ACTIONS)."""
        return self.budgeted and len(self.grounded.actions) <= TOUR_ACTIONS

    def improved(self, steps: list, clock, patience: int | None) -> tuple[list, str]:
        """`steps` (a plan of the target) improved until `clock` ends (tgc.improve, with
        iterated local search's restarts for what the descent leaves of the clock, or until
        `patience` kicks in a row found nothing shorter), and a note
        where the wall ended it (the plan may then differ between runs); as they are where the
        grounding is not done by the clock's deadline or declined the problem."""
        from tgc.improve import improve
        from tgc.validate import Step

        self.join(max(0.0, clock.waits_until - time.perf_counter()))
        if self.grounded is None or time.perf_counter() >= clock.waits_until:
            late = self.is_alive() and clock.cap == clock.waits_until  # the cap, not a budget, ended it
            return (
                steps,
                "the ground task for improving the plan was not ready within the cap: not improved" if late else "",
            )
        plan = [(s.action, s.args) for s in steps]
        others = [self.toured]
        if clock.deadline is not None:  # a budget: weighted A* over the moves contracted, for a share of it
            share = BUDGET_SEARCH_SHARE * (clock.deadline - time.perf_counter())
            if share >= BUDGET_SEARCH_LEAST:
                from tgc.transport import anytime_plan

                counted = self.counted if self._translates() else counted_of(self.grounded)
                others.append(anytime_plan(counted, time.perf_counter() + share))
        better = improve(
            self.grounded,
            plan,
            depth=IMPROVE_DEPTH,
            restarts=True,
            clock=clock,
            patience=patience,
            others=tuple(filter(None, others)),
        )
        note = ""
        if clock.capped:
            note = f"plan improvement stopped at its {IMPROVE_CAP:g} s cap: this plan may differ from run to run"
        return (steps if better is None else [Step(name, args) for name, args in better]), note


def _keep_planned(report, why: str) -> None:
    """Said where tgc's improvement turned a valid plan into one the validator rejects (a bug of
    tgc's, which must cost no plan): the planner's plan is the answer."""
    said = f"tgc's improvement gave a plan the validator rejects ({why}): the planner's plan is kept"
    said += "; please report this"
    log.warning("%s", said)
    report.message = "\n".join(filter(None, (report.message, said)))


def run_engine(engine, domain, target, work: Path, timeout, memory_mb, ready=None):
    """`engine` on `target` in the folder `work`, handed what its costs rule and `prepare` make
    of it (IR or PDDL, as it takes); `ready()` is called as the planner starts. Its Result, the
    notes on what it was handed, and the Handed (whose `restore` maps its plan back)."""
    from tgc.passes.costs import for_planner

    costed_domain, costed_problem, note = for_planner(engine, domain, target)
    handed = engine.prepare(costed_domain, costed_problem)
    note = "\n".join(filter(None, (note, handed.note and f"{engine.name}: {handed.note}")))
    if engine.translates_ir:
        ready and ready()
        return engine.solve_ir(handed.domain, handed.problem, work, timeout, memory_mb), note, handed
    from tgc.backends.pddl import write_pddl

    files = write_pddl(handed.domain, handed.problem, work)
    ready and ready()
    return engine.solve(*files, work, timeout, memory_mb), note, handed


def attempt(
    report, engine, domain, problem, target, timeout, memory_mb, start, workdir=None, improve_on=None, deadline=None
):
    """One planner run on `target`, its times added to `report`, its plan improved on the
    problem `improve_on` where one is given (`target`, or one with more objects to choose from,
    of which the plan is a plan too; until `deadline`, less the time to validate, where one is
    given) and validated on `problem`. The ground task for improving is made while the planner
    runs (started as it starts, so that it does not slow the writing of what the planner reads)."""

    grounding = None

    def ready():
        nonlocal grounding
        report.compile_seconds += time.perf_counter() - start
        grounding = _Grounding(domain, improve_on, deadline is not None) if improve_on is not None else None

    with tempfile.TemporaryDirectory(prefix="tgc-plan-") as tmp:
        result, note, handed = run_engine(engine, domain, target, workdir or Path(tmp), timeout, memory_mb, ready)
    report.status, report.expansions = result.status, result.expansions
    log.info(
        "%s on %s (%d objects): %s in %.2f s", engine.name, target.name, len(target.objects), result.status, result.wall
    )
    report.message = "\n".join(filter(None, (note, result.message)))
    report.planner_seconds += result.wall
    report.plan, report.length, report.cost = [], None, None
    if result.plan is not None:
        steps = planned = handed.restore(parse_plan(Source("plan", result.plan)))
        if grounding is not None:
            from tgc.improve import Clock

            before = time.perf_counter()
            work = min(IMPROVE_WORK, IMPROVE_WORK_PER_STEP * max(1, len(steps)))
            if deadline is None:  # the default: a fixed amount of work, the same plan on any machine
                clock = Clock(work=work, cap=before + IMPROVE_CAP, restarts=RESTART_WORK * work)
            else:  # to the budget's end, and never less than the default's work: never a worse plan
                floor, cap = (1 + RESTART_WORK) * work, max(deadline, before + IMPROVE_CAP)
                clock = Clock(deadline - VALIDATE_RESERVE, floor=floor, cap=cap)
            report.first_length = len(steps)
            steps, late = grounding.improved(steps, clock, IMPROVE_PATIENCE if deadline is None else None)
            report.message = "\n".join(filter(None, (report.message, late)))
            seconds = time.perf_counter() - before
            report.improve_seconds += seconds
            log.info("improved the plan: %d steps to %d in %.2f s", report.first_length, len(steps), seconds)
        before = time.perf_counter()
        verdict = validate_plan(domain, problem, steps)
        if not verdict and steps is not planned and (kept := validate_plan(domain, problem, planned)):
            _keep_planned(report, verdict.message)  # the improvement's ground problem was not the problem's
            steps, verdict = planned, kept
        report.validate_seconds += time.perf_counter() - before
        report.plan = [str(s) for s in steps]
        report.length, report.cost = len(steps), verdict.cost
        if not verdict:
            report.status, report.message = "invalid", verdict.message
