"""`tgc plan`: compile, plan, improve and validate, as tgc.planning does."""

from __future__ import annotations

import argparse
from pathlib import Path

from tgc.commands.common import (
    DOMAIN_HELP,
    EXIT_FAILED,
    EXIT_OK,
    MEGABYTES,
    OUT_FILE,
    SECONDS,
    STARTED,
    add_bound,
    add_domain_and_problem,
    add_json,
    add_scrub,
    finished,
    load_domain_and_problem,
    print_json,
    print_stats,
)
from tgc.files import write_files


def cmd_plan(args: argparse.Namespace) -> int:
    from tgc import ir
    from tgc.planning import plan

    domain, problem = load_domain_and_problem(args)
    report = plan(
        domain,
        problem,
        args.planner,
        args.timeout,
        args.memory,
        args.scrub,
        STARTED,
        args.stats,
        args.model,
        budget=args.budget,
        improve=args.improve,
        bound_seconds=args.bound,
    )
    if args.out and report.status == "solved":  # never a plan the validator rejected: it would look like any other
        out = Path(args.out)
        kind = "general cost" if ir.judged_by_cost(domain, problem) else "unit cost"
        text = "".join(f"{step}\n" for step in report.plan) + f"; cost = {report.cost} ({kind})\n"
        write_files(out.parent, {out.name: text})
    if args.json:
        print_json(report.as_json())
    else:
        for step in report.plan:
            print(step)
        length = f", length {report.length}" if report.length is not None else ""
        if report.cost is not None and ir.judged_by_cost(domain, problem):
            length += f", cost {report.cost}"
        if report.first_length is not None and report.first_length != report.length:
            length += f" (the planner's plan: {report.first_length})"
        print(f"; status: {report.status}{length}")
        print(
            f"; wall {report.wall_seconds:.2f} s: compile {report.compile_seconds:.2f}, planner "
            f"{report.planner_seconds:.2f}, "
            + (f"improve {report.improve_seconds:.2f}, " if report.first_length is not None else "")
            + f"validate {report.validate_seconds:.2f}"
            + (f"; {report.expansions} expansions" if report.expansions is not None else "")
        )
        if args.scrub and report.scrub is None:
            print(f"; SCRUB left no plan: planned the full problem ({report.objects_total} objects)")
        elif args.scrub:
            fallback = " after the instance mode failed" if report.scrub_fallback else ""
            print(f"; SCRUB ({report.scrub}{fallback}) kept {report.objects_kept} of {report.objects_total} objects")
        if report.stats:
            print_stats(report.stats, "; ")
        if report.replanning_steps is not None:
            print(f"; {report.replanning_steps} planner call(s), the last on {report.objects_used} objects")
        if report.bound is not None:
            print_bound(report)
        if report.message:
            print("; " + report.message.replace("\n", "\n; "))
    return finished(EXIT_OK if report.status == "solved" else EXIT_FAILED)


def print_bound(report) -> None:
    """The lower bound's line of the text report: its value, the plan's gap to it, its source."""
    from tgc.bounds import gap as gap_to

    bound = report.bound
    gap = gap_to(report.cost, bound.value)
    if bound.value is None:
        print(f"; lower bound {bound.source} ({bound.seconds:.1f} s)")
        return
    said = "optimum" if bound.optimum else "lower bound"
    gap_said = f", the plan {100 * gap:.1f} % above it" if gap is not None else ""
    print(f"; {said} {bound.value}{gap_said} ({bound.source}, {bound.seconds:.1f} s)")


def register(commands) -> None:
    plan_ = commands.add_parser(
        "plan",
        help="solve a problem with a planner and validate the plan on the full problem",
        description="Exit code 0 when solved, 1 when not (timeout, memout, unsolvable, no-plan-after-scrub, "
        "error, invalid), 2 on bad input.",
    )
    add_domain_and_problem(plan_, DOMAIN_HELP, scene=True)
    plan_.add_argument(
        "--planner",
        default=None,
        help="a planner of `tgc planners`, which says what each accepts: Fast Downward's, SymK and the "
        "learned ones take ADL and action costs; pyperplan's, SAT, regression and MCTS plan on tgc's ground "
        "task (no disjunction over fluents) and ignore costs (the optimal ones refuse problems judged by cost); "
        "up:NAME is an engine of unified-planning's factory (default: fd-lama-first, its plan improved)",
    )
    plan_.add_argument(
        "--improve",
        action=argparse.BooleanOptionalAction,
        help="improve a satisficing planner's plan by a fixed amount of work (the same plan on any machine): "
        "its work reordered where the routes between cost least, plan-neighbourhood search and action "
        "elimination, then iterated local search over the order (default: without --planner)",
    )
    plan_.add_argument(
        "--budget",
        type=SECONDS,
        metavar="S",
        help="the best plan within S seconds of wall (the whole process): the plan is improved until then, "
        "with restarts, and validated (an anytime planner stops in time for that)",
    )
    add_bound(
        plan_,
        "after the plan, a lower bound on the optimal cost (length where the problem is judged by length), not "
        "counted in the plan's wall: A* with LM-cut, its optimum where it finishes, else the f-value it reached; on "
        "the SCRUBbed problem where the domain declares its mode keeps optimal plans (scrub: optimal:). --json adds "
        "lower_bound, lower_bound_optimum, lower_bound_source, lower_bound_seconds and gap ((cost - bound) / bound)",
    )
    plan_.add_argument("--timeout", type=SECONDS, metavar="S", help="wall-clock limit in seconds for the planner")
    plan_.add_argument("--memory", type=MEGABYTES, metavar="MB", help="memory limit in MB for the planner")
    add_scrub(
        plan_,
        "instances",
        "plan on the SCRUBbed problem, validated on the full one; the default mode, instances, "
        "falls back to the complete paths mode when its plan fails",
    )
    plan_.add_argument(
        "--stats",
        action="store_true",
        help="add objects, facts, ground operators and state variables of the full and the planned problem",
    )
    plan_.add_argument(
        "--model", metavar="MODEL.pt", help="a model of `tgc train` (ploi, hier, their +seek, relational-policy)"
    )
    plan_.add_argument(
        "--out", metavar="PLAN", type=OUT_FILE, help="write the plan to this file (only a plan that validated)"
    )
    add_json(plan_, "the summary (status, times, sizes, SCRUB, messages) and the plan")
    plan_.set_defaults(run=cmd_plan)
