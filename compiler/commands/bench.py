"""`tgc bench`: planners over suites into a results database."""

from __future__ import annotations

import argparse
import sys

from tgc.commands.common import (
    COUNT,
    EXIT_FAILED,
    EXIT_OK,
    MEGABYTES,
    SECONDS,
    add_bound,
    add_json,
    bounded,
    print_json,
)
from tgc.errors import TgcError


def cmd_bench(args: argparse.Namespace) -> int:
    from tgc.backends.planners.base import STATUSES
    from tgc.bench import bench, jobs_for, resolve_suite

    suites = [resolve_suite(ref, args.split) for ref in args.suite.split(",")]
    jobs = jobs_for(
        suites,
        args.planners.split(","),
        args.scrub,
        args.timeout,
        args.memory,
        args.limit,
        args.model,
        args.budget,
        args.improve,
        args.bound,
    )
    retry = frozenset(filter(None, args.retry.split(","))) if args.retry else frozenset()
    unknown = sorted(retry - set(STATUSES) - {"solved"})
    if unknown or "solved" in retry:
        raise TgcError(
            f"--retry {args.retry}: '{(unknown or ['solved'])[0]}' is not a failed status",
            hint="retry any of " + ", ".join(s for s in STATUSES if s != "solved"),
        )
    summary = bench(jobs, args.db, args.workers, args.cluster, args.quiet, retry, args.reuse)
    errors = summary.statuses.get("error", 0)
    if args.json:
        print_json(
            {
                "db": str(args.db),
                "jobs": summary.total,
                "skipped": summary.skipped,
                "run": summary.done,
                "statuses": dict(sorted(summary.statuses.items())),
                "elsewhere": summary.elsewhere,
            }
        )
    else:
        statuses = ", ".join(f"{n} {s}" for s, n in sorted(summary.statuses.items())) or "nothing new"
        elsewhere = f", {summary.elsewhere} running in another runner" if summary.elsewhere else ""
        run = f"{summary.done} run ({statuses}){elsewhere}"
        print(f"{summary.total} jobs: {summary.skipped} already in {args.db}, {run}")
    if errors:  # a planner that crashed or gave up, or a job that could not run: not a result to trust
        print(
            f"{errors} of {summary.done} jobs ended in an error: `tgc report --db {args.db} --failures` shows "
            "their messages; rerun them with --retry error",
            file=sys.stderr,
        )
        return EXIT_FAILED
    return EXIT_OK


def register(commands) -> None:
    bench = commands.add_parser(
        "bench",
        help="run planners over suites into a SQLite database (resumable)",
        description="Every (problem, planner, scrub) job runs in its own process under hard limits; finished "
        "jobs are committed one by one and skipped when the same command runs again.",
    )
    bench.add_argument(
        "--suite",
        required=True,
        metavar="NAME[,NAME...]",
        help="built-in suites (sampled from generated scenes, seed 0), folders written by `tgc sample`, or "
        "official folders such as ../shared/benchmark/taskography-pddl/taskographyv2tiny10_test",
    )
    bench.add_argument("--planners", required=True, metavar="A[,B...]", help="planners of `tgc planners`")
    bench.add_argument("--split", choices=["train", "test"], default="test", help="which problems (default: test)")
    bench.add_argument("--scrub", choices=["both", "on", "off"], default="off", help="plan with SCRUB (default: off)")
    bench.add_argument(
        "--timeout", type=SECONDS, metavar="S", help="planner limit (default: 30 s satisficing, 600 s optimal)"
    )
    bench.add_argument(
        "--budget",
        type=SECONDS,
        metavar="S",
        help="run each planner as `tgc plan --budget S` (the best plan within S s of wall); its rows are NAME@Ss",
    )
    bench.add_argument(
        "--improve",
        action="store_true",
        help="run each planner as `tgc plan --improve` (its plan improved by a fixed amount of work); "
        "its rows are NAME+improve",
    )
    add_bound(
        bench,
        "with each plan, a lower bound on the problem's optimal cost (`tgc plan --bound`): `tgc report` then gives "
        "each planner's mean gap to the best bound of each problem",
    )
    bench.add_argument("--memory", type=MEGABYTES, metavar="MB", help="planner memory limit")
    bench.add_argument(
        "--workers", type=bounded(int, 1, 1024), default=1, help="jobs at a time on the local pool (default: 1)"
    )
    bench.add_argument("--db", default="results.sqlite", help="the results database (default: results.sqlite)")
    bench.add_argument(
        "--cluster", metavar="ADDRESS", help="a Dask scheduler (tcp://HOST:PORT) or local:N for a Dask LocalCluster"
    )
    bench.add_argument("--limit", type=COUNT, metavar="N", help="the first N problems of each suite")
    bench.add_argument("--model", metavar="MODEL.pt", help="the model the learned planners use (tgc train)")
    bench.add_argument("--quiet", action="store_true", help="no progress bar (also without a terminal)")
    bench.add_argument(
        "--retry",
        metavar="STATUS[,...]",
        help="run again the jobs whose rows have these statuses (e.g. error,timeout), keeping the others",
    )
    bench.add_argument(
        "--reuse",
        action="store_true",
        help="count a finished row of the same problem, domain, planner and SCRUB as done whatever its limits and "
        "tgc version (by default a job with other limits runs again)",
    )
    add_json(bench, "the database, jobs, skipped, run, the count per status, running elsewhere")
    bench.set_defaults(run=cmd_bench)
