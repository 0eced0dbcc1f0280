"""PDDL as Fast Downward reads it, on small domains of the project's own with the IPC's
constructs (examples/pddl, tests/data/features): `(either ...)` types, a predicate
declaration that repeats a parameter name, several `:derived` rules for one predicate,
recursive derived predicates, names that begin with a word of PDDL. Each is read, planned and
validated, and Fast Downward's own translator and search agree (a plan, the same optimum)."""

from __future__ import annotations

import pytest

from conftest import ROOT, assert_bad_input, pddl_grammar_words, solve_lama_first, tgc_in_process
from tgc.backends.pddl import render_domain, render_problem
from tgc.errors import Source
from tgc.loading import load_domain, load_problem
from tgc.planning import plan
from tgc.validate import parse_plan, validate_plan

GENERAL = ROOT / "examples" / "pddl"
FEATURES = ROOT / "tests" / "data" / "features"
CASES = {
    "either": GENERAL / "either",
    "telegraph": GENERAL / "telegraph",
    "keywords": GENERAL / "keywords",
    "recursive": FEATURES / "recursive",
}


def _files(case: str):
    stem = CASES[case]
    return stem.with_suffix(".pddl"), stem.parent / f"{stem.name}-problem.pddl"


@pytest.mark.parametrize("case", sorted(CASES))
def test_read_planned_validated_and_as_fast_downward_says(case, tmp_path):
    domain_file, problem_file = _files(case)
    domain = load_domain(str(domain_file))
    problem = load_problem(problem_file, domain)
    ours = plan(domain, problem, "fd-opt-lmcut" if case != "recursive" else "fd-lama-first", timeout=60)
    assert ours.status == "solved", ours.message
    written = tmp_path / "written"
    written.mkdir()
    (written / "domain.pddl").write_text(render_domain(domain))
    (written / "problem.pddl").write_text(render_problem(problem))
    # Fast Downward on tgc's output; on the original too, but for (either ...) parameters, which
    # this build's translator refuses ("Type value is expected to be a single word")
    sources = [(written / "domain.pddl", written / "problem.pddl")] + ([] if case == "either" else [_files(case)])
    for number, (d, p) in enumerate(sources):
        theirs = parse_plan(Source("fd", solve_lama_first(d, p, tmp_path / f"fd{number}")))
        assert validate_plan(domain, problem, theirs), "tgc's validator rejects Fast Downward's plan"
        if case != "recursive":
            assert ours.length <= len(theirs)  # optimal against satisficing


def test_either_types_compile_to_a_static_derived_predicate():
    domain = load_domain(str(_files("either")[0]))
    drop = domain.action("drop")
    assert next(p for p in drop.parameters if p.name == "x").type == "object"
    assert {d.predicate.name for d in domain.derived} == {"either-area-crate", "either-crate-store"}
    assert "either-crate-store" in str(drop.precondition)


def test_a_repeated_parameter_name_is_a_warning(tmp_path):
    domain, problem = _files("either")
    code, out, err = tgc_in_process("plan", domain, problem)
    assert code == 0 and "warning: predicate 'in' repeats parameter ?c" in err and "read as ?c-2" in err
    code, _, err = tgc_in_process("plan", domain, problem, "--strict")
    assert_bad_input(code, err, "repeats parameter ?c")


def test_several_rules_for_one_derived_predicate_are_one_disjunction():
    domain = load_domain(str(_files("telegraph")[0]))
    (heard,) = domain.derived
    assert heard.predicate.name == "heard" and type(heard.body).__name__ == "Or" and len(heard.body.operands) == 2


def test_recursive_derived_predicates_plan_validate_and_refuse_where_they_cannot(tmp_path):
    domain_file, problem_file = _files("recursive")
    domain = load_domain(str(domain_file))
    problem = load_problem(problem_file, domain)
    assert not validate_plan(domain, problem, parse_plan(Source("p", "(close n1 n2)")))  # n4 not yet powered
    assert validate_plan(domain, problem, parse_plan(Source("p", "(close n1 n2)\n(close n3 n4)")))
    code, _, err = tgc_in_process("plan", domain_file, problem_file, "--planner", "sat")
    assert_bad_input(code, err, "derived predicate 'powered' is recursive", "plan with fd-lama-first")


def test_a_derived_predicate_through_its_own_negation_is_refused(tmp_path):
    domain = tmp_path / "domain.pddl"
    domain.write_text(
        "(define (domain neg) (:requirements :strips :derived-predicates :negative-preconditions)\n"
        "  (:predicates (p) (q) (g))\n  (:derived (p) (not (q)))\n  (:derived (q) (not (p)))\n"
        "  (:action a :parameters () :precondition (p) :effect (g)))\n"
    )
    problem = tmp_path / "problem.pddl"
    problem.write_text("(define (problem n) (:domain neg) (:init) (:goal (g)))\n")
    empty = tmp_path / "plan.txt"
    empty.write_text("")
    code, _, err = tgc_in_process("validate", domain, problem, empty)
    assert_bad_input(code, err, "depends on its own negation")


KEYWORDS = pddl_grammar_words()


@pytest.mark.parametrize("word", KEYWORDS)
def test_a_name_may_begin_with_any_word_of_pddl(word, tmp_path):
    assert len(KEYWORDS) > 15 and "scale-down" in KEYWORDS
    name = f"{word}ed"
    domain = tmp_path / "domain.pddl"
    domain.write_text(
        f"(define (domain k) (:requirements :strips) (:predicates ({name}) (g))\n"
        f"  (:action {name}-act :parameters () :precondition ({name}) :effect (g)))\n"
    )
    problem = tmp_path / "problem.pddl"
    problem.write_text(f"(define (problem p) (:domain k) (:init ({name})) (:goal (g)))\n")
    code, out, err = tgc_in_process("plan", domain, problem, "--planner", "fd-lama-first")
    assert code == 0 and f"({name}-act)" in out, err


def test_strips_output_drops_costs_with_a_warning(tmp_path):
    costs = ROOT / "tests" / "data" / "costs"
    args = ("compile", costs / "roads-domain.pddl", "--problem", costs / "roads-problem.pddl", "--strips")
    code, _, err = tgc_in_process(*args, "--out", tmp_path / "o")
    assert code == 0 and "--strips drops the action costs" in err
    assert ":functions" not in (tmp_path / "o" / "domain.pddl").read_text()
    assert "total-cost" not in (tmp_path / "o" / "problem.pddl").read_text()
