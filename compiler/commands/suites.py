"""`tgc suites`: the built-in benchmark suites."""

from __future__ import annotations

import argparse

from tgc.commands.common import (
    EXIT_OK,
    add_json,
    print_json,
)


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
        return print_json({"suites": listed})
    print(f"{'suite':40s} {'sampler':22s} {'params':18s} {'split':7s} train test")
    for suite in listed:
        params = " ".join(f"{k}={v}" for k, v in suite["params"].items())
        print(
            f"{suite['name']:40s} {suite['sampler']:22s} {params:18s} {suite['split']:7s} {suite['train']:5d} "
            f"{suite['test']:4d}"
        )
    return EXIT_OK


def register(commands) -> None:
    listing = commands.add_parser("suites", help="list the benchmark suites")
    add_json(listing, "each suite: name, sampler, params, split, train and test counts")
    listing.set_defaults(run=cmd_suites)
