"""`tgc report`: paper-style tables and plots from a results database."""

from __future__ import annotations

import argparse
import sys

from tgc.commands.common import (
    EXIT_OK,
    OUT_FILE,
    add_json,
    print_json,
)
from tgc.errors import TgcError


def cmd_report(args: argparse.Namespace) -> int:
    from tgc.report import as_json, failures, learned_table, plot, read_rows, render, render_failures

    rows = read_rows(args.db)
    if not rows:
        raise TgcError(f"{args.db} holds no results yet", hint="run `tgc bench` first")
    if args.json:
        print_json(as_json(rows))
    else:
        print(render(rows, args.format), end="")
        if args.format == "md" and (learned := learned_table(rows)):
            print("\nLearned planners (the paper's Table 3):\n\n" + learned, end="")
        if args.failures:
            failed = failures(rows)
            title = {"md": "\nJobs not solved, and why:\n\n", "latex": "\n% jobs not solved, and why\n", "csv": "\n"}
            print(title[args.format] + (render_failures(failed, args.format) if failed else "none\n"), end="")
    if args.plot:
        compare = tuple(args.compare.split(",")) if args.compare else None
        if compare is not None and len(compare) != 2:
            raise TgcError(f"--compare {args.compare}: name two planners, A,B", hint="e.g. --compare ff,ff +scrub")
        plot(rows, args.plot, compare)
        print(args.plot, file=sys.stderr)
    return EXIT_OK


def register(commands) -> None:
    report = commands.add_parser("report", help="paper-style tables and plots from a results database")
    report.add_argument("--db", default="results.sqlite", help="the results database (default: results.sqlite)")
    report.add_argument("--format", choices=["md", "latex", "csv"], default="md", help="table format (default: md)")
    report.add_argument(
        "--plot",
        metavar="OUT.png",
        type=OUT_FILE,
        help="also draw coverage against time, time against length, failures, two planners per problem and "
        "SCRUB's share of objects",
    )
    report.add_argument(
        "--compare", metavar="A,B", help="--plot: the two planners compared per problem (default: those sharing most)"
    )
    report.add_argument(
        "--failures", action="store_true", help="also list the jobs not solved, with the message that ended each"
    )
    add_json(report, "the table's cells (suite, planner, jobs, length, time, fail) and the failures")
    report.set_defaults(run=cmd_report)
