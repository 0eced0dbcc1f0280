"""`tgc validate`: whether a plan solves a problem, and where it fails."""

from __future__ import annotations

import argparse

from tgc.commands.common import (
    DOMAIN_HELP,
    EXIT_FAILED,
    EXIT_OK,
    add_domain_and_problem,
    add_json,
    load_domain_and_problem,
    print_json,
)


def cmd_validate(args: argparse.Namespace) -> int:
    from tgc.errors import read_source
    from tgc.validate import parse_plan, validate_plan

    domain, problem = load_domain_and_problem(args)
    steps = parse_plan(read_source(args.plan))
    verdict = validate_plan(domain, problem, steps)
    if args.json:
        print_json(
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


def register(commands) -> None:
    validate = commands.add_parser("validate", help="check a plan against a domain and problem")
    add_domain_and_problem(validate, DOMAIN_HELP)
    validate.add_argument("plan", metavar="PLAN", help="a plan: one (action arg ...) per line, ';' comments")
    add_json(validate, "the verdict, the plan's length and cost, the failed step")
    validate.set_defaults(run=cmd_validate)
