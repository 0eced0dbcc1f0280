"""Action costs (PDDL :action-costs, the YAML DSL's `cost:`) through the pipeline: reading,
writing, grounding, SAS+, planning, validation and reports; and the numeric PDDL tgc refuses."""

from __future__ import annotations

import json

import pytest

from conftest import ROOT, run_tgc
from tgc import ir
from tgc.backends.pddl import render_domain, render_problem
from tgc.backends.sas import sas_task
from tgc.errors import Source, TgcError, read_source
from tgc.passes.ground import ground
from tgc.passes.scrub import restrict
from tgc.pddl.reader import parse_domain, parse_problem
from tgc.validate import Step, validate_plan

COSTS = ROOT / "tests" / "data" / "costs"
DOMAIN, PROBLEM = COSTS / "roads-domain.pddl", COSTS / "roads-problem.pddl"


def roads():
    domain = parse_domain(read_source(DOMAIN))
    return domain, parse_problem(read_source(PROBLEM), domain)


def test_costs_are_read_and_written_back():
    domain, problem = roads()
    assert [a.cost for a in domain.actions] == [ir.FunctionTerm("len", (ir.Variable("a"), ir.Variable("b"))), 10]
    assert problem.metric and len(problem.function_values) == 3
    text = render_domain(domain)
    assert ":action-costs" in text and "(increase (total-cost) (len ?a ?b))" in text
    again = parse_domain(Source("d.pddl", text))
    assert again == domain
    assert parse_problem(Source("p.pddl", render_problem(problem)), again) == problem


def test_grounding_and_sas_carry_the_costs():
    domain, problem = roads()
    grounded = ground(domain, problem)
    costs = {(a.name, a.args): a.cost for a in grounded.actions}
    assert costs[("drive", ("a", "b"))] == 1 and costs[("drive", ("c", "d"))] == 3
    assert costs[("fly", ("a", "d"))] == 10
    task = sas_task(grounded)
    assert "begin_metric\n1\nend_metric" in task
    unit = sas_task(ground(domain, ir.Problem(problem.name, domain.name, problem.objects, problem.init, problem.goal)))
    assert "begin_metric\n0\nend_metric" in unit


def test_an_action_whose_cost_has_no_value_is_not_applicable():
    domain, problem = roads()
    without = restrict(problem, {"a", "b", "c", "d"})
    partial = ir.Problem(
        without.name,
        without.domain_name,
        without.objects,
        without.init,
        without.goal,
        metric=True,
        function_values=without.function_values[:2],
    )
    grounded = ground(domain, partial)
    assert ("drive", ("c", "d")) not in {(a.name, a.args) for a in grounded.actions}
    verdict = validate_plan(
        domain, partial, [Step("drive", ("a", "b")), Step("drive", ("b", "c")), Step("drive", ("c", "d"))]
    )
    assert not verdict and "(len c d) has no value" in verdict.message


def test_scrub_keeps_the_values_of_kept_objects():
    _, problem = roads()
    kept = restrict(problem, {"a", "b"})
    assert [tuple(a.name for a in t.args) for t, _ in kept.function_values] == [("a", "b")]


def test_validation_reports_cost():
    domain, problem = roads()
    three = validate_plan(
        domain, problem, [Step("drive", ("a", "b")), Step("drive", ("b", "c")), Step("drive", ("c", "d"))]
    )
    assert three and three.cost == 6
    assert validate_plan(domain, problem, [Step("fly", ("a", "d"))]).cost == 10


@pytest.mark.parametrize("planner", ["fd-opt-lmcut", "symk"])
def test_cost_optimal_planners_find_the_cheaper_longer_plan(planner):
    result = run_tgc("plan", DOMAIN, PROBLEM, "--planner", planner, "--json")
    report = json.loads(result.stdout)
    assert report["status"] == "solved" and report["cost"] == 6 and report["length"] == 3


def test_length_optimal_planners_refuse_and_others_say_they_ignore_costs():
    refused = run_tgc("plan", DOMAIN, PROBLEM, "--planner", "sat")
    assert refused.returncode == 2 and "minimises plan length, not action cost" in refused.stderr
    ignored = run_tgc("plan", DOMAIN, PROBLEM, "--planner", "sat-exists-step", "--json")
    report = json.loads(ignored.stdout)
    assert report["status"] == "solved" and report["cost"] == 10 and "unit costs" in report["message"]


def test_yaml_costs(tmp_path):
    spec = COSTS / "roads.yaml"
    problem = COSTS / "roads-yaml-problem.pddl"
    out = tmp_path / "out"
    assert run_tgc("compile", spec, "--problem", problem, "--out", out).returncode == 0
    text = (out / "domain.pddl").read_text()
    assert "(increase (total-cost) 1)" in text and "(increase (total-cost) 10)" in text
    assert "(:metric minimize (total-cost))" in (out / "problem.pddl").read_text()
    cheap = json.loads(
        run_tgc("plan", spec, problem, "--planner", "fd-opt-lmcut", "--param", "flight=2", "--json").stdout
    )
    assert cheap["cost"] == 2 and cheap["length"] == 1  # a cheap flight beats three hops
    (tmp_path / "bad.yaml").write_text(spec.read_text().replace("cost: 1", "cost: -1"))
    bad = run_tgc("compile", tmp_path / "bad.yaml", "--out", tmp_path / "b")
    assert bad.returncode == 2 and "cost is a whole number" in bad.stderr


NUMERIC = [
    ("(:requirements :strips :numeric-fluents)", "requirement :numeric-fluents (numeric fluents) is not supported"),
    ("(:requirements :durative-actions)", "requirement :durative-actions (durative actions)"),
    ("(:durative-action fly :parameters ())", "durative actions (:durative-actions) are not supported"),
    ("(:action burn :parameters () :effect (decrease (fuel) 1))", "numeric effect (decrease ...)"),
    ("(:action burn :parameters () :precondition (> (fuel) 1) :effect (p))", "numeric condition (> ...)"),
    ("(:action burn :parameters () :effect (increase (fuel) 1))", "(fuel ...) is increased"),
    ("(:action burn :parameters () :effect (and (p) (increase (total-cost) 2.5)))", "not a whole number"),
    (
        "(:action burn :parameters () :effect (when (p) (increase (total-cost) 1)))",
        "total-cost is increased inside a conditional",
    ),
]


@pytest.mark.parametrize("part,message", NUMERIC, ids=[m for _, m in NUMERIC])
def test_unsupported_numeric_pddl_is_refused_by_name(part, message):
    text = (
        f"(define (domain d) {part} (:predicates (p)))"
        if part.startswith("(:req")
        else (f"(define (domain d) (:predicates (p)) (:functions (fuel) - number) {part})")
    )
    with pytest.raises(TgcError, match=message.replace("(", r"\(").replace(")", r"\)").replace(".", r"\.")):
        parse_domain(Source("d.pddl", text))
