"""`tgc scrub`: sparsify a problem for its goal, or check a domain's SCRUB relations."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tgc.commands.common import (
    EXIT_FAILED,
    EXIT_OK,
    OUT_FILE,
    SCRUB_MODES,
    SCRUB_MODES_HELP,
    SECONDS,
    add_json,
    add_relations,
    load_domain_and_problem,
    parse_params,
    print_json,
    print_stats,
)
from tgc.errors import TgcError
from tgc.files import write_files


def cmd_scrub(args: argparse.Namespace) -> int:
    from tgc.backends.pddl import render_problem
    from tgc.passes.scrub import scrub

    if args.check:
        return _scrub_check(args)
    if args.problem is None or args.out is None:
        raise TgcError("tgc scrub needs a PROBLEM and --out FILE", hint="or --check --sampler S to check the domain")
    domain, problem = load_domain_and_problem(args)
    small = scrub(domain, problem, args.mode)
    out = Path(args.out)
    write_files(out.parent, {out.name: render_problem(small)})
    stats = None
    if args.stats:
        from tgc.stats import problem_stats

        stats = {"full": problem_stats(domain, problem), "scrubbed": problem_stats(domain, small)}
    if args.json:
        return print_json({"out": str(out), "mode": args.mode, "stats": stats})
    print(out)
    if stats:
        print_stats(stats)
    return EXIT_OK


def _scrub_check(args: argparse.Namespace) -> int:
    """tgc scrub --check: plans kept and optimal lengths on sampled or given problems, or what to declare."""
    from tgc.loading import load_domain
    from tgc.scrub_check import KEPT, LOST, UNDECIDED, check_scrub

    if args.problem is not None:
        raise TgcError("tgc scrub --check takes DOMAIN, and --sampler S or --problems FILE..., no PROBLEM")
    problems = _problems(args.problems)
    if isinstance(problems, int) and args.sampler is None:
        raise TgcError("tgc scrub --check needs --sampler SAMPLER, or --problems FILE|DIR... of your own")
    domain = load_domain(args.domain, parse_params(args.param), args.relations)
    checked = check_scrub(domain, args.sampler, problems, args.planner, args.timeout, args.mode, args.seed)
    width = max(24, *(len(c.scene) for c in checked))
    print(f"{'problem':{width}s} {'objects':>11s} {'full':>6s} {'scrubbed':>9s}  verdict")
    for c in checked:
        full, scrubbed = ("-" if n is None else str(n) for n in (c.full_length, c.scrubbed_length))
        print(f"{c.scene:{width}s} {c.kept:5d}/{c.total:<5d} {full:>6s} {scrubbed:>9s}  {c.verdict}")
        if c.dropped_used:
            print(f"  dropped but used by the full optimum: {', '.join(c.dropped_used)}")
        for suggestion in c.suggestions:
            print(f"  would keep them: {suggestion}")
    count = {outcome: sum(c.outcome == outcome for c in checked) for outcome in (KEPT, LOST, UNDECIDED)}
    print(
        f"{args.mode} mode: {count[KEPT]} of {len(checked)} problems keep their optimal plans, "
        f"{count[LOST]} lose them, {count[UNDECIDED]} undecided"
    )
    if count[UNDECIDED] == len(checked):
        print("no problem was decided: raise --timeout, or check smaller problems", file=sys.stderr)
    return EXIT_OK if count[LOST] == 0 and count[UNDECIDED] < len(checked) else EXIT_FAILED


def _problems(values: list[str]) -> int | list[str]:
    """--problems: a count of sampled problems (N), or problem files and folders."""
    if len(values) == 1 and values[0].isdigit() and not Path(values[0]).exists():
        count = int(values[0])
        if count < 1:
            raise TgcError("--problems N takes a positive count")
        return count
    return values


def register(commands) -> None:
    scrub = commands.add_parser(
        "scrub",
        help="sparsify a problem for its goal with SCRUB, or check a domain's SCRUB relations",
        description="tgc scrub DOMAIN PROBLEM --out FILE sparsifies PROBLEM; tgc scrub --check DOMAIN --sampler S "
        "(or --problems FILE...) plans problems optimally, full and scrubbed, and says what the scrub: section "
        "misses (exit 1 where a plan is lost or an optimum longer, or where no problem was decided).",
    )
    scrub.add_argument(
        "domain", metavar="DOMAIN", help="a built-in domain, a YAML spec or a PDDL domain file (see --relations)"
    )
    scrub.add_argument("problem", metavar="PROBLEM", nargs="?", help="a PDDL problem file (not with --check)")
    scrub.add_argument("--param", metavar="NAME=VALUE", action="append", default=[], help="a spec parameter")
    add_relations(scrub)
    scrub.add_argument("--out", metavar="FILE", type=OUT_FILE, help="the scrubbed problem to write")
    scrub.add_argument("--check", action="store_true", help="check the domain's SCRUB relations on sampled problems")
    scrub.add_argument("--sampler", metavar="SAMPLER", help="--check: a built-in sampler or a sampler file")
    scrub.add_argument(
        "--problems",
        nargs="+",
        default=["6"],
        metavar="N|FILE",
        help="--check: how many sampled problems (default: 6), or problem files and folders of your own",
    )
    scrub.add_argument("--planner", default="fd-opt-lmcut", help="--check: an optimal planner (default: fd-opt-lmcut)")
    scrub.add_argument("--timeout", type=SECONDS, default=30.0, help="--check: per plan (default: 30 s)")
    scrub.add_argument("--seed", type=int, default=0, help="--check: the scenes' and tasks' seed (default: 0)")
    scrub.add_argument("--mode", choices=SCRUB_MODES, default="paths", help=SCRUB_MODES_HELP + " (default: paths)")
    scrub.add_argument(
        "--stats",
        action="store_true",
        help="print objects, initial facts, ground operators and state variables before and after "
        "(the last two from Fast Downward's translator)",
    )
    add_json(scrub, "the file written, the mode and --stats's sizes")
    scrub.set_defaults(run=cmd_scrub)
