"""Plan improvement (tgc.improve) and `tgc plan --budget`: shorter or cheaper plans of the same
task, never worse, always valid on the full problem."""

from __future__ import annotations

import json
import time

from conftest import ROOT, run_tgc
from tgc import ir
from tgc.errors import read_source
from tgc.improve import improve
from tgc.loading import load_domain, load_problem
from tgc.passes.ground import ground
from tgc.pddl.reader import parse_domain, parse_problem
from tgc.validate import Step, validate_plan

COSTS = ROOT / "tests" / "data" / "costs"
CARRY = ROOT / "examples" / "authoring"


def roads(metric: bool):
    domain = parse_domain(read_source(COSTS / "roads-domain.pddl"))
    problem = parse_problem(read_source(COSTS / "roads-problem.pddl"), domain)
    if not metric:
        problem = ir.Problem(problem.name, domain.name, problem.objects, problem.init, problem.goal)
    return domain, problem


def test_a_detour_is_cut():
    domain, problem = roads(metric=False)
    detour = [
        ("drive", ("a", "b")),
        ("drive", ("b", "c")),
        ("fly", ("c", "b")),
        ("drive", ("b", "c")),
        ("drive", ("c", "d")),
    ]
    assert validate_plan(domain, problem, [Step(*s) for s in detour])
    better = improve(ground(domain, problem), detour, time.perf_counter() + 10)
    assert better == [("fly", ("a", "d"))]  # unit costs: one flight


def test_costs_are_what_is_minimised():
    domain, problem = roads(metric=True)
    better = improve(ground(domain, problem), [("fly", ("a", "d"))], time.perf_counter() + 10)
    assert better == [("drive", ("a", "b")), ("drive", ("b", "c")), ("drive", ("c", "d"))]  # cost 6, not 10
    assert validate_plan(domain, problem, [Step(*s) for s in better]).cost == 6


def test_a_non_plan_is_left_alone():
    domain, problem = roads(metric=False)
    assert improve(ground(domain, problem), [("drive", ("b", "c"))], time.perf_counter() + 10) is None


def test_conditional_effects_and_derived_predicates():
    domain = load_domain(str(CARRY / "carry.yaml"))
    problem = load_problem(CARRY / "problem.pddl", domain)
    plan = run_tgc(
        "plan", CARRY / "carry.yaml", CARRY / "problem.pddl", "--planner", "mcts", "--json", "--timeout", "60"
    )
    steps = [
        tuple([s.strip("()").split()[0], tuple(s.strip("()").split()[1:])]) for s in json.loads(plan.stdout)["plan"]
    ]
    better = improve(ground(domain, problem), steps, time.perf_counter() + 10)
    assert len(better) <= len(steps) and validate_plan(domain, problem, [Step(*s) for s in better])


def test_budget_plans_with_the_portfolio_and_improves():
    result = run_tgc("plan", CARRY / "carry.yaml", CARRY / "problem.pddl", "--budget", "5", "--json")
    report = json.loads(result.stdout)
    assert result.returncode == 0 and report["status"] == "solved" and report["planner"] == "portfolio"
    assert report["first_length"] >= report["length"] == 12  # carry's optimum
    assert report["wall_seconds"] <= 5
    chosen = run_tgc(
        "plan", CARRY / "carry.yaml", CARRY / "problem.pddl", "--budget", "5", "--planner", "mcts", "--json"
    )
    assert json.loads(chosen.stdout)["planner"] == "mcts"


def test_bench_rows_of_a_budget_are_their_own(monkeypatch):
    from tgc import bench

    job = bench.Job("s", "p1", "p1.pddl", "carry", {}, "portfolio", True, 1.5, None, budget=1.5)
    assert job.label == "portfolio@1.5s" and job.key == ("s", "p1", "portfolio@1.5s", 1)
    seen = {}

    def fake(command, cwd, timeout, memory_mb):
        seen["command"] = command
        raise RuntimeError("stop")

    monkeypatch.setattr(bench, "run_limited", fake)
    try:
        bench.run_job(job)
    except RuntimeError:
        pass
    command = seen["command"]
    assert command[command.index("--budget") + 1] == "1.5" and "--timeout" not in command


def test_no_plan_within_the_budget_is_still_a_plan():
    result = run_tgc("plan", CARRY / "carry.yaml", CARRY / "problem.pddl", "--budget", "0.01", "--json")
    report = json.loads(result.stdout)
    assert result.returncode == 0 and report["status"] == "solved"
    assert "no plan within the budget; then fd-lama-first, to the time limit" in report["message"]
