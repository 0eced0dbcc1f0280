"""No silent wrong answers on a user's own paths: a binding whose relations are the wrong way
round, a rule that binds nothing, a problem written for another domain, PDDL other tools must
read, a plan file only for a plan that validated, a grounder's refusal said in one line."""

from __future__ import annotations

import subprocess

import pytest

from conftest import ROOT, assert_bad_input, fast_downward_driver, tgc_in_process
from tgc.backends.pddl import render_domain, render_problem
from tgc.loading import load_domain, load_problem

WIPE = ROOT / "examples" / "wipe" / "wipe.yaml"
FLAT = ROOT / "examples" / "scenes" / "flat.yaml"


def _wipe_with(tmp_path, old: str, new: str):
    text = WIPE.read_text()
    assert old in text
    spec = tmp_path / "wipe.yaml"
    spec.write_text(text.replace(old, new))
    return spec


@pytest.mark.parametrize(
    "old, new, message",
    [
        ("door(p, x): door(p, x)", "door(p, x): door(x, p)", "argument 1 of scene relation 'door' must be a place"),
        ("near(t, p): within(t, p)", "near(t, p): within(p, t)", "must be the ancestor of a place"),
        ("inroom(p, x): parent(p, x)", "inroom(p, x): parent(x, p)", "must be the parent of a room (a floor)"),
        ("sink(s): classof(s, sink)", "sink(s): classof(s, s)", "must be a iclass or rclass"),
        ('where: "exists(x: room): door(start, x)"', 'where: "exists(x: room): door(x, start)"', "must be a place"),
    ],
)
def test_relations_the_wrong_way_round_are_errors_at_load(tmp_path, old, new, message):
    """`door(p, x): door(x, p)` would bind nothing: an error at its position, with the relation's
    signature, instead of exit 0 and problems without a fact of it."""
    spec = _wipe_with(tmp_path, old, new)
    code, _, err = tgc_in_process("compile", spec, "--out", tmp_path / "out")
    assert_bad_input(code, err, message, "would bind nothing", "wrong order")
    assert f"{spec}:" in err


def test_a_rule_that_binds_nothing_on_a_scene_is_a_warning_or_under_strict_an_error(tmp_path):
    spec = _wipe_with(tmp_path, "table(t): classof(t, dining_table)", "table(t): classof(t, toilet)")
    args = ("compile", spec, "--scene", FLAT, "--goal", "clean(receptacle13_bed)", "--out", tmp_path / "out")
    code, _, err = tgc_in_process(*args)
    assert code == 0 and "warning: the rule for 'table' gives no fact on scene 'small_flat'" in err, err
    code, _, err = tgc_in_process(*args, "--strict")
    assert_bad_input(code, err, "the rule for 'table' gives no fact", "--strict")
    fine, _, err = tgc_in_process(
        "compile", WIPE, "--scene", FLAT, "--goal", "clean(receptacle13_bed)", "--out", tmp_path / "o2"
    )
    assert fine == 0 and "warning" not in err  # a rule whose relation the scene lacks altogether says nothing


def test_a_problem_for_another_domain_warns_at_its_position(tmp_path):
    domain = ROOT / "tests" / "data" / "features" / "negative.pddl"
    problem = tmp_path / "problem.pddl"
    problem.write_text(
        (ROOT / "tests" / "data" / "features" / "negative-problem.pddl")
        .read_text()
        .replace("(:domain negative)", "(:domain other)")
    )
    code, out, err = tgc_in_process("plan", domain, problem)
    assert code == 0 and f"{problem}:1:" in err and "the problem is for domain 'other', not 'negative'" in err
    code, _, err = tgc_in_process("plan", domain, problem, "--strict")
    assert_bad_input(code, err, "not 'negative'", "--strict")
    official = tgc_in_process("plan", "rearrangement", ROOT / "examples" / "apartment" / "problem.pddl")
    assert official[0] == 0 and "warning" not in official[2]


def _fast_downward_reads(domain_text: str, problem_text: str, tmp_path) -> subprocess.CompletedProcess:
    (tmp_path / "d.pddl").write_text(domain_text)
    (tmp_path / "p.pddl").write_text(problem_text)
    return subprocess.run(
        ["python", str(fast_downward_driver()), "--translate", "d.pddl", "p.pddl"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_pddl_fast_downward_reads_a_lone_cost_and_a_type_named_number(tmp_path):
    """An action whose only effect is its cost is written under (and ...), which Fast Downward's
    translator requires, and a type named `number` (PDDL 2.1's own) as `number_`."""
    domain_file = tmp_path / "spec.pddl"
    domain_file.write_text(
        "(define (domain lone) (:requirements :strips :typing :action-costs) (:types number)\n"
        "  (:predicates (at ?n - number) (wait)) (:functions (total-cost) - number)\n"
        "  (:action tick :parameters () :precondition (and) :effect (increase (total-cost) 1))\n"
        "  (:action go :parameters (?a ?b - number) :precondition (at ?a)\n"
        "    :effect (and (at ?b) (not (at ?a)) (increase (total-cost) 2))))\n"
    )
    problem_file = tmp_path / "problem.pddl"
    problem_file.write_text(
        "(define (problem p) (:domain lone) (:objects n1 n2 - number) (:init (at n1) (= (total-cost) 0))\n"
        "  (:goal (at n2)) (:metric minimize (total-cost)))\n"
    )
    domain = load_domain(str(domain_file))
    problem = load_problem(problem_file, domain)
    text = render_domain(domain)
    assert "number_ - object" in text and ":effect (and\n      (increase (total-cost) 1))" in text
    translated = _fast_downward_reads(text, render_problem(problem), tmp_path)
    assert translated.returncode == 0, translated.stdout[-2000:] + translated.stderr[-2000:]
    for planner in ("fd-lama-first", "fd-opt-lmcut", "symk", "ff"):
        code, out, err = tgc_in_process("plan", domain_file, problem_file, "--planner", planner)
        assert code == 0 and "cost 2" in out, (planner, out, err)


def test_no_plan_file_for_a_plan_that_did_not_validate(tmp_path, monkeypatch):
    """A plan tgc's validator rejects is reported invalid, and --out writes nothing."""
    import tgc.attempt
    from tgc.validate import Validation

    monkeypatch.setattr(tgc.attempt, "validate_plan", lambda *_: Validation(False, "step 1: a test says no", 0))
    out = tmp_path / "plan.txt"
    code, stdout, _ = tgc_in_process(
        "plan",
        "rearrangement",
        ROOT / "examples" / "apartment" / "problem.pddl",
        "--planner",
        "fd-lama-first",
        "--out",
        out,
    )
    assert code == 1 and "status: invalid" in stdout and not out.exists()


def test_a_grounder_that_declines_says_why_in_one_line(tmp_path, monkeypatch):
    """What `prepare` cannot foresee and the child's grounder refuses: the run's message is
    tgc's located error, not a traceback."""
    from tgc.backends.planners import PLANNERS
    from tgc.planning import plan

    monkeypatch.setattr(type(PLANNERS["sat"]), "takes", PLANNERS["fd-lama-first"].takes)  # takes all, wrongly
    domain = load_domain(str(ROOT / "tests" / "data" / "features" / "disjunctive.pddl"))
    problem = load_problem(ROOT / "tests" / "data" / "features" / "disjunctive-problem.pddl", domain)
    report = plan(domain, problem, "sat", timeout=30)
    assert report.status == "error" and "Traceback" not in report.message
    assert report.message.startswith("error: the grounder needs preconditions")
