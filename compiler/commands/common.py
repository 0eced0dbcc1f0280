"""What the commands share: exit codes, argument types and groups, JSON and table output, and
the clock `tgc plan --budget` counts from."""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

from tgc.errors import TgcError
from tgc.passes.scrub import MODES as SCRUB_MODES  # noqa: F401 - the commands' choices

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


ENDS_PROCESS = False  # set where tgc runs as its own process (tgc.cli.run), not called in one


def finished(code: int) -> int:
    """A command's exit code; where tgc is its own process, the process' end right here, the
    output flushed: what the command built is not freed one object at a time (a ground task of
    gigabytes took half a minute), so --timeout bounds the process, not only the planner."""
    if ENDS_PROCESS:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    return code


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


def output(folder: bool):
    """An argparse type for --out: a path tgc can write (tgc.files.check_output), checked as the
    command line is read, before any work."""

    def check(text: str) -> Path:
        from tgc.files import check_output

        return check_output(text, folder)

    check.__name__ = "folder" if folder else "file"
    return check


OUT_FILE, OUT_FOLDER = output(folder=False), output(folder=True)
SECONDS = bounded(float, 0.001, 1e7)
MEGABYTES = bounded(int, 1, 10**7)
COUNT = bounded(int, 1, 10**9)
DEFAULT_BOUND_SECONDS = 60.0  # `--bound` without a number (tgc.bounds)


def parse_params(pairs: list[str], option: str = "--param") -> dict[str, str]:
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


def load_domain_and_problem(args: argparse.Namespace, required: bool = True):
    """DOMAIN and the problem of plan, validate, scrub and compile, loaded and checked: PROBLEM,
    or one made from --scene (with --goal and --input) where the command takes it; None where
    neither is given and `required` is false."""
    from tgc.loading import load_domain, load_problem

    params = parse_params(args.param)
    if getattr(args, "scene", None):
        if args.problem:
            raise TgcError("give a problem or --scene, not both")
        return scene_problem(args, params)
    if getattr(args, "goal", None) or getattr(args, "input", None):
        raise TgcError("--goal and --input apply to a problem made from --scene")
    if args.problem is None and required:
        raise TgcError("give a PROBLEM file, or --scene FILE to make the problem from a scene graph")
    domain = load_domain(args.domain, params, args.relations)
    return domain, load_problem(args.problem, domain) if args.problem else None


SCRUB_MODES_HELP = (
    "SCRUB mode: authors (the paper's: every room), paths (only rooms on paths between the agent and "
    "the goal; complete), routes (the rooms of short routes between them: complete, one route where the "
    "room graph has cycles), instances (routes, keeping one nearest instance per goal class)"
)


def add_scrub(parser: argparse.ArgumentParser, default: str, help_text: str) -> None:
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


def add_relations(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--relations", metavar="FILE.yaml", help=RELATIONS_HELP)


def add_domain_and_problem(parser: argparse.ArgumentParser, domain_help: str, scene: bool = False) -> None:
    """DOMAIN PROBLEM; with `scene`, PROBLEM or the options that make it from a scene graph."""
    parser.add_argument("domain", metavar="DOMAIN", help=domain_help)
    if scene:
        parser.add_argument("problem", metavar="PROBLEM", nargs="?", help="a PDDL problem file (or --scene)")
        add_scene_source(parser)
    else:
        parser.add_argument("problem", metavar="PROBLEM", help="a PDDL problem file")
    parser.add_argument("--param", metavar="NAME=VALUE", action="append", default=[], help="a spec parameter")
    add_relations(parser)


def add_scene_source(parser: argparse.ArgumentParser) -> None:
    """--scene, --goal, --input and --voxel: a problem made from a scene graph."""
    parser.add_argument(
        "--scene",
        metavar="FILE",
        help="make the problem from a scene graph (" + SCENE_KINDS + "), bound as the domain spec's scene section says",
    )
    parser.add_argument(
        "--goal",
        metavar="FORMULA",
        help='the goal of the problem made from --scene, e.g. "inreceptacle(item3_cup_smallitem, '
        "receptacle7_sink)\" (default: the scene file's own goal, or none)",
    )
    parser.add_argument(
        "--input",
        metavar="NAME=VALUE",
        action="append",
        default=[],
        help="a scene input of the spec (repeatable), e.g. start=place0_door_room1_kitchen",
    )
    parser.add_argument("--voxel", type=float, metavar="M", help=VOXEL_HELP)


def add_bound(parser: argparse.ArgumentParser, help_text: str) -> None:
    """`--bound [S]`: a lower bound on the optimal cost found in S seconds (tgc.bounds)."""
    parser.add_argument(
        "--bound",
        type=SECONDS,
        nargs="?",
        const=DEFAULT_BOUND_SECONDS,
        metavar="S",
        help=f"{help_text} (S: its seconds, default {DEFAULT_BOUND_SECONDS:g})",
    )


def add_json(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument("--json", action="store_true", help=f"print one JSON object: {what}")


def print_json(data: dict) -> int:
    """A command's `--json` output: one object (its schema in docs/cli.md's table)."""
    print(json.dumps(data, indent=1))
    return EXIT_OK


def print_stats(stats: dict[str, dict], prefix: str = "") -> None:
    print(prefix + f"{'':22s}" + "".join(f" {column:>10s}" for column in stats))
    for key in next(iter(stats.values())):
        print(prefix + f"{key:22s}" + "".join(f" {sizes[key]:>10}" for sizes in stats.values()))


DOMAIN_HELP = "a built-in domain, a YAML spec or a PDDL domain file"


VOXEL_HELP = "grid cell side in metres for the locations of a raw scene (default: specs/knowledge.yaml, 0.1)"


SCENE_KINDS = "a Gibson .npz, a Spark-DSG JSON, a Taskography PDDL problem or a tgc scene YAML/JSON"


def scene_problem(args: argparse.Namespace, params: dict[str, str]):
    """The domain and the problem bound from --scene (its own start, bag slots and goal where
    the scene is a PDDL problem, overridden by --input, --param and --goal)."""
    from tgc.api import bind_scene
    from tgc.loading import load_domain
    from tgc.scenes.load import load_scene

    loaded = load_scene(args.scene, args.voxel)
    domain = load_domain(args.domain, {**loaded.params, **params}, args.relations)
    return domain, bind_scene(domain, loaded, args.goal, parse_params(args.input, "--input"), goal_name="--goal")
