"""`tgc sat decode`: a SAT solver's model of `tgc compile --to sat` output as a plan."""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path

from tgc.commands.common import (
    EXIT_OK,
    OUT_FILE,
)
from tgc.errors import TgcError
from tgc.files import write_files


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


def register(commands) -> None:
    sat = commands.add_parser("sat", help="SAT tools: decode a solver's model of `tgc compile --to sat` output")
    sat_commands = sat.add_subparsers(dest="sat_command", metavar="SUBCOMMAND", required=True)
    decode = sat_commands.add_parser("decode", help="turn a SAT solver's model into a plan")
    decode.add_argument("dir", metavar="DIR", help="the folder `tgc compile --to sat` wrote (its varmap.json)")
    decode.add_argument("model", metavar="MODEL", help="the solver's output: DIMACS 'v' lines, or literals")
    decode.add_argument("--out", metavar="PLAN", type=OUT_FILE, help="also write the plan to this file")
    decode.set_defaults(run=cmd_sat_decode)
