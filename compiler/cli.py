"""The `tgc` command line. Heavy libraries (unified_planning) are imported by the commands
that need them only, so `tgc --help` and `tgc compile --to pddl` start fast."""

from __future__ import annotations

import argparse
import importlib.util
import json
import logging
import os
import re
import sys
import time
from pathlib import Path

from tgc import __version__
from tgc.errors import TgcError
from tgc.files import write_files
from tgc.limits import MAX_HORIZON
from tgc.passes.scrub import MODES as SCRUB_MODES

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL = 0, 1, 2, 3


def _process_age() -> float:
    """Seconds since this process started (Linux: /proc/self/stat, to the clock tick; else 0),
    so the interpreter's start-up counts against --budget too."""
    try:
        fields = Path("/proc/self/stat").read_text().rsplit(")", 1)[1].split()
        started = int(fields[19]) / os.sysconf("SC_CLK_TCK")  # field 22, starttime, in ticks since boot
        return max(0.0, time.clock_gettime(time.CLOCK_BOOTTIME) - started)
    except (OSError, ValueError, IndexError, AttributeError):
        return 0.0


STARTED = time.perf_counter() - _process_age()  # `tgc plan` counts its wall, --budget included, from here


def bounded(kind: type, low, high):
    """An argparse type: a finite number of `kind` from `low` to `high` (argparse says so, exit 2)."""

    def convert(text: str):
        try:
            value = kind(text)
        except (ValueError, OverflowError):
            raise argparse.ArgumentTypeError(f"not a number: {text[:40]!r}") from None
        if not low <= value <= high:  # NaN fails this too
            raise argparse.ArgumentTypeError(f"must be from {low:g} to {high:g}, not {text[:40]}")
        return value

    convert.__name__ = kind.__name__
    return convert


SECONDS = bounded(float, 0.001, 1e7)
MEGABYTES = bounded(int, 1, 10**7)
COUNT = bounded(int, 1, 10**9)


def _params(pairs: list[str], option: str = "--param") -> dict[str, str]:
    out = {}
    for pair in pairs:
        name, sep, value = pair.partition("=")
        if not sep or not name:
            raise TgcError(
                f"{option} takes NAME=VALUE, not '{pair}'",
                hint=f"e.g. {option} "
                + ("max_item_slots=4" if option == "--param" else "start=place0_door_room1_kitchen"),
            )
        out[name.strip()] = value
    return out


def _domain_and_problem(args: argparse.Namespace):
    """DOMAIN, PROBLEM and --param of plan, validate and scrub, loaded and checked."""
    from tgc.loading import load_domain, load_problem

    domain = load_domain(args.domain, _params(args.param), args.relations)
    return domain, load_problem(args.problem, domain)


SCRUB_MODES_HELP = (
    "SCRUB mode: authors (the paper's: every room), paths (only rooms on paths between the agent and "
    "the goal; complete), instances (paths, keeping one nearest instance per goal class)"
)


def _add_scrub(parser: argparse.ArgumentParser, default: str, help_text: str) -> None:
    parser.add_argument(
        "--scrub",
        nargs="?",
        const=default,
        choices=SCRUB_MODES,
        metavar="MODE",
        help=f"{help_text}. {SCRUB_MODES_HELP} (default: {default})",
    )


RELATIONS_HELP = (
    "a YAML file of 'scene:' and 'scrub:' sections (as in a spec) that bind scenes to DOMAIN and tell SCRUB "
    "what to follow, in place of its own (a PDDL domain that is a built-in has the built-in's)"
)


def _add_relations(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--relations", metavar="FILE.yaml", help=RELATIONS_HELP)


def _add_domain_and_problem(parser: argparse.ArgumentParser, domain_help: str) -> None:
    parser.add_argument("domain", metavar="DOMAIN", help=domain_help)
    parser.add_argument("problem", metavar="PROBLEM", help="a PDDL problem file")
    parser.add_argument("--param", metavar="NAME=VALUE", action="append", default=[], help="a spec parameter")
    _add_relations(parser)


def _scene_problem(args: argparse.Namespace, params: dict[str, str]):
    """The domain and the problem bound from --scene (its own start, bag slots and goal where
    the scene is a PDDL problem, overridden by --input, --param and --goal)."""
    from tgc.loading import load_domain, parse_goal
    from tgc.passes.bind import Task, bind
    from tgc.scenes.load import load_scene

    loaded = load_scene(args.scene, args.voxel)
    domain = load_domain(args.domain, {**loaded.params, **params}, args.relations)
    declared = {i.name for i in domain.scene.inputs} if domain.scene else set()
    inputs = {"start": loaded.start} if loaded.start and "start" in declared else {}
    inputs.update(_params(args.input, "--input"))
    goal = parse_goal(args.goal, domain) if args.goal else loaded.goal
    name = loaded.problem.name if loaded.problem else None
    return domain, bind(domain, loaded.scene, Task(inputs, goal, name))


def cmd_compile(args: argparse.Namespace) -> int:
    from tgc.loading import load_domain, load_problem

    params = _params(args.param)
    if args.scene and args.problem:
        raise TgcError("give --problem or --scene, not both")
    if args.scene:
        domain, problem = _scene_problem(args, params)
    else:
        if args.goal or args.input:
            raise TgcError("--goal and --input apply to a problem made from --scene")
        domain = load_domain(args.domain, params, args.relations)
        problem = load_problem(args.problem, domain) if args.problem else None
    if args.scrub:
        from tgc.passes.scrub import scrub

        if problem is None:
            raise TgcError("--scrub needs a problem (--problem or --scene)")
        problem = scrub(domain, problem, args.scrub)
    if args.to == "pddl":
        from tgc.backends.pddl import render_domain, render_problem

        if args.out is None:
            raise TgcError("--to pddl needs --out DIR")
        if args.strips:
            from tgc.passes.strips import to_strips

            domain, problem = to_strips(domain, problem)
        files = {"domain.pddl": render_domain(domain)}
        if problem is not None:
            files["problem.pddl"] = render_problem(problem)
        write_files(Path(args.out), files)
        for name in files:
            print(Path(args.out) / name)
        return EXIT_OK
    if args.strips:
        raise TgcError("--strips applies to --to pddl")
    if args.to == "sat":
        return _compile_sat(args, domain, problem)
    if args.to == "sas":
        return _compile_sas(args, domain, problem)
    from tgc.backends.up import summary, to_up

    info = summary(to_up(domain, problem))
    if args.out is not None:
        write_files(Path(args.out), {"up-summary.json": json.dumps(info, indent=2) + "\n"})
    print(f"unified-planning problem '{info['name']}'")
    print(f"  kind: {', '.join(info['kind'])}")
    for key in ("types", "fluents", "actions", "objects", "initial_facts", "goals"):
        print(f"  {key.replace('_', ' ')}: {info[key]}")
    return EXIT_OK


def _compile_sat(args: argparse.Namespace, domain, problem) -> int:
    from tgc.backends.sat import dimacs, encode, varmap
    from tgc.passes.ground import ground

    if problem is None or args.out is None or args.horizon is None:
        raise TgcError("--to sat needs a problem (--problem or --scene), --horizon T and --out DIR")
    grounded = ground(domain, problem)
    encoding = encode(grounded, args.horizon, args.encoding, args.mutexes)
    write_files(Path(args.out), {"problem.cnf": dimacs(encoding), "varmap.json": varmap(encoding)})
    print(Path(args.out) / "problem.cnf")
    print(
        f"  {args.encoding}, horizon {args.horizon}: {len(grounded.fluents)} fluents, {len(grounded.actions)} "
        f"actions, {len(encoding.names)} variables, {len(encoding.clauses)} clauses"
        + ("" if grounded.goal_reachable else "; the goal is not relaxed-reachable (unsatisfiable at any horizon)")
    )
    return EXIT_OK


def _compile_sas(args: argparse.Namespace, domain, problem) -> int:
    from tgc.backends.sas import sas_task
    from tgc.passes.ground import ground

    if problem is None or args.out is None:
        raise TgcError("--to sas needs a problem (--problem or --scene) and --out DIR")
    task = sas_task(ground(domain, problem))
    write_files(Path(args.out), {"output.sas": task})
    print(Path(args.out) / "output.sas")
    counts = {key: task.count(f"begin_{key}") for key in ("variable", "mutex_group", "operator")}
    print(f"  {counts['variable']} variables, {counts['mutex_group']} mutex groups, {counts['operator']} operators")
    return EXIT_OK


def cmd_sat_decode(args: argparse.Namespace) -> int:
    from tgc.backends.sat import decode
    from tgc.errors import read_source

    mapping = read_source(Path(args.dir) / "varmap.json")
    try:
        names = json.loads(mapping.text)["variables"]
    except (ValueError, KeyError, TypeError):
        raise TgcError(f"{mapping.name}: not a varmap.json written by `tgc compile --to sat`") from None
    model = read_source(args.model)
    if re.search(r"^s\s+UNSATISFIABLE|^UNSAT", model.text, re.MULTILINE):
        raise TgcError(
            f"{model.name}: the solver says unsatisfiable: no plan within this horizon", hint="raise --horizon"
        )
    values = []
    for line in model.text.splitlines():
        if line.startswith(("c", "s", "SAT")) or not line.strip():
            continue
        for token in line.removeprefix("v").split():
            try:
                values.append(int(token))
            except ValueError:
                raise TgcError(f"{model.name}: '{token}' is not a literal of a DIMACS model") from None
    steps = decode(names, values)
    text = "".join(step + "\n" for step in steps) + f"; {len(steps)} steps\n"
    if args.out:
        out = Path(args.out)
        write_files(out.parent, {out.name: text})
    print(text, end="")
    return EXIT_OK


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
    )
    retry = frozenset(filter(None, args.retry.split(","))) if args.retry else frozenset()
    unknown = sorted(retry - set(STATUSES) - {"solved"})
    if unknown or "solved" in retry:
        raise TgcError(
            f"--retry {args.retry}: '{(unknown or ['solved'])[0]}' is not a failed status",
            hint="retry any of " + ", ".join(s for s in STATUSES if s != "solved"),
        )
    summary = bench(jobs, args.db, args.workers, args.cluster, args.quiet, retry)
    errors = summary.statuses.get("error", 0)
    if args.json:
        _print_json(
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
            f"{errors} of {summary.done} jobs ended in an error: their messages are in {args.db} "
            f"(`tgc report`); rerun them with --retry error",
            file=sys.stderr,
        )
        return EXIT_FAILED
    return EXIT_OK


def cmd_train(args: argparse.Namespace) -> int:
    from tgc.learning.train import train

    result = train(
        args.suite,
        args.planner_teacher,
        args.epochs,
        args.seed,
        args.out,
        args.limit,
        args.timeout,
        args.quiet,
        args.policy,
    )
    for which, losses in result.losses.items():
        best = min(losses, key=lambda pair: pair[1])
        what = "relational policy" if which == "policy" else f"{which} scorer"
        print(f"{what}: best validation loss {best[1]:.4f} (train {best[0]:.4f}) of {len(losses)} epochs")
    print(f"{args.out}: trained on {result.labelled} of {result.problems} training problems")
    return EXIT_OK


def cmd_report(args: argparse.Namespace) -> int:
    from tgc.report import learned_table, plot, read_rows, render

    rows = read_rows(args.db)
    if not rows:
        raise TgcError(f"{args.db} holds no results yet", hint="run `tgc bench` first")
    print(render(rows, args.format), end="")
    if args.format == "md" and (learned := learned_table(rows)):
        print("\nLearned planners (the paper's Table 3):\n\n" + learned, end="")
    if args.plot:
        compare = tuple(args.compare.split(",")) if args.compare else None
        if compare is not None and len(compare) != 2:
            raise TgcError(f"--compare {args.compare}: name two planners, A,B", hint="e.g. --compare ff,ff +scrub")
        plot(rows, args.plot, compare)
        print(args.plot, file=sys.stderr)
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="tgc",
        description="tgc, the Taskography compiler: planning domains in YAML or PDDL, compiled through "
        "one IR to PDDL and unified-planning problems.",
    )
    parser.add_argument("--version", action="version", version=f"tgc {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    commands.required = True
    _commands(commands)
    _add_verbosity(parser)
    return parser


def _commands(commands) -> None:

    compile_ = commands.add_parser(
        "compile",
        help="compile a domain (and a problem) to PDDL or a unified-planning problem",
        description="Compile DOMAIN (and PROBLEM) through tgc's IR. Exit code 0 on success, 2 on bad input.",
    )
    compile_.add_argument(
        "domain",
        metavar="DOMAIN",
        help="a built-in domain (flat-rearrangement, rearrangement, courier, lifted-rearrangement, "
        "lifted-courier), a YAML spec file or a PDDL domain file",
    )
    compile_.add_argument("--problem", metavar="PROBLEM.pddl", help="a PDDL problem of the domain")
    _add_relations(compile_)
    compile_.add_argument(
        "--scene",
        metavar="FILE",
        help="make the problem from a scene graph (" + SCENE_KINDS + "), bound as the domain spec's scene section says",
    )
    compile_.add_argument(
        "--goal",
        metavar="FORMULA",
        help='the goal of the problem made from --scene, e.g. "inreceptacle(item3_cup_smallitem, '
        "receptacle7_sink)\" (default: the scene file's own goal, or none)",
    )
    compile_.add_argument(
        "--input",
        metavar="NAME=VALUE",
        action="append",
        default=[],
        help="a scene input of the spec (repeatable), e.g. start=place0_door_room1_kitchen",
    )
    compile_.add_argument("--voxel", type=float, metavar="M", help=VOXEL_HELP)
    _add_scrub(compile_, "paths", "sparsify the problem for its goal with SCRUB (relations declared in the spec)")

    compile_.add_argument(
        "--param",
        metavar="NAME=VALUE",
        action="append",
        default=[],
        help="set a parameter of a YAML spec family (repeatable), e.g. max_item_slots=4",
    )
    compile_.add_argument(
        "--to",
        choices=["pddl", "up", "sat", "sas"],
        default="pddl",
        help="pddl: write DIR/domain.pddl (and DIR/problem.pddl); "
        "up: build a unified-planning problem and print its kind and counts; "
        "sat: ground the problem and write DIR/problem.cnf (DIMACS) and DIR/varmap.json for --horizon T; "
        "sas: ground it and write Fast Downward's SAS+ input, DIR/output.sas (default: pddl)",
    )
    compile_.add_argument(
        "--strips",
        action="store_true",
        help="--to pddl: write STRIPS with typing, for planners that read no more (pyperplan's own CLI): "
        "derived predicates inlined, quantifiers expanded over the problem's objects, disjunctions and "
        "conditional effects split into actions NAME--caseK, negation and equality compiled into "
        "predicates (tgc_not_P, tgc_same); action costs are kept",
    )
    compile_.add_argument(
        "--horizon", type=bounded(int, 0, MAX_HORIZON), metavar="T", help="--to sat: the number of steps"
    )
    compile_.add_argument(
        "--encoding",
        choices=["sequential", "exists-step"],
        default="sequential",
        help="--to sat: one action per step, or Rintanen's exists-step parallel steps (default: sequential)",
    )
    compile_.add_argument(
        "--mutexes", action="store_true", help="--to sat: add at-most-one constraints over proven fact mutex groups"
    )
    compile_.add_argument(
        "--out", metavar="DIR", help="output folder (required for --to pddl; --to up writes DIR/up-summary.json)"
    )
    compile_.set_defaults(run=cmd_compile)
    _scene_commands(commands)
    sample = commands.add_parser(
        "sample",
        help="sample a benchmark suite's train and test problems from scenes",
        description="Sample SUITE_OR_SPEC (a suite of `tgc suites`, a built-in sampler or a sampler YAML) on the "
        "scenes of DIR or on generated ones; writes DIR/domain.pddl, DIR/train/, DIR/test/ and "
        "DIR/manifest.json. The same inputs give byte-identical files.",
    )
    sample.add_argument("suite", metavar="SUITE_OR_SPEC", help="e.g. taskographyv2tiny10, or rearrangement")
    source = sample.add_mutually_exclusive_group(required=True)
    source.add_argument("--scenes", metavar="DIR", help=f"a folder of scene files ({SCENE_KINDS})")
    source.add_argument("--generate", choices=["tiny", "medium"], help="generate the scenes with this preset")
    sample.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    sample.add_argument("--out", metavar="DIR", required=True, help="output folder")
    sample.add_argument("--split", choices=["tiny", "medium"], help="the split of a sampler given by name or file")
    sample.add_argument(
        "--param",
        metavar="NAME=VALUE",
        action="append",
        default=[],
        help="override a sampler parameter, e.g. k=3 (repeatable)",
    )
    for part in ("train", "test"):
        sample.add_argument(
            f"--{part}-problems",
            type=COUNT,
            metavar="N",
            help=f"{part} problems (default: the split's, or the sampler's suite: key)",
        )
        sample.add_argument(
            f"--{part}-scenes",
            type=COUNT,
            metavar="N",
            help=f"{part} scenes; any number of scenes splits the source by count",
        )
    sample.add_argument("--quiet", action="store_true", help="no progress bar (also without a terminal)")
    sample.set_defaults(run=cmd_sample)
    plan_ = commands.add_parser(
        "plan",
        help="solve a problem with a planner and validate the plan on the full problem",
        description="Exit code 0 when solved, 1 when not (timeout, memout, unsolvable, error, invalid), "
        "2 on bad input.",
    )
    _add_domain_and_problem(plan_, DOMAIN_HELP)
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
        help="improve a satisficing planner's plan for up to 1 s: its work reordered where the routes between "
        "cost least, then plan-neighbourhood search and action elimination (default: without --planner)",
    )
    plan_.add_argument(
        "--budget",
        type=SECONDS,
        metavar="S",
        help="the best plan within S seconds of wall (the whole process): the plan is improved until then, "
        "with restarts, and validated (an anytime planner stops in time for that)",
    )
    plan_.add_argument("--timeout", type=SECONDS, metavar="S", help="wall-clock limit in seconds for the planner")
    plan_.add_argument("--memory", type=MEGABYTES, metavar="MB", help="memory limit in MB for the planner")
    _add_scrub(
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
    plan_.add_argument("--out", metavar="PLAN", help="write the plan to this file")
    _add_json(plan_, "the summary (status, times, sizes, SCRUB, messages) and the plan")
    plan_.set_defaults(run=cmd_plan)
    validate = commands.add_parser("validate", help="check a plan against a domain and problem")
    _add_domain_and_problem(validate, DOMAIN_HELP)
    validate.add_argument("plan", metavar="PLAN", help="a plan: one (action arg ...) per line, ';' comments")
    _add_json(validate, "the verdict, the plan's length and cost, the failed step")
    validate.set_defaults(run=cmd_validate)
    scrub = commands.add_parser(
        "scrub",
        help="sparsify a problem for its goal with SCRUB, or check a domain's SCRUB relations",
        description="tgc scrub DOMAIN PROBLEM --out FILE sparsifies PROBLEM; tgc scrub --check DOMAIN --sampler S "
        "plans sampled problems optimally, full and scrubbed, and says what the scrub: section misses "
        "(exit 1 where a plan is lost or an optimum longer).",
    )
    scrub.add_argument(
        "domain", metavar="DOMAIN", help="a built-in domain, a YAML spec or a PDDL domain file (see --relations)"
    )
    scrub.add_argument("problem", metavar="PROBLEM", nargs="?", help="a PDDL problem file (not with --check)")
    scrub.add_argument("--param", metavar="NAME=VALUE", action="append", default=[], help="a spec parameter")
    _add_relations(scrub)
    scrub.add_argument("--out", metavar="FILE", help="the scrubbed problem to write")
    scrub.add_argument("--check", action="store_true", help="check the domain's SCRUB relations on sampled problems")
    scrub.add_argument("--sampler", metavar="SAMPLER", help="--check: a built-in sampler or a sampler file")
    scrub.add_argument("--problems", type=COUNT, default=6, help="--check: how many problems (default: 6)")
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
    _add_json(scrub, "the file written, the mode and --stats's sizes")
    scrub.set_defaults(run=cmd_scrub)
    planners = commands.add_parser("planners", help="list the planners, their kind and whether they run here")
    _add_json(planners, "each planner (name, kind, accepts, engine, why it does not run here) and UP's engines")
    planners.set_defaults(run=cmd_planners)
    sat = commands.add_parser("sat", help="SAT tools: decode a solver's model of `tgc compile --to sat` output")
    sat_commands = sat.add_subparsers(dest="sat_command", metavar="SUBCOMMAND", required=True)
    decode = sat_commands.add_parser("decode", help="turn a SAT solver's model into a plan")
    decode.add_argument("dir", metavar="DIR", help="the folder `tgc compile --to sat` wrote (its varmap.json)")
    decode.add_argument("model", metavar="MODEL", help="the solver's output: DIMACS 'v' lines, or literals")
    decode.add_argument("--out", metavar="PLAN", help="also write the plan to this file")
    decode.set_defaults(run=cmd_sat_decode)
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
        help="run each planner as `tgc plan --improve` (its plan improved for up to 1 s); its rows are NAME+improve",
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
    _add_json(bench, "the database, jobs, skipped, run, the count per status, running elsewhere")
    bench.set_defaults(run=cmd_bench)
    train = commands.add_parser(
        "train",
        help="train the learned planners' object and room scorers (and the relational policy) on a suite's "
        "training problems",
        description="Labels are the objects of a teacher planner's plans; the checkpoint with the lowest "
        "validation loss (a fifth of the problems held out) is kept.",
    )
    train.add_argument("suite", metavar="SUITE", help="a suite name, a `tgc sample` folder or an official folder")
    train.add_argument("--planner-teacher", default="fd-lama-first", help="the teacher (default: fd-lama-first)")
    train.add_argument("--epochs", type=COUNT, default=20, help="training epochs (default: 20)")
    train.add_argument("--seed", type=int, default=0, help="seed of the split, the shuffles and the weights")
    train.add_argument("--out", metavar="MODEL.pt", required=True, help="the model file to write")
    train.add_argument("--limit", type=COUNT, metavar="N", help="the first N training problems")
    train.add_argument("--timeout", type=SECONDS, default=30.0, help="the teacher's limit per problem (default: 30)")
    train.add_argument("--quiet", action="store_true", help="no progress bars (also without a terminal)")
    train.add_argument(
        "--policy",
        action="store_true",
        help="also train the relational policy (planner relational-policy) on the teacher's choice in each state",
    )
    train.set_defaults(run=cmd_train)
    report = commands.add_parser("report", help="paper-style tables and plots from a results database")
    report.add_argument("--db", default="results.sqlite", help="the results database (default: results.sqlite)")
    report.add_argument("--format", choices=["md", "latex", "csv"], default="md", help="table format (default: md)")
    report.add_argument(
        "--plot",
        metavar="OUT.png",
        help="also draw coverage against time, time against length, failures, two planners per problem and "
        "SCRUB's share of objects",
    )
    report.add_argument(
        "--compare", metavar="A,B", help="--plot: the two planners compared per problem (default: those sharing most)"
    )
    report.set_defaults(run=cmd_report)
    listing = commands.add_parser("suites", help="list the benchmark suites")
    _add_json(listing, "each suite: name, sampler, params, split, train and test counts")
    listing.set_defaults(run=cmd_suites)


DOMAIN_HELP = "a built-in domain, a YAML spec or a PDDL domain file"
VOXEL_HELP = "grid cell side in metres for the locations of a raw scene (default: specs/knowledge.yaml, 0.1)"
SCENE_KINDS = "a Gibson .npz, a Spark-DSG JSON, a Taskography PDDL problem or a tgc scene YAML/JSON"


def cmd_scene_info(args: argparse.Namespace) -> int:
    from tgc.scenes.load import detect, load_scene

    loaded = load_scene(args.file, args.voxel)
    scene = loaded.scene
    info = {
        "scene": scene.name,
        "file": str(args.file),
        "format": detect(Path(args.file)),
        "counts": dict(scene.counts()),
        "floors": [
            {"label": scene.attrs(floor)["label"], "rooms": len(scene.children(floor))}
            for floor in scene.children(scene.name)
        ],
        "doors": scene.room_graph().number_of_edges(),
        "start": loaded.start,
        "bag_slots": loaded.params.get("bag_slots"),
    }
    if args.json:
        return _print_json(info)
    print(f"scene '{info['scene']}' from {info['file']} ({info['format']})")
    for kind, count in info["counts"].items():
        print(f"  {kind + 's':12s} {count}")
    for floor in info["floors"]:
        print(f"  floor {floor['label']}: {floor['rooms']} rooms")
    print(f"  doors        {info['doors']} (rooms connected: {'yes' if info['doors'] else 'n/a'})")
    if info["start"]:
        slots = f", {info['bag_slots']} bag slots" if info["bag_slots"] is not None else ""
        print(f"  task: agent starts at {info['start']}{slots}")
    return EXIT_OK


def cmd_scene_convert(args: argparse.Namespace) -> int:
    from tgc.scenes.load import load_scene
    from tgc.scenes.scenefile import dump_scene

    text = dump_scene(load_scene(args.file, args.voxel).scene, args.to)
    out = Path(args.out)
    write_files(out.parent, {out.name: text})
    print(out)
    return EXIT_OK


def cmd_scene_draw(args: argparse.Namespace) -> int:
    from tgc.scenes.draw import draw_scene
    from tgc.scenes.load import load_scene

    draw_scene(load_scene(args.file, args.voxel).scene, Path(args.out))
    print(args.out)
    return EXIT_OK


def cmd_scene_generate(args: argparse.Namespace) -> int:
    from tgc.scenes.generator import generate
    from tgc.scenes.scenefile import dump_scene

    out = Path(args.out)
    fmt = "json" if out.suffix.lower() == ".json" else "yaml"
    write_files(out.parent, {out.name: dump_scene(generate(args.preset, args.seed), fmt)})
    print(out)
    return EXIT_OK


def cmd_plan(args: argparse.Namespace) -> int:
    from tgc import ir
    from tgc.planning import plan

    started = STARTED
    domain, problem = _domain_and_problem(args)
    from tgc.planning import FIRST_PLANNER

    planner = args.planner or FIRST_PLANNER
    report = plan(
        domain,
        problem,
        planner,
        args.timeout,
        args.memory,
        args.scrub,
        started,
        args.stats,
        args.model,
        budget=args.budget,
        improve=args.planner is None if args.improve is None else args.improve,
    )
    if args.out and report.plan:
        out = Path(args.out)
        kind = "general cost" if ir.judged_by_cost(domain, problem) else "unit cost"
        write_files(out.parent, {out.name: "\n".join(report.plan) + f"\n; cost = {report.cost} ({kind})\n"})
    if args.json:
        _print_json(report.as_json())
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
        if args.scrub:
            fallback = " after the instance mode failed" if report.scrub_fallback else ""
            print(f"; SCRUB ({report.scrub}{fallback}) kept {report.objects_kept} of {report.objects_total} objects")
        if report.stats:
            _print_stats(report.stats, "; ")
        if report.replanning_steps is not None:
            print(f"; {report.replanning_steps} planner call(s), the last on {report.objects_used} objects")
        if report.message:
            print("; " + report.message.replace("\n", "\n; "))
    return EXIT_OK if report.status == "solved" else EXIT_FAILED


def cmd_validate(args: argparse.Namespace) -> int:
    from tgc.errors import read_source
    from tgc.validate import parse_plan, validate_plan

    domain, problem = _domain_and_problem(args)
    steps = parse_plan(read_source(args.plan))
    verdict = validate_plan(domain, problem, steps)
    if args.json:
        _print_json(
            {
                "valid": verdict.valid,
                "message": verdict.message,
                "length": len(steps),
                "cost": verdict.cost,
                "failed_step": verdict.failed_step,
            }
        )
    else:
        print(verdict.message if verdict else f"invalid: {verdict.message}")
    return EXIT_OK if verdict else EXIT_FAILED


def cmd_planners(args: argparse.Namespace) -> int:
    from tgc.backends.planners import PLANNERS

    listed = [
        {"name": p.name, "kind": p.kind, "accepts": p.accepts, "engine": p.engine, "unavailable": p.unavailable()}
        for p in PLANNERS.values()
    ]
    up_engines = None
    if importlib.util.find_spec("unified_planning") is not None:
        from tgc.backends.planners.up_engine import installed_engines

        up_engines = sorted(installed_engines())
    if args.json:
        return _print_json({"planners": listed, "up_engines": up_engines})
    width = max(len(p["engine"]) for p in listed)
    accepts = max(len(p["accepts"]) for p in listed)
    print(f"{'planner':22s} {'kind':12s} {'accepts':{accepts}s} {'engine':{width}s} runs here")
    for p in listed:
        runs = "yes" if p["unavailable"] is None else "no: " + p["unavailable"]
        print(f"{p['name']:22s} {p['kind']:12s} {p['accepts']:{accepts}s} {p['engine']:{width}s} {runs}")
    if up_engines is not None:
        print("unified-planning's planners, as --planner up:NAME: " + ", ".join(up_engines))
    return EXIT_OK


def cmd_scrub(args: argparse.Namespace) -> int:
    from tgc.backends.pddl import render_problem
    from tgc.passes.scrub import scrub

    if args.check:
        return _scrub_check(args)
    if args.problem is None or args.out is None:
        raise TgcError("tgc scrub needs a PROBLEM and --out FILE", hint="or --check --sampler S to check the domain")
    domain, problem = _domain_and_problem(args)
    small = scrub(domain, problem, args.mode)
    out = Path(args.out)
    write_files(out.parent, {out.name: render_problem(small)})
    stats = None
    if args.stats:
        from tgc.stats import problem_stats

        stats = {"full": problem_stats(domain, problem), "scrubbed": problem_stats(domain, small)}
    if args.json:
        return _print_json({"out": str(out), "mode": args.mode, "stats": stats})
    print(out)
    if stats:
        _print_stats(stats)
    return EXIT_OK


def _scrub_check(args: argparse.Namespace) -> int:
    """tgc scrub --check: plans kept and optimal lengths on sampled problems, or what to declare."""
    from tgc.loading import load_domain
    from tgc.scrub_check import check_scrub

    if args.problem is not None or args.sampler is None:
        raise TgcError("tgc scrub --check takes DOMAIN and --sampler SAMPLER, no problem")
    domain = load_domain(args.domain, _params(args.param), args.relations)
    checked = check_scrub(domain, args.sampler, args.problems, args.planner, args.timeout, args.mode, args.seed)
    print(f"{'scene':24s} {'objects':>11s} {'full':>6s} {'scrubbed':>9s}  verdict")
    for c in checked:
        full, scrubbed = ("-" if n is None else str(n) for n in (c.full_length, c.scrubbed_length))
        print(f"{c.scene:24s} {c.kept:5d}/{c.total:<5d} {full:>6s} {scrubbed:>9s}  {c.verdict}")
        if c.dropped_used:
            print(f"  dropped but used by the full plan: {', '.join(c.dropped_used)}")
        for suggestion in c.suggestions:
            print(f"  would keep them: {suggestion}")
    bad = [c for c in checked if c.verdict != "ok" and not c.verdict.startswith("undecided")]
    print(f"{len(checked) - len(bad)} of {len(checked)} problems keep their optimal plans ({args.mode} mode)")
    return EXIT_FAILED if bad else EXIT_OK


def _add_json(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument("--json", action="store_true", help=f"print one JSON object: {what}")


def _print_json(data: dict) -> int:
    """A command's `--json` output: one object (its schema in the README's table)."""
    print(json.dumps(data, indent=1))
    return EXIT_OK


def _print_stats(stats: dict[str, dict], prefix: str = "") -> None:
    print(prefix + f"{'':22s}" + "".join(f" {column:>10s}" for column in stats))
    for key in next(iter(stats.values())):
        print(prefix + f"{key:22s}" + "".join(f" {sizes[key]:>10}" for sizes in stats.values()))


def cmd_sample(args: argparse.Namespace) -> int:
    from tgc.suites import sample

    manifest = sample(
        args.suite,
        Path(args.out),
        args.seed,
        Path(args.scenes) if args.scenes else None,
        args.generate,
        args.split,
        _params(args.param),
        args.quiet,
        {
            part: {
                key: value for key in ("problems", "scenes") if (value := getattr(args, f"{part}_{key}")) is not None
            }
            for part in ("train", "test")
        },
    )
    counts = {part: sum(p["split"] == part for p in manifest["problems"]) for part in ("train", "test")}
    skipped = manifest["skipped_scenes"]
    print(
        f"{args.out}: {manifest['suite']} ({manifest['sampler']} {manifest['params']}), "
        f"{counts['train']} train and {counts['test']} test problems, seed {args.seed}"
        + (
            f"; {len(skipped)} scene(s) skipped that could not give its tasks (manifest.json says why)"
            if skipped
            else ""
        )
    )
    return EXIT_OK


def cmd_suites(args: argparse.Namespace) -> int:
    from tgc.dsl.sampler import load_sampler
    from tgc.suites import split_plan, suites

    listed = []
    for suite in suites().values():
        sampler = load_sampler(suite.sampler, {k: str(v) for k, v in suite.params.items()})
        plan = split_plan(suite.split, sampler.split)["lists"]
        listed.append(
            {
                "name": suite.name,
                "sampler": suite.sampler,
                "params": dict(suite.params),
                "split": suite.split,
                "train": plan["train"]["problems"],
                "test": plan["test"]["problems"],
            }
        )
    if args.json:
        return _print_json({"suites": listed})
    print(f"{'suite':40s} {'sampler':22s} {'params':18s} {'split':7s} train test")
    for suite in listed:
        params = " ".join(f"{k}={v}" for k, v in suite["params"].items())
        print(
            f"{suite['name']:40s} {suite['sampler']:22s} {params:18s} {suite['split']:7s} {suite['train']:5d} "
            f"{suite['test']:4d}"
        )
    return EXIT_OK


def _scene_commands(commands) -> None:
    scene = commands.add_parser(
        "scene",
        help="inspect, convert, draw and generate 3D scene graphs",
        description=f"Scene graph files: {SCENE_KINDS}, detected by content.",
    )
    sub = scene.add_subparsers(dest="scene_command", metavar="SUBCOMMAND")
    sub.required = True
    info = sub.add_parser("info", help="counts per level, floors and connectivity of a scene")
    info.add_argument("file", metavar="FILE", help=f"a scene: {SCENE_KINDS}")
    info.add_argument("--voxel", type=float, metavar="M", help=VOXEL_HELP)
    _add_json(info, "counts per kind, floors, doors, the task's start and bag slots")
    info.set_defaults(run=cmd_scene_info)
    convert = sub.add_parser("convert", help="write a scene as a tgc scene file (full form, lossless)")
    convert.add_argument("file", metavar="FILE", help=f"a scene: {SCENE_KINDS}")
    convert.add_argument("--voxel", type=float, metavar="M", help=VOXEL_HELP)
    convert.add_argument("--to", choices=["yaml", "json"], default="yaml", help="output format (default: yaml)")
    convert.add_argument("--out", metavar="OUT", required=True, help="the file to write")
    convert.set_defaults(run=cmd_scene_convert)
    draw = sub.add_parser("draw", help="draw a scene's floors, rooms, doors, places, receptacles and items (PNG)")
    draw.add_argument("file", metavar="FILE", help=f"a scene: {SCENE_KINDS}")
    draw.add_argument("--voxel", type=float, metavar="M", help=VOXEL_HELP)
    draw.add_argument("--out", metavar="PNG", required=True, help="the picture to write")
    draw.set_defaults(run=cmd_scene_draw)
    generate = sub.add_parser("generate", help="generate a Gibson-like building from a seed")
    generate.add_argument(
        "--preset",
        choices=["tiny", "medium"],
        default="tiny",
        help="statistics of the official tiny or medium scenes (default: tiny)",
    )
    generate.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    generate.add_argument("--out", metavar="FILE", required=True, help="the scene file to write (.yaml or .json)")
    generate.set_defaults(run=cmd_scene_generate)


def _add_verbosity(parser: argparse.ArgumentParser) -> None:
    """-v/--verbose on every command (argparse has no public walk of its subparsers)."""
    subcommands = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    for action in subcommands:
        for sub in action.choices.values():
            _add_verbosity(sub)
    if not subcommands:
        parser.add_argument(
            "-v", "--verbose", action="count", default=0, help="say on stderr what tgc does (-vv: also what it runs)"
        )


def _logging(verbosity: int) -> None:
    """tgc's log on stderr: warnings only by default, -v what it does, -vv the commands it runs."""
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("tgc: %(message)s"))
    root = logging.getLogger("tgc")
    root.handlers[:] = [handler]
    root.setLevel({0: logging.WARNING, 1: logging.INFO}.get(verbosity, logging.DEBUG))
    root.propagate = False


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    _logging(getattr(args, "verbose", 0))
    try:
        return args.run(args)
    except TgcError as exc:
        print(exc.render(), file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader went away (tgc suites | head): not an error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except Exception as exc:  # a bug in tgc, not in the input: say so in one line
        if os.environ.get("TGC_DEBUG"):
            raise
        print(
            f"tgc: internal error: {type(exc).__name__}: {exc}\n"
            "hint: this is a bug in tgc; rerun with TGC_DEBUG=1 for the traceback and report it",
            file=sys.stderr,
        )
        return EXIT_INTERNAL
