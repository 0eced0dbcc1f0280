"""`tgc plan` and `tgc validate`: compile, hand the planner tgc's PDDL (or the IR, to a planner
that translates it itself within its limits), validate the plan on the full problem, and report
status and the time of each stage."""

from __future__ import annotations

import logging
import time
from pathlib import Path

from tgc import ir
from tgc.attempt import PlanReport, attempt
from tgc.backends.planners.base import NO_PLAN_AFTER_SCRUB
from tgc.errors import TgcError
from tgc.passes.scrub import proven_complete
from tgc.validate import validate_plan

log = logging.getLogger(__name__)

# with a budget: what an anytime planner leaves for improvement and validation, at most
IMPROVE_RESERVE, IMPROVE_SHARE = 0.4, 0.25
# the planner that looks for the first plan: by default, and in place of an anytime one where it
# has none within a budget; its limit there where --timeout sets none
FIRST_PLANNER, FIRST_PLAN_TIMEOUT = "fd-lama-first", 30.0
# SCRUB's instances mode plans on one instance per goal literal; the plan is improved where it
# may choose among this many
IMPROVE_CHOICES = 3


def scrubbed_targets(domain: ir.Domain, problem: ir.Problem, mode: str | None) -> list[tuple[str | None, ir.Problem]]:
    """The problems to plan on, in order, each tried when the one before fails: the full
    problem, a SCRUB mode's, or for `instances` that and then the complete `routes` SCRUB."""
    if mode is None:
        return [(None, problem)]
    from tgc.passes.scrub import scrub

    first = scrub(domain, problem, mode)
    if mode != "instances" or not domain.relations.instances:  # no instances: it is the routes mode
        return [(mode, first)]
    complete = scrub(domain, problem, "routes")
    return [(mode, first)] if first == complete else [(mode, first), ("routes", complete)]


def improvement_target(domain: ir.Domain, problem: ir.Problem, mode: str | None, target: ir.Problem) -> ir.Problem:
    """The problem a plan of `target` (SCRUBbed in `mode`) is improved on: in `instances` mode,
    `target` with the objects of IMPROVE_CHOICES instances per goal literal (another item to
    carry, another receptacle to fill: tgc.improve swaps them), so the plan is a plan of it
    too; else `target`."""
    if mode != "instances" or not domain.relations.instances:
        return target
    from tgc.passes.scrub import restrict, scrub

    wider = scrub(domain, problem, mode, choices=IMPROVE_CHOICES)
    return restrict(problem, {o.name for o in (*target.objects, *wider.objects)})


def _after_scrub(report: PlanReport, mode: str) -> None:
    """The report once SCRUB's `mode` left no plan and the full problem was planned: a plan, a
    proof, or NO_PLAN_AFTER_SCRUB, never "unsolvable" on SCRUB's word alone."""
    said = (
        f"SCRUB ({mode}) left no plan, and the domain's scrub: section does not declare that mode complete, "
        "so tgc planned the full problem"
    )
    if report.status == "solved":
        said += ": it has a plan, so the scrub: section drops objects plans need (see `tgc scrub --check`)"
    elif report.status != "unsolvable":
        said += f", which ended in {report.status}; `tgc scrub --check --problems FILE` says what SCRUB drops"
        report.status = NO_PLAN_AFTER_SCRUB
    report.message = "\n".join(filter(None, (said, report.message)))


def plan(
    domain: ir.Domain,
    problem: ir.Problem,
    planner_name: str | None = None,
    timeout: float | None = None,
    memory_mb: int | None = None,
    scrub: str | None = None,
    started: float | None = None,
    stats: bool = False,
    model: str | None = None,
    workdir: Path | None = None,
    budget: float | None = None,
    improve: bool | None = None,
    bound_seconds: float | None = None,
) -> PlanReport:
    """Solve `problem` (SCRUBbed first in mode `scrub`, falling back as scrubbed_targets says,
    then to the full problem where SCRUB left no plan and its mode is not declared complete)
    and validate the plan on the full problem. The planner works in `workdir` where one is
    given (a caller that watches an anytime planner's plans), else in a temporary folder.
    Without `planner_name`, FIRST_PLANNER plans. With `improve` (by default: where no planner is
    named), a satisficing planner's plan is improved (tgc.improve) by
    a fixed amount of work, tgc.attempt.IMPROVE_WORK: the same plan on any machine (within
    IMPROVE_CAP seconds, else it says so). With a `budget` (seconds of wall from `started`), it is improved
    until the budget's end, less the time to validate it; an anytime planner stops in time for that, and
    where it has no plan by then, FIRST_PLANNER looks for the first one until `timeout`
    (FIRST_PLAN_TIMEOUT where none is given): the budget bounds the search for a better plan,
    never the chance of having one. With `bound_seconds`, the report gains a lower bound on the
    optimal cost (tgc.bounds), found in that time after the plan, apart from its wall."""
    report = _plan(
        domain, problem, planner_name, timeout, memory_mb, scrub, started, stats, model, workdir, budget, improve
    )
    if bound_seconds is not None:
        from tgc.bounds import lower_bound

        report.bound = lower_bound(domain, problem, bound_seconds, memory_mb)
    return report


def _plan(domain, problem, planner_name, timeout, memory_mb, scrub, started, stats, model, workdir, budget, improve):
    from tgc.backends.planners import planner

    if improve is None:
        improve = planner_name is None
    planner_name = planner_name or FIRST_PLANNER
    engine = planner(planner_name)
    if engine.needs_model:
        engine = engine.with_model(domain, model)
    start = started if started is not None else time.perf_counter()
    if validate_plan(domain, problem, []):  # the goal holds already: some planners refuse such tasks
        seconds = time.perf_counter() - start
        return PlanReport(
            "solved", planner_name, length=0, cost=0, validate_seconds=seconds, message="the goal holds initially"
        )
    if engine.chooses_objects:  # a learned planner: its own loop of subproblems
        if scrub:
            raise TgcError(f"planner '{planner_name}' chooses its own objects", hint="drop --scrub")
        return engine.plan_ir(domain, problem, timeout, memory_mb, model, start)
    report = PlanReport("error", planner_name, objects_total=len(problem.objects), facts_total=len(problem.init))
    deadline = None if budget is None else start + budget
    anytime = getattr(engine, "anytime", False)
    improving = (improve or budget is not None) and not engine.optimal
    unproven = None  # the SCRUB mode whose problem had no plan, where that proves nothing

    def targets():
        nonlocal unproven
        yield from scrubbed_targets(domain, problem, scrub)
        if report.status == "unsolvable" and not proven_complete(domain, report.scrub):
            unproven = report.scrub  # "unsolvable" is a claim about the user's problem: ask it
            log.info("SCRUB (%s) left no plan, and it is not declared complete: planning the full problem", unproven)
            yield None, problem

    for number, (mode, target) in enumerate(targets()):
        left = None if timeout is None else timeout - report.planner_seconds
        if deadline is not None and left is None and not anytime:
            left = FIRST_PLAN_TIMEOUT - report.planner_seconds
        if left is not None and left <= 0:
            if report.status == "unsolvable":  # an earlier problem's proof, which no longer says it all
                report.status = "timeout"
            break
        if deadline is not None and anytime:
            reserve = min(IMPROVE_RESERVE, IMPROVE_SHARE * budget)
            left = min(left or FIRST_PLAN_TIMEOUT, deadline - time.perf_counter() - reserve)
        report.scrub, report.scrub_fallback = mode, number > 0
        if mode is not None:
            log.info("SCRUB (%s) kept %d of %d objects", mode, len(target.objects), len(problem.objects))
        report.objects_kept, report.facts_kept = len(target.objects), len(target.init)
        if left is None or left > 0:
            improve_on = improvement_target(domain, problem, mode, target) if improving else None
            attempt(report, engine, domain, problem, target, left, memory_mb, start, workdir, improve_on, deadline)
            start = time.perf_counter()
        else:
            report.status = "timeout"
        if anytime and deadline is not None and report.status == "timeout":  # none within the budget
            rest = (timeout or FIRST_PLAN_TIMEOUT) - report.planner_seconds
            if rest > 0:
                first = planner(FIRST_PLANNER)
                attempt(report, first, domain, problem, target, rest, memory_mb, start, workdir)
                report.message = f"no plan within the budget; then {first.name}, to the time limit\n" + report.message
                start = time.perf_counter()
        if report.status == "solved":
            break
    if unproven is not None:
        _after_scrub(report, unproven)
    if stats:
        from tgc.stats import problem_stats

        report.stats = {"full": problem_stats(domain, problem)}
        if target is not problem:
            report.stats["planned"] = problem_stats(domain, target)
    return report
