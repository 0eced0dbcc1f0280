"""Our compiled domains plan like the official ones.

For official problems of every Taskography domain (v1's problems are v2 problems restricted
to v1's vocabulary, since the benchmark ships none for v1), Fast Downward lama-first solves
the problem against our compiled domain, and that plan is valid for the official domain;
lama-first's plan for the official domain is valid for ours. Validity is checked three
ways: tgc's validator, unified-planning's PlanValidator on the official files read by UP's
own PDDL reader, and PlanValidator on the UP problem tgc builds from its IR.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from conftest import OFFICIAL_DOMAINS, OFFICIAL_PDDL, needs_official, solve_lama_first, up_validates
from tgc.backends.pddl import render_domain, render_problem
from tgc.backends.up import to_up
from tgc.errors import Source, read_source
from tgc.ir import Domain, Problem
from tgc.loading import load_domain, load_problem
from tgc.pddl.reader import parse_domain, parse_problem
from tgc.validate import parse_plan, validate_plan

# (benchmark folder, problem numbers): small official problems lama-first solves in seconds
CASES = [
    ("taskographyv2tiny1scrub_test", (90, 94)),
    ("taskographyv2tiny2scrub_test", (90, 94)),
    ("taskographyv3tiny10bagslots3scrub_test", (90, 93)),
    ("taskographyv3tiny10bagslots5scrub_test", (90, 91)),
    ("taskographyv3tiny10bagslots7scrub_test", (90, 91)),
    ("taskographyv4tiny5scrub_test", (96, 98)),
    ("taskographyv5tiny5bagslots5scrub_test", (96, 98)),
]
FLAT_CASES = [("taskographyv2tiny1scrub_test", (90, 92, 94))]  # v1 problems made from these
BUILTIN = {"2": "rearrangement", "3": "courier", "4": "lifted-rearrangement", "5": "lifted-courier"}


def restrict(problem: Problem, domain: Domain) -> Problem:
    """The problem in a smaller domain's vocabulary: objects of its types, facts of its predicates.
    (Fast Downward insists the problem names its domain, so it names `domain`.)"""
    types = {t.name for t in domain.types}
    objects = tuple(o for o in problem.objects if o.type in types)
    names = {o.name for o in objects}
    init = tuple(f for f in problem.init if domain.predicate(f.predicate) and all(a.name in names for a in f.args))
    return dataclasses.replace(problem, objects=objects, init=init, domain_name=domain.name)


def up_read(domain_file: Path, problem_file: Path):
    from unified_planning.io import PDDLReader

    return PDDLReader().parse_problem(str(domain_file), str(problem_file))


def check_both_ways(ours: Domain, official_domain_file: Path, official_problem_file: Path, tmp_path: Path):
    official = parse_domain(read_source(official_domain_file))
    problem = load_problem(official_problem_file, ours)
    (tmp_path / "domain.pddl").write_text(render_domain(ours))
    (tmp_path / "problem.pddl").write_text(render_problem(problem))

    our_plan = solve_lama_first(tmp_path / "domain.pddl", tmp_path / "problem.pddl", tmp_path / "ours")
    official_problem = parse_problem(read_source(official_problem_file), official)
    verdict = validate_plan(official, official_problem, parse_plan(Source("plan", our_plan)))
    assert verdict, verdict.message
    assert up_validates(up_read(official_domain_file, official_problem_file), our_plan)

    their_plan = solve_lama_first(official_domain_file, official_problem_file, tmp_path / "official")
    verdict = validate_plan(ours, problem, parse_plan(Source("plan", their_plan)))
    assert verdict, verdict.message
    assert up_validates(to_up(ours, problem), their_plan)


@needs_official
@pytest.mark.parametrize("folder,number", [(f, n) for f, ns in CASES for n in ns])
def test_official_problem_plans_agree(folder, number, tmp_path):
    ours = load_domain(BUILTIN[folder[len("taskographyv")]])
    domain_file = OFFICIAL_PDDL / (folder.removesuffix("_test") + ".pddl")
    check_both_ways(ours, domain_file, OFFICIAL_PDDL / folder / f"problem{number}.pddl", tmp_path)


@needs_official
@pytest.mark.parametrize("folder,number", [(f, n) for f, ns in FLAT_CASES for n in ns])
def test_flat_rearrangement_plans_agree(folder, number, tmp_path):
    ours = load_domain("flat-rearrangement")
    v1 = parse_domain(read_source(OFFICIAL_DOMAINS / "taskographyv1.pddl"))
    v2 = parse_domain(read_source(OFFICIAL_PDDL / (folder.removesuffix("_test") + ".pddl")))
    v2_problem = parse_problem(read_source(OFFICIAL_PDDL / folder / f"problem{number}.pddl"), v2)
    flat_problem = tmp_path / "flat-problem.pddl"
    flat_problem.write_text(render_problem(restrict(v2_problem, v1)))
    check_both_ways(ours, OFFICIAL_DOMAINS / "taskographyv1.pddl", flat_problem, tmp_path)


def test_validator_rejects_a_broken_plan():
    """The checks above could not pass with a validator that accepts everything."""
    domain = load_domain("rearrangement")
    text = """(define (problem p) (:domain rearrangement)
      (:objects robot - agent r1 r2 - room p1 p2 - place l1 l2 - location i - item c - receptacle)
      (:init (inroom robot r1) (inplace robot p1) (atlocation robot l1)
             (roomplace p1 r1) (placeinroom p1 r1) (placelocation l1 p1) (locationinplace l1 p1)
             (roomplace p2 r2) (placeinroom p2 r2) (placelocation l2 p2) (locationinplace l2 p2)
             (roomsconnected r1 r2) (itematlocation i l1) (receptacleatlocation c l2))
      (:goal (inreceptacle i c)))"""
    problem = parse_problem(Source("p.pddl", text), domain)
    good = [
        "(pickupitemnoreceptacle robot i l1)",
        "(gotoroom robot r1 r2 p1 p2 l1 l2)",
        "(putiteminreceptacle robot i c l2)",
    ]
    assert validate_plan(domain, problem, parse_plan(Source("plan", "\n".join(good))))
    assert up_validates(to_up(domain, problem), "\n".join(good))
    skipped = validate_plan(domain, problem, parse_plan(Source("plan", "\n".join(good[1:]))))
    assert not skipped and skipped.failed_step == 1 and "(holds ?a ?i)" in skipped.message
    assert not up_validates(to_up(domain, problem), "\n".join(good[1:]))
    short = validate_plan(domain, problem, parse_plan(Source("plan", "\n".join(good[:2]))))
    assert not short and "goal" in short.message


def _random_steps(domain: Domain, problem: Problem, rng) -> list[str]:
    """A few steps of type-correct random actions: most fail somewhere, some run to the end."""
    from tgc.ir import TypeHierarchy

    types = TypeHierarchy(domain)
    names = [*domain.constants, *problem.objects]
    steps = []
    for _ in range(rng.randrange(1, 6)):
        action = rng.choice(domain.actions)
        args = []
        for parameter in action.parameters:
            fitting = [o.name for o in names if types.is_subtype(o.type, parameter.type)]
            if not fitting:
                return steps
            args.append(rng.choice(fitting))
        steps.append(f"({action.name} {' '.join(args)})")
    return steps


def _ground_atoms(domain: Domain, problem: Problem) -> list[tuple[str, ...]]:
    from itertools import product

    from tgc.ir import TypeHierarchy

    types = TypeHierarchy(domain)
    names = [*domain.constants, *problem.objects]
    derived = {d.predicate.name for d in domain.derived}
    atoms = []
    for predicate in domain.predicates:
        if predicate.name in derived:
            continue
        columns = [[o.name for o in names if types.is_subtype(o.type, p.type)] for p in predicate.parameters]
        atoms += [(predicate.name, *args) for args in product(*columns)]
    return atoms


def _renamed(message: str) -> str:
    """A message with the variables that inlining names afresh (?q1_4, ?y_317) named alike."""
    import re

    return re.sub(r"\?(\w+?)_\d+\b", r"?\1", message)


def test_a_verdict_depends_on_the_initial_state_through_the_atoms_it_read():
    """validate_plan's `reads` (what tgc.Session reuses a verdict by): on generated domains of
    every construct (quantifiers, conditional effects, derived predicates, costs), an initial
    state changed in atoms the validation did not read gets the same verdict, to the message;
    changed in one it read, it sometimes does not (the reads are no more than needed)."""
    import random

    from differential import Generator
    from tgc.ir import Atom, Constant

    changed_by_a_read = 0
    for seed in range(40):
        rng = random.Random(seed)
        domain_text, problem_text = Generator(seed).case()
        domain = parse_domain(Source("domain.pddl", domain_text))
        problem = parse_problem(Source("problem.pddl", problem_text), domain)
        universe = _ground_atoms(domain, problem)
        for _ in range(3):
            steps = parse_plan(Source("plan", "\n".join(_random_steps(domain, problem, rng))))
            reads: set = set()
            verdict = validate_plan(domain, problem, steps, reads)
            for atom in rng.sample(universe, min(len(universe), 25)):
                fact = Atom(atom[0], tuple(map(Constant, atom[1:])))
                init = tuple(f for f in problem.init if f != fact) if fact in problem.init else (*problem.init, fact)
                again = validate_plan(domain, dataclasses.replace(problem, init=init), steps)
                if atom not in reads:
                    assert (again.valid, _renamed(again.message), again.cost) == (
                        verdict.valid,
                        _renamed(verdict.message),
                        verdict.cost,
                    )
                elif (again.valid, _renamed(again.message)) != (verdict.valid, _renamed(verdict.message)):
                    changed_by_a_read += 1
    assert changed_by_a_read > 20
