"""The `tgc` command line. Heavy libraries (unified_planning) are imported by the commands
that need them only, so `tgc --help` and `tgc compile --to pddl` start fast."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from tgc import __version__
from tgc.errors import TgcError
from tgc.files import write_files

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL = 0, 1, 2, 3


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

    domain = load_domain(args.domain, _params(args.param))
    return domain, load_problem(args.problem, domain)


def _add_domain_and_problem(parser: argparse.ArgumentParser, domain_help: str) -> None:
    parser.add_argument("domain", metavar="DOMAIN", help=domain_help)
    parser.add_argument("problem", metavar="PROBLEM", help="a PDDL problem file")
    parser.add_argument("--param", metavar="NAME=VALUE", action="append", default=[], help="a spec parameter")


def _scene_problem(args: argparse.Namespace, params: dict[str, str]):
    """The domain and the problem bound from --scene (its own start, bag slots and goal where
    the scene is a PDDL problem, overridden by --input, --param and --goal)."""
    from tgc.loading import load_domain, parse_goal
    from tgc.passes.bind import Task, bind
    from tgc.scenes.load import load_scene

    loaded = load_scene(args.scene, args.voxel)
    domain = load_domain(args.domain, {**loaded.params, **params})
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
        domain = load_domain(args.domain, params)
        problem = load_problem(args.problem, domain) if args.problem else None
    if args.scrub:
        from tgc.passes.scrub import scrub

        if problem is None:
            raise TgcError("--scrub needs a problem (--problem or --scene)")
        problem = scrub(domain, problem)
    if args.to == "pddl":
        from tgc.backends.pddl import render_domain, render_problem

        if args.out is None:
            raise TgcError("--to pddl needs --out DIR")
        files = {"domain.pddl": render_domain(domain)}
        if problem is not None:
            files["problem.pddl"] = render_problem(problem)
        write_files(Path(args.out), files)
        for name in files:
            print(Path(args.out) / name)
        return EXIT_OK
    from tgc.backends.up import summary, to_up

    info = summary(to_up(domain, problem))
    if args.out is not None:
        write_files(Path(args.out), {"up-summary.json": json.dumps(info, indent=2) + "\n"})
    print(f"unified-planning problem '{info['name']}'")
    print(f"  kind: {', '.join(info['kind'])}")
    for key in ("types", "fluents", "actions", "objects", "initial_facts", "goals"):
        print(f"  {key.replace('_', ' ')}: {info[key]}")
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
    compile_.add_argument(
        "--scrub",
        action="store_true",
        help="sparsify the problem for its goal with SCRUB (relations declared in the domain spec)",
    )

    compile_.add_argument(
        "--param",
        metavar="NAME=VALUE",
        action="append",
        default=[],
        help="set a parameter of a YAML spec family (repeatable), e.g. max_item_slots=4",
    )
    compile_.add_argument(
        "--to",
        choices=["pddl", "up"],
        default="pddl",
        help="pddl: write DIR/domain.pddl (and DIR/problem.pddl); "
        "up: build a unified-planning problem and print its kind and counts (default: pddl)",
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
    sample.set_defaults(run=cmd_sample)
    plan_ = commands.add_parser(
        "plan",
        help="solve a problem with a planner and validate the plan on the full problem",
        description="Exit code 0 when solved, 1 when not (timeout, memout, unsolvable, error, invalid), "
        "2 on bad input.",
    )
    _add_domain_and_problem(plan_, DOMAIN_HELP)
    plan_.add_argument(
        "--planner", default="fd-lama-first", help="a planner of `tgc planners` (default: fd-lama-first)"
    )
    plan_.add_argument("--timeout", type=float, metavar="S", help="wall-clock limit in seconds for the planner")
    plan_.add_argument("--memory", type=int, metavar="MB", help="memory limit in MB for the planner")
    plan_.add_argument("--scrub", action="store_true", help="plan on the SCRUBbed problem (validated on the full one)")
    plan_.add_argument("--out", metavar="PLAN", help="write the plan to this file")
    plan_.add_argument("--json", action="store_true", help="print one JSON object with the summary and the plan")
    plan_.set_defaults(run=cmd_plan)
    validate = commands.add_parser("validate", help="check a plan against a domain and problem")
    _add_domain_and_problem(validate, DOMAIN_HELP)
    validate.add_argument("plan", metavar="PLAN", help="a plan: one (action arg ...) per line, ';' comments")
    validate.set_defaults(run=cmd_validate)
    scrub = commands.add_parser("scrub", help="sparsify a problem for its goal with SCRUB")
    _add_domain_and_problem(scrub, "a built-in domain or a YAML spec that declares scrub relations")
    scrub.add_argument("--out", metavar="FILE", required=True, help="the scrubbed problem to write")
    scrub.add_argument(
        "--stats",
        action="store_true",
        help="print objects, initial facts, ground operators and state variables before and after "
        "(the last two from Fast Downward's translator)",
    )
    scrub.set_defaults(run=cmd_scrub)
    planners = commands.add_parser("planners", help="list the planners, their kind and whether they run here")
    planners.set_defaults(run=cmd_planners)
    listing = commands.add_parser("suites", help="list the benchmark suites")
    listing.set_defaults(run=cmd_suites)
    return parser


DOMAIN_HELP = "a built-in domain, a YAML spec or a PDDL domain file"
VOXEL_HELP = "grid cell side in metres for the locations of a raw scene (default: specs/knowledge.yaml, 0.1)"
SCENE_KINDS = "a Gibson .npz, a Spark-DSG JSON, a Taskography PDDL problem or a tgc scene YAML/JSON"


def cmd_scene_info(args: argparse.Namespace) -> int:
    from tgc.scenes.load import detect, load_scene

    loaded = load_scene(args.file, args.voxel)
    scene = loaded.scene
    rooms = scene.room_graph()
    print(f"scene '{scene.name}' from {args.file} ({detect(Path(args.file))})")
    for kind, count in scene.counts().items():
        print(f"  {kind + 's':12s} {count}")
    for floor in scene.children(scene.name):
        print(f"  floor {scene.attrs(floor)['label']}: {len(scene.children(floor))} rooms")
    print(f"  doors        {rooms.number_of_edges()} (rooms connected: {'yes' if rooms.number_of_edges() else 'n/a'})")
    if loaded.start:
        print(
            f"  task: agent starts at {loaded.start}"
            + (f", {loaded.params['bag_slots']} bag slots" if "bag_slots" in loaded.params else "")
        )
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
    import time

    from tgc.planning import plan

    started = time.perf_counter()
    domain, problem = _domain_and_problem(args)
    report = plan(domain, problem, args.planner, args.timeout, args.memory, args.scrub, started)
    if args.out and report.plan:
        out = Path(args.out)
        write_files(out.parent, {out.name: "\n".join(report.plan) + f"\n; cost = {report.length} (unit cost)\n"})
    if args.json:
        print(json.dumps(report.as_json(), indent=1))
    else:
        for step in report.plan:
            print(step)
        length = f", length {report.length}" if report.length is not None else ""
        print(f"; status: {report.status}{length}")
        print(
            f"; wall {report.wall_seconds:.2f} s: compile {report.compile_seconds:.2f}, planner "
            f"{report.planner_seconds:.2f}, validate {report.validate_seconds:.2f}"
            + (f"; {report.expansions} expansions" if report.expansions is not None else "")
        )
        if args.scrub:
            print(f"; SCRUB kept {report.objects_kept} of {report.objects_total} objects")
        if report.message:
            print("; " + report.message.replace("\n", "\n; "))
    return EXIT_OK if report.status == "solved" else EXIT_FAILED


def cmd_validate(args: argparse.Namespace) -> int:
    from tgc.errors import read_source
    from tgc.validate import parse_plan, validate_plan

    domain, problem = _domain_and_problem(args)
    verdict = validate_plan(domain, problem, parse_plan(read_source(args.plan)))
    print(verdict.message if verdict else f"invalid: {verdict.message}")
    return EXIT_OK if verdict else EXIT_FAILED


def cmd_planners(args: argparse.Namespace) -> int:
    from tgc.backends.planners import PLANNERS

    print(f"{'planner':22s} {'kind':12s} {'engine':36s} runs here")
    for p in PLANNERS.values():
        reason = p.unavailable()
        print(f"{p.name:22s} {p.kind:12s} {p.engine:36s} {'yes' if reason is None else 'no: ' + reason}")
    return EXIT_OK


def cmd_scrub(args: argparse.Namespace) -> int:
    from tgc.backends.pddl import render_problem
    from tgc.passes.scrub import scrub

    domain, problem = _domain_and_problem(args)
    small = scrub(domain, problem)
    out = Path(args.out)
    write_files(out.parent, {out.name: render_problem(small)})
    print(out)
    if args.stats:
        from tgc.stats import problem_stats

        before, after = problem_stats(domain, problem), problem_stats(domain, small)
        print(f"{'':22s} {'full':>10s} {'scrubbed':>10s}")
        for key in before:
            print(f"{key:22s} {before[key]:>10} {after[key]:>10}")
    return EXIT_OK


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
    )
    counts = {part: sum(p["split"] == part for p in manifest["problems"]) for part in ("train", "test")}
    print(
        f"{args.out}: {manifest['suite']} ({manifest['sampler']} {manifest['params']}), "
        f"{counts['train']} train and {counts['test']} test problems, seed {args.seed}"
    )
    return EXIT_OK


def cmd_suites(args: argparse.Namespace) -> int:
    from tgc.dsl.sampler import load_sampler
    from tgc.suites import split_plan, suites

    print(f"{'suite':40s} {'sampler':22s} {'params':18s} {'split':7s} train test")
    for suite in suites().values():
        sampler = load_sampler(suite.sampler, {k: str(v) for k, v in suite.params.items()})
        plan = split_plan(suite.split, sampler.split)["lists"]
        params = " ".join(f"{k}={v}" for k, v in suite.params.items())
        print(
            f"{suite.name:40s} {suite.sampler:22s} {params:18s} {suite.split:7s} {plan['train']['problems']:5d} "
            f"{plan['test']['problems']:4d}"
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


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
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
