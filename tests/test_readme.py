"""The README's commands are what CI runs, and the examples it and the docs point to plan.
(tests/test_docs.py runs every example on the README and the docs pages.)"""

from __future__ import annotations

from conftest import ROOT, solve_lama_first, up_validates
from tgc.backends.pddl import render_domain, render_problem
from tgc.backends.up import to_up
from tgc.errors import Source
from tgc.loading import load_domain, load_problem
from tgc.validate import parse_plan, validate_plan

CARRY = ROOT / "examples" / "authoring" / "carry.yaml"


def test_readme_commands_are_what_ci_runs():
    ci = (ROOT / ".ci" / "run").read_text()
    readme = (ROOT / "README.md").read_text()
    commands = [line for line in ci.splitlines() if line.startswith("python3 -m venv")]
    assert commands and all(c in readme for c in commands)


def test_example_domain_plans(tmp_path):
    domain = load_domain(str(CARRY))
    problem = load_problem(ROOT / "examples" / "authoring" / "problem.pddl", domain)
    (tmp_path / "d.pddl").write_text(render_domain(domain))
    (tmp_path / "p.pddl").write_text(render_problem(problem))
    plan = solve_lama_first(tmp_path / "d.pddl", tmp_path / "p.pddl", tmp_path / "fd")
    steps = parse_plan(Source("plan", plan))
    assert validate_plan(domain, problem, steps)
    assert any(s.action == "recharge" for s in steps)
    # the UP problem (derived predicate inlined, universal conditional effect) agrees
    assert up_validates(to_up(domain, problem), plan)
    # without charging, the goal is not reached: the validator looks at the conditional effect
    assert not validate_plan(domain, problem, [s for s in steps if s.action != "recharge"])


def test_apartment_example_plans(tmp_path):
    domain = load_domain("rearrangement")
    problem = load_problem(ROOT / "examples" / "apartment" / "problem.pddl", domain)
    (tmp_path / "d.pddl").write_text(render_domain(domain))
    (tmp_path / "p.pddl").write_text(render_problem(problem))
    steps = parse_plan(Source("plan", solve_lama_first(tmp_path / "d.pddl", tmp_path / "p.pddl", tmp_path / "fd")))
    assert validate_plan(domain, problem, steps)
