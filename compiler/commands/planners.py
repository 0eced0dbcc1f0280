"""`tgc planners`: the planners, what each accepts, and whether it runs here."""

from __future__ import annotations

import argparse
import importlib.util

from tgc.commands.common import (
    EXIT_OK,
    add_json,
    print_json,
)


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
        return print_json({"planners": listed, "up_engines": up_engines})
    width = max(len(p["engine"]) for p in listed)
    accepts = max(len(p["accepts"]) for p in listed)
    print(f"{'planner':22s} {'kind':12s} {'accepts':{accepts}s} {'engine':{width}s} runs here")
    for p in listed:
        runs = "yes" if p["unavailable"] is None else "no: " + p["unavailable"]
        print(f"{p['name']:22s} {p['kind']:12s} {p['accepts']:{accepts}s} {p['engine']:{width}s} {runs}")
    if up_engines is not None:
        print("unified-planning's planners, as --planner up:NAME: " + ", ".join(up_engines))
    return EXIT_OK


def register(commands) -> None:
    planners = commands.add_parser("planners", help="list the planners, their kind and whether they run here")
    add_json(planners, "each planner (name, kind, accepts, engine, why it does not run here) and UP's engines")
    planners.set_defaults(run=cmd_planners)
