"""`tgc compile`: a domain (and a problem) through the IR to PDDL, STRIPS, SAS+, SAT or a unified-planning problem."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from tgc.commands.common import (
    EXIT_OK,
    OUT_FOLDER,
    add_relations,
    add_scene_source,
    add_scrub,
    bounded,
    load_domain_and_problem,
)
from tgc.errors import TgcError
from tgc.files import write_files
from tgc.limits import MAX_HORIZON


def cmd_compile(args: argparse.Namespace) -> int:
    domain, problem = load_domain_and_problem(args, required=False)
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
            if domain.has_costs:  # STRIPS has no :functions: pyperplan's reader stops on them
                from tgc.errors import warn
                from tgc.passes.costs import drop_costs

                warn(
                    "--strips drops the action costs (STRIPS has no :functions): plans are judged by length",
                    domain.span,
                    "plan the ADL output (without --strips) where costs matter",
                )
                domain, problem = drop_costs(domain, problem)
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


def register(commands) -> None:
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
    add_relations(compile_)
    add_scene_source(compile_)
    add_scrub(compile_, "paths", "sparsify the problem for its goal with SCRUB (relations declared in the spec)")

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
        "--out",
        metavar="DIR",
        type=OUT_FOLDER,
        help="output folder (required for --to pddl; --to up writes DIR/up-summary.json)",
    )
    compile_.set_defaults(run=cmd_compile)
