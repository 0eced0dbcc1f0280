"""tgc's SAS+ translation (tgc.backends.sas), which Fast Downward's planners search instead of
the output of Fast Downward's own translator."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from test_golden import check_golden
from test_sat import BUILTIN, CARRY, SAMPLE

from conftest import OFFICIAL_PDDL, needs_official, run_tgc
from tgc.backends.pddl import write_pddl
from tgc.backends.planners import planner
from tgc.backends.sas import SOLVED, UNSOLVABLE, sas_task, translate
from tgc.errors import Source
from tgc.loading import load_domain, load_problem
from tgc.passes.ground import ground
from tgc.passes.scrub import scrub
from tgc.planning import plan
from tgc.validate import parse_plan, validate_plan

DISJUNCTIVE = """(define (domain switch)
  (:requirements :strips :disjunctive-preconditions)
  (:predicates (on ?x) (off ?x) (done))
  (:action flip :parameters (?x) :precondition (off ?x) :effect (and (on ?x) (not (off ?x))))
  (:action finish :parameters (?x ?y) :precondition (or (on ?x) (on ?y)) :effect (done)))
"""
DISJUNCTIVE_PROBLEM = """(define (problem p) (:domain switch) (:objects a b)
  (:init (off a) (off b)) (:goal (done)))
"""


def test_golden_sas_of_carry(tmp_path):
    """carry has a conditional effect (recharge) and negative conditions: their fluents are
    binary variables; the rover's position is one variable of three values."""
    result = run_tgc(
        "compile", CARRY / "carry.yaml", "--problem", CARRY / "problem.pddl", "--to", "sas", "--out", tmp_path
    )
    assert result.returncode == 0, result.stderr
    text = (tmp_path / "output.sas").read_text()
    check_golden("sas/carry.sas", text)
    assert "3\nAtom at(rover, base)\nAtom at(rover, hall)\nAtom at(rover, lab)\nend_variable" in text


def carry():
    domain = load_domain(str(CARRY / "carry.yaml"))
    return domain, load_problem(CARRY / "problem.pddl", domain)


def test_carry_through_tgcs_translation():
    """fd-lama-first plans carry on tgc's task, its conditional effect included, and the plan
    validates (seq-opt-lmcut does not take conditional effects, from either translator)."""
    domain, problem = carry()
    report = plan(domain, problem, "fd-lama-first", timeout=60)
    assert report.status == "solved" and report.length >= 12, report.message
    assert any(step.startswith("(recharge") for step in report.plan)


@needs_official
@pytest.mark.parametrize("relative", SAMPLE)
def test_searches_agree_with_fast_downwards_translation(relative, tmp_path):
    """On tgc's task Fast Downward's optimal search finds the length it finds on its own
    translator's (courier's are out of its reach: lama-first there), and the plans validate."""
    domain = load_domain(BUILTIN[Path(relative).parts[0][12]])
    problem = scrub(domain, load_problem(OFFICIAL_PDDL / relative, domain), "instances")
    engine = planner("fd-lama-first" if "bagslots" in relative else "fd-opt-lmcut")
    ours = engine.solve_ir(domain, problem, _folder(tmp_path / "ours"), 120, None)
    theirs = engine.solve(*write_pddl(domain, problem, _folder(tmp_path / "fd")), tmp_path / "fd", 120, None)
    assert ours.status == theirs.status == "solved", ours.message + theirs.message
    steps = parse_plan(Source("plan", ours.plan))
    if engine.optimal:
        assert len(steps) == len(parse_plan(Source("plan", theirs.plan)))
    assert validate_plan(domain, problem, steps)


def _folder(path: Path) -> Path:
    path.mkdir()
    return path


def switches(tmp_path: Path, domain_text: str, goal: str):
    (tmp_path / "domain.pddl").write_text(domain_text)
    (tmp_path / "problem.pddl").write_text(DISJUNCTIVE_PROBLEM.replace("(done)))", goal + "))"))
    domain = load_domain(str(tmp_path / "domain.pddl"))
    return domain, load_problem(tmp_path / "problem.pddl", domain)


@pytest.mark.parametrize("goal", ["(done)", "(and (on a) (off a))"])
def test_unreachable_goal_is_unsolvable(goal, tmp_path):
    """No action makes `done` (not even relaxed-reachable); `on a` and `off a` are values of one
    variable: tgc's task says so and the search reports unsolvable."""
    domain, problem = switches(tmp_path, DISJUNCTIVE.split("  (:action finish")[0] + ")", goal)
    assert (sas_task(ground(domain, problem)) == UNSOLVABLE) == (goal == "(done)")
    assert plan(domain, problem, "fd-lama-first", timeout=60).status == "unsolvable"


def test_a_goal_that_holds_from_the_start(tmp_path):
    """Nothing changes and the goal holds initially: an empty plan (the search needs a variable)."""
    domain, problem = switches(tmp_path, DISJUNCTIVE.split("  (:action finish")[0] + ")", "(off a)")
    problem = dataclasses.replace(problem, init=tuple(f for f in problem.init if f.args[0].name == "a"))
    domain = dataclasses.replace(domain, actions=())
    assert sas_task(ground(domain, problem)) == SOLVED
    report = plan(domain, problem, "fd-lama-first", timeout=60)
    assert report.status == "solved" and report.length == 0


def test_what_tgc_cannot_translate_goes_to_fast_downwards_translator(tmp_path):
    """A disjunction over fluents: tgc's grounder declines, Fast Downward's translator runs."""
    domain, problem = switches(tmp_path, DISJUNCTIVE, "(done)")
    assert translate(domain, problem) is None
    report = plan(domain, problem, "fd-lama-first", timeout=60)
    assert report.status == "solved" and report.length == 2
