"""tgc's planners reached by name through unified-planning's factory."""

from __future__ import annotations

import dataclasses

from conftest import OFFICIAL_PDDL, needs_official
from tgc.backends.up import to_up
from tgc.loading import load_domain, load_problem

PROBLEM = OFFICIAL_PDDL / "taskographyv3tiny10bagslots3scrub_test" / "problem90.pddl"


@needs_official
def test_from_up_gives_back_the_ir():
    from tgc.backends.up_engines import from_up

    domain = load_domain("courier", {"bag_slots": "3"})
    problem = load_problem(PROBLEM, domain)
    back_domain, back_problem = from_up(to_up(domain, problem))
    assert dataclasses.replace(back_domain, name=domain.name) == domain
    assert set(back_problem.init) == set(problem.init) and set(back_problem.objects) == set(problem.objects)
    assert back_problem.goal == problem.goal


@needs_official
def test_oneshot_planner_by_name():
    from unified_planning.shortcuts import OneshotPlanner, PlanValidator, get_environment

    from tgc.backends.up_engines import register

    get_environment().credits_stream = None
    names = register()
    assert "tgc-fd-lama-first" in names and "tgc-symk" in names
    domain = load_domain("rearrangement")
    small = OFFICIAL_PDDL / "taskographyv2tiny1scrub_test" / "problem90.pddl"
    up_problem = to_up(domain, load_problem(small, domain))
    lengths = {}
    for name in ("tgc-fd-lama-first", "tgc-symk"):
        with OneshotPlanner(name=name) as planner:
            result = planner.solve(up_problem, timeout=120)
        assert result.status.name == "SOLVED_SATISFICING", name
        with PlanValidator(problem_kind=up_problem.kind) as validator:
            assert validator.validate(up_problem, result.plan).status.name == "VALID"
        lengths[name] = len(result.plan.actions)
    assert lengths["tgc-symk"] <= lengths["tgc-fd-lama-first"]
    full = to_up(domain, load_problem(OFFICIAL_PDDL / "taskographyv2tiny1_test" / "problem90.pddl", domain))
    with OneshotPlanner(name="tgc-fd-lama-first") as planner:  # grounding alone takes a second
        assert planner.solve(full, timeout=0.2).status.name == "TIMEOUT"
