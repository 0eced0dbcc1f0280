"""Every planner is handed what it takes: on a small domain per feature of PDDL, the built-in
domains and the examples, each planner that runs here solves (plan valid on the full problem),
times out, or is refused with exit 2 before it starts — never an error or an invalid plan
(which the declarations in `Planner.takes` would have let through). And each of tgc's planners
as a unified-planning engine solves every one of UP's own examples its `supported_kind` claims."""

from __future__ import annotations

import pytest

from conftest import ROOT, assert_bad_input, tgc_in_process
from differential import covering, up_example_failures, up_examples_claimed
from tgc.backends.planners import PLANNERS
from tgc.errors import TgcError
from tgc.ir.features import features
from tgc.loading import load_domain, load_problem
from tgc.planning import plan

FEATURES = ROOT / "tests" / "data" / "features"
FEATURE_CASES = sorted(p.stem for p in FEATURES.glob("*.pddl") if not p.stem.endswith("-problem"))
EXAMPLES = {
    "carry": ("examples/authoring/carry.yaml", "examples/authoring/problem.pddl"),
    "apartment": ("rearrangement", "examples/apartment/problem.pddl"),
    "delivery": ("tests/data/delivery/domain.pddl", "tests/data/delivery/problem.pddl"),
    "roads": ("tests/data/costs/roads.yaml", "tests/data/costs/roads-yaml-problem.pddl"),
}
RUNNABLE = sorted(
    name for name, p in PLANNERS.items() if p.unavailable() is None and not p.needs_model and not p.chooses_objects
)
SLOW = {"enhsp", "aries", "tamer"}  # unified-planning engines: a second or more each to start
# on every UP example they claim in CI (the others on a few that hold every feature claimed;
# `python benchmarks/differential.py --up-examples` runs every engine on every example)
EVERY_EXAMPLE = {"fd-lama-first", "fd-opt-lmcut", "sat", "bfws", "pyperplan-gbfs-hff"}
OUTCOMES = ("solved", "timeout", "refused")


def _outcome(domain, problem, name: str, timeout: float) -> tuple[str, str]:
    try:
        report = plan(domain, problem, name, timeout=timeout)
    except TgcError as refused:
        return "refused", refused.message
    return report.status, report.message


def _problem(case: str):
    if case == "flat-rearrangement":  # the hand-written flat, bound to the flat domain
        from tgc.api import bind_scene, load_scene

        domain = load_domain(case)
        goal = "inreceptacle(item20_apple_smallitem, receptacle10_refrigerator)"
        return domain, bind_scene(domain, load_scene(ROOT / "examples" / "scenes" / "flat.yaml"), goal=goal)
    if case in EXAMPLES:
        domain_ref, problem_path = EXAMPLES[case]
        domain_ref = domain_ref if "/" not in domain_ref else str(ROOT / domain_ref)
        domain = load_domain(domain_ref)
        return domain, load_problem(ROOT / problem_path, domain)
    domain = load_domain(str(FEATURES / f"{case}.pddl"))
    return domain, load_problem(FEATURES / f"{case}-problem.pddl", domain)


# the built-in domains: rearrangement on the apartment, flat rearrangement on the flat; the others
# on official problems, where most of these planners time out, in tests/test_planners.py
@pytest.mark.parametrize("case", FEATURE_CASES + sorted(EXAMPLES) + ["flat-rearrangement"])
def test_every_planner_solves_or_refuses(case):
    domain, problem = _problem(case)
    outcomes = {}
    for name in RUNNABLE:
        if name not in SLOW:  # a second or more each to start: UP's own examples below test them
            outcomes[name] = _outcome(domain, problem, name, timeout=20)
    wrong = {name: o for name, o in outcomes.items() if o[0] not in OUTCOMES}
    assert not wrong, wrong
    refused = {name: why for name, (status, why) in outcomes.items() if status == "refused"}
    for name, why in refused.items():  # a refusal says what is not taken, or that the costs rule it out
        assert "does not take" in why or "cost" in why or "supported_kind" in why, (name, why)
    solved = [name for name, (status, _) in outcomes.items() if status == "solved"]
    assert "fd-lama-first" in solved and len(solved) >= len(outcomes) - len(refused) - 2, outcomes


def test_features_are_read_from_meaning_not_spelling():
    """`not busy(r)` over a derived `exists` is a universal condition; a disjunction over
    static facts is not a fluent disjunction."""
    carry = load_domain(str(ROOT / "examples" / "authoring" / "carry.yaml"))
    found = features(carry)
    assert ":universal-preconditions" in found and ":derived-predicates" in found
    assert "fluent-disjunctions" not in found
    disjunctive, problem = _problem("disjunctive")
    assert "fluent-disjunctions" in features(disjunctive, problem)
    assert "complex-goals" in features(*_problem("goal")) and "complex-goals" not in features(disjunctive, problem)


def test_a_planner_that_cannot_be_given_a_feature_is_refused_before_it_runs(tmp_path, monkeypatch):
    """A conditional effect of more cases than the STRIPS form allows: fd-opt-lmcut (no
    conditional effects) is refused with exit 2, naming the feature and planners that take it."""
    domain = tmp_path / "domain.pddl"
    effects = " ".join(f"(when (p{k}) (q{k}))" for k in range(10))  # 2^10 cases
    domain.write_text(
        "(define (domain wide) (:requirements :strips :conditional-effects)\n"
        f"  (:predicates {' '.join(f'(p{k}) (q{k})' for k in range(10))} (go))\n"
        f"  (:action a :parameters () :precondition (and) :effect (and (go) {effects})))\n"
    )
    problem = tmp_path / "problem.pddl"
    problem.write_text("(define (problem w) (:domain wide) (:init (p1)) (:goal (and (go) (q1))))\n")
    code, out, err = tgc_in_process("plan", domain, problem, "--planner", "fd-opt-lmcut")
    assert_bad_input(code, err, "does not take conditional effects", "plan with fd-lama-first")
    assert out == ""


def test_an_object_named_like_its_type_is_renamed_for_tarski_and_back(tmp_path):
    """bfws (tarski) and the UP engines read one namespace: `robot - robot` is renamed for them,
    and the plan names the problem's own object."""
    domain = tmp_path / "domain.pddl"
    domain.write_text(
        "(define (domain r) (:requirements :strips :typing) (:types robot room)\n"
        "  (:predicates (at ?r - robot ?x - room) (link ?x ?y - room))\n"
        "  (:action go :parameters (?r - robot ?x ?y - room) :precondition (and (at ?r ?x) (link ?x ?y))\n"
        "    :effect (and (at ?r ?y) (not (at ?r ?x)))))\n"
    )
    problem = tmp_path / "problem.pddl"
    problem.write_text(
        "(define (problem p) (:domain r) (:objects robot - robot a b - room)\n"
        "  (:init (at robot a) (link a b)) (:goal (at robot b)))\n"
    )
    loaded = load_domain(str(domain))
    for name in ("bfws", "enhsp"):
        if name not in RUNNABLE:
            continue
        report = plan(loaded, load_problem(problem, loaded), name, timeout=30)
        assert report.status == "solved" and report.plan == ["(go robot a b)"], (name, report.message)


def test_a_disjunctive_goal_reaches_planners_through_a_goal_action():
    domain, problem = _problem("goal")
    report = plan(domain, problem, "sat", timeout=20)
    assert report.status == "solved" and not any("tgc-reach-goal" in s for s in report.plan)
    assert "compiled them away" in report.message


UP_ENGINES = [f"tgc-{name}" for name in PLANNERS]


@pytest.mark.parametrize("engine", UP_ENGINES)
def test_up_engines_solve_what_they_claim(engine):
    """tgc's planners as UP engines, over the examples of unified-planning's test suite whose
    kind they claim: each solved with a plan UP's own validator accepts (tgc checks it so), or
    proved unsolvable where the example has no plan. Planners that cannot run here, or need a
    model of `tgc train`, claim nothing."""
    claimed = up_examples_claimed(engine)
    planner = PLANNERS[engine[len("tgc-") :]]
    if planner.unavailable() or planner.needs_model or planner.chooses_objects:
        assert not claimed
        return
    assert len(claimed) >= 15, sorted(claimed)
    if planner.name not in EVERY_EXAMPLE:  # examples enough to show each feature claimed solves
        claimed = covering(claimed)
    failed = up_example_failures(engine, claimed)
    assert not failed, failed


def test_actions_naming_an_object_make_it_a_constant():
    """UP's basic_with_object_constant: an action names an object of the problem, which tgc's
    domain declares under :constants."""
    from unified_planning.test.examples import get_example_problems

    from tgc.backends.pddl import render_domain
    from tgc.backends.up_engines import from_up

    domain, problem = from_up(get_example_problems()["basic_with_object_constant"].problem)
    assert domain.constants and "(:constants" in render_domain(domain)
    assert not {c.name for c in domain.constants} & {o.name for o in problem.objects}


def test_costs_as_unified_planning_reads_them(tmp_path):
    """UP's PDDL reader makes road lengths real-typed static fluents, undefined off the roads: tgc's
    engines claim and solve that kind, the optimal one at the optimum UP's fast-downward-opt finds."""
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import OneshotPlanner, get_environment

    from tgc.backends.up_engines import register

    register()
    get_environment().credits_stream = None
    data = ROOT / "tests" / "data" / "costs"
    up_problem = PDDLReader().parse_problem(str(data / "roads-domain.pddl"), str(data / "roads-problem.pddl"))
    assert get_environment().factory.engine("tgc-fd-opt-lmcut").supports(up_problem.kind)
    costs = {}
    for name in ("tgc-fd-opt-lmcut", "fast-downward-opt"):
        with OneshotPlanner(name=name) as solver:
            result = solver.solve(up_problem)
        assert result.status.name == "SOLVED_OPTIMALLY", result.log_messages
        costs[name] = len(result.plan.actions)
    assert costs["tgc-fd-opt-lmcut"] == costs["fast-downward-opt"]


def test_planners_table_matches_the_declarations():
    """docs/planners.md's table is generated from `Planner.accepts` (the same declarations
    `prepare` checks), so it cannot drift."""
    from tgc.backends.planners import planners_table

    text = (ROOT / "docs" / "planners.md").read_text()
    assert "<!-- planners table -->" in text
    table = planners_table()
    start = text.index("<!-- planners table -->") + len("<!-- planners table -->\n")
    end = text.index("<!-- end of planners table -->")
    regenerate = 'python -c "from tgc.backends.planners import planners_table; print(planners_table())"'
    assert text[start:end] == table, f"docs/planners.md's table is out of date: paste the output of {regenerate}"
    for name in PLANNERS:
        assert f"| `{name}` |" in table
