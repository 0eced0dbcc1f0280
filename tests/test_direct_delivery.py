"""benchmarks/direct_delivery.py's exact search for the best direct plan (each item carried once
from its start to its goal) agrees with Fast Downward's A* with LM-cut where that proves the
optimum, on official rearrangement problems (a direct plan is optimal there)."""

from __future__ import annotations

import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

from conftest import OFFICIAL_PDDL, needs_official
from tgc.backends.sas import Operator
from tgc.bounds import counted_task
from tgc.loading import load_domain, load_problem
from tgc.passes.scrub import scrub
from tgc.planning import plan
from tgc.transport import moving_part

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from direct_delivery import direct_optimum  # noqa: E402


@needs_official
@pytest.mark.parametrize("suite", ["taskographyv2tiny2", "taskographyv2medium2"])
@pytest.mark.parametrize("number", [0, 1, 2])
def test_the_best_direct_plan_is_the_optimum_a_star_proves(suite, number):
    domain = load_domain(str(OFFICIAL_PDDL / f"{suite}.pddl"))
    problem = load_problem(OFFICIAL_PDDL / suite / f"problem{number}.pddl", domain)
    scrubbed = scrub(domain, problem, "paths")
    optimal = plan(domain, scrubbed, "fd-opt-lmcut", timeout=30)
    assert optimal.status == "solved"
    task, costs = counted_task(domain, scrubbed)
    assert sorted(moving_part(task.operators)) == sorted(
        {var for op in task.operators if op.name.startswith("goto") for _, var, _ in op.effects}
    )
    best, expanded = direct_optimum(task, costs, 100_000)
    assert (best, expanded > 0) == (optimal.cost, True)
    assert direct_optimum(task, costs, 1) == (None, 2)  # its states ran out: no answer, not a wrong one


def test_a_goal_on_the_position_adds_the_last_route():
    # a corridor 0 - 1 - 2: fetch the item at 2, put it down at 0, and (second case) end at 1
    walks = [Operator(f"walk {a} {b}", {0: a}, [([], 0, b)]) for a, b in [(0, 1), (1, 0), (1, 2), (2, 1)]]
    pick = Operator("pick", {0: 2, 1: 0}, [([], 1, 1)])
    put = Operator("put", {0: 0, 1: 1}, [([], 1, 2)])
    for goal, cost in [({(1, 2)}, 6), ({(1, 2), (0, 1)}, 7)]:
        task = SimpleNamespace(operators=[*walks, pick, put], state=[0, 0], goal=goal)
        assert direct_optimum(task, [1] * 6, 100)[0] == cost
