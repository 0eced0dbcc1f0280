"""The `tgc` command line. Heavy libraries (unified_planning) are imported by the commands
that need them only, so `tgc --help` and `tgc compile --to pddl` start fast."""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

from tgc import __version__
from tgc.errors import TgcError

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


def _params(pairs: list[str]) -> dict[str, str]:
    out = {}
    for pair in pairs:
        name, sep, value = pair.partition("=")
        if not sep or not name:
            raise TgcError(f"--param takes NAME=VALUE, not '{pair}'", hint="e.g. --param max_item_slots=4")
        out[name.strip()] = value
    return out


def write_files(out_dir: Path, files: dict[str, str]) -> None:
    """Write all files or none: each goes to a temporary file first, then is renamed."""
    out_dir.mkdir(parents=True, exist_ok=True)
    staged = []
    try:
        for name, text in files.items():
            fd, tmp = tempfile.mkstemp(dir=out_dir, prefix=f".{name}.", suffix=".tmp")
            with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
                f.write(text)
            staged.append((tmp, out_dir / name))
        for tmp, final in staged:
            os.replace(tmp, final)
    finally:
        for tmp, _ in staged:
            if os.path.exists(tmp):
                os.unlink(tmp)


def cmd_compile(args: argparse.Namespace) -> int:
    from tgc.loading import load_domain, load_problem

    domain = load_domain(args.domain, _params(args.param))
    problem = load_problem(args.problem, domain) if args.problem else None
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
    return parser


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
