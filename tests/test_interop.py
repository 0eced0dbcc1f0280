"""tgc with unified-planning and other PDDL tools: its planners as UP engines (names, kinds,
guarantees, anytime plans), UP's engines as tgc planners (`up:NAME`), STRIPS output that
pyperplan's own command line reads, and pyperplan's search on tgc's grounding."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import OFFICIAL_PDDL, ROOT, needs_official, run_tgc
from tgc.backends.planners import PLANNERS
from tgc.backends.up import to_up
from tgc.backends.up_engines import from_up, legal_name, register

up = pytest.importorskip("unified_planning.shortcuts")
from unified_planning.engines import OptimalityGuarantee  # noqa: E402
from unified_planning.exceptions import UPUnsupportedProblemTypeError  # noqa: E402
from unified_planning.model.metrics import MinimizeActionCosts  # noqa: E402

COSTS = ROOT / "tests" / "data" / "costs"


@pytest.fixture(autouse=True, scope="module")
def registered():
    up.get_environment().credits_stream = None
    register()


def _solve(name: str, problem, **options):
    with up.OneshotPlanner(name=name) as planner:
        return planner.solve(problem, **options)


def _valid(problem, plan) -> bool:
    with up.PlanValidator(name="sequential_plan_validator") as validator:
        return validator.validate(problem, plan).status.name == "VALID"


def _clashing_names():
    """Two fluents and two actions that differ only in case, an object name with a space and a
    digit first, and a fluent named like a PDDL keyword."""
    thing = up.UserType("Thing")
    upper, lower, keyword = (up.Fluent(n, up.BoolType(), x=thing) for n in ("At", "at", "and"))
    problem = up.Problem("Case Test")
    for fluent in (upper, lower, keyword):
        problem.add_fluent(fluent, default_initial_value=False)
    for name, fluent in (("go", lower), ("Go", upper)):
        action = up.InstantaneousAction(name, x=thing)
        action.add_effect(fluent(action.parameter("x")), True)
        problem.add_action(action)
    mark = up.InstantaneousAction("mark", x=thing)
    mark.add_precondition(upper(mark.parameter("x")))
    mark.add_effect(keyword(mark.parameter("x")), True)
    problem.add_action(mark)
    first = up.Object("1st thing", thing)
    problem.add_object(first)
    problem.add_goal(keyword(first))
    return problem


def test_names_are_legal_distinct_and_mapped_back():
    problem = _clashing_names()
    domain, tgc_problem = from_up(problem)
    names = [p.name for p in domain.predicates] + [a.name for a in domain.actions]
    assert len(set(names)) == len(names) and all(n == legal_name(n) for n in names)
    assert legal_name("1st thing") == "x1st_thing" and legal_name("and") == "and_"
    for planner in ("tgc-fd-lama-first", "tgc-sat", "tgc-pyperplan-gbfs-hff"):
        result = _solve(planner, problem)
        assert result.status.name == "SOLVED_SATISFICING", (planner, result.log_messages)
        assert [a.action.name for a in result.plan.actions] == ["Go", "mark"]
        assert _valid(problem, result.plan)
        assert result.log_messages, "the planner's report is in the log"


def test_an_empty_goal_is_the_empty_plan():
    thing = up.UserType("Thing")
    fluent = up.Fluent("p", up.BoolType(), x=thing)
    problem = up.Problem("empty")
    problem.add_fluent(fluent, default_initial_value=False)
    problem.add_object(up.Object("a", thing))
    for planner in ("tgc-fd-lama-first", "tgc-bfws", "tgc-sat"):
        if PLANNERS[planner[len("tgc-") :]].unavailable() is not None:
            continue  # bfws without Debian's gringo: its own tests skip
        result = _solve(planner, problem)
        assert result.status.name == "SOLVED_SATISFICING" and result.plan.actions == []


def test_fluents_defaulting_to_true_get_their_initial_values():
    thing = up.UserType("Thing")
    free, taken = up.Fluent("free", up.BoolType(), x=thing), up.Fluent("taken", up.BoolType(), x=thing)
    problem = up.Problem("defaults")
    problem.add_fluent(free, default_initial_value=True)
    problem.add_fluent(taken, default_initial_value=False)
    take = up.InstantaneousAction("take", x=thing)
    x = take.parameter("x")
    take.add_precondition(free(x))
    take.add_effect(taken(x), True)
    take.add_effect(free(x), False)
    problem.add_action(take)
    a, b = up.Object("a", thing), up.Object("b", thing)
    problem.add_objects([a, b])
    problem.set_initial_value(free(b), False)
    problem.add_goal(taken(a))
    _, tgc_problem = from_up(problem)
    assert [str(f.args[0].name) for f in tgc_problem.init if f.predicate == "free"] == ["a"]
    result = _solve("tgc-fd-lama-first", problem)
    assert result.status.name == "SOLVED_SATISFICING" and _valid(problem, result.plan)
    problem.add_goal(taken(b))  # b is not free: no plan
    assert _solve("tgc-fd-lama-first", problem).status.name == "UNSOLVABLE_PROVEN"


def _roads():
    """Three hops of cost 1, 2 and 3 (a static fluent) or one flight of cost 10."""
    place = up.UserType("Place")
    at, road = up.Fluent("at", up.BoolType(), p=place), up.Fluent("road", up.BoolType(), a=place, b=place)
    length = up.Fluent("length", up.IntType(), a=place, b=place)
    hop = up.InstantaneousAction("hop", a=place, b=place)
    a, b = hop.parameters
    hop.add_precondition(at(a))
    hop.add_precondition(road(a, b))
    hop.add_effect(at(a), False)
    hop.add_effect(at(b), True)
    fly = up.InstantaneousAction("fly", a=place, b=place)
    c, d = fly.parameters
    fly.add_precondition(at(c))
    fly.add_effect(at(c), False)
    fly.add_effect(at(d), True)
    problem = up.Problem("roads")
    problem.add_fluent(at, default_initial_value=False)
    problem.add_fluent(road, default_initial_value=False)
    problem.add_fluent(length, default_initial_value=100)
    problem.add_actions([hop, fly])
    places = [up.Object(n, place) for n in "ABCD"]
    problem.add_objects(places)
    problem.set_initial_value(at(places[0]), True)
    for i in range(3):
        problem.set_initial_value(road(places[i], places[i + 1]), True)
        problem.set_initial_value(length(places[i], places[i + 1]), i + 1)
    problem.add_goal(at(places[3]))
    problem.add_quality_metric(MinimizeActionCosts({hop: length(a, b), fly: up.Int(10)}))
    return problem


def test_action_costs_through_up():
    problem = _roads()
    domain, tgc_problem = from_up(problem)
    assert tgc_problem.metric and [a.cost for a in domain.actions][1] == 10
    assert from_up(to_up(domain, tgc_problem))[1].function_values == tgc_problem.function_values
    for planner in ("tgc-fd-opt-lmcut", "tgc-symk"):
        result = _solve(planner, problem)
        assert result.status.name == "SOLVED_OPTIMALLY"
        assert [a.action.name for a in result.plan.actions] == ["hop"] * 3  # cost 6, not the flight's 10
    with up.OneshotPlanner(name="fast-downward-opt") as theirs:
        assert len(theirs.solve(problem).plan.actions) == 3


def test_supported_kinds_and_guarantees_tell_the_truth():
    costs = _roads().kind
    engines = up.get_environment().factory
    assert engines.engine("tgc-fd-opt-lmcut").supports(costs)
    assert engines.engine("tgc-symk").supports(costs)
    assert not engines.engine("tgc-sat").supports(costs)  # it minimises length
    assert not engines.engine("tgc-pyperplan-astar-hmax").supports(costs)
    assert engines.engine("tgc-fd-opt-lmcut").satisfies(OptimalityGuarantee.SOLVED_OPTIMALLY)
    assert not engines.engine("tgc-fd-lama-first").satisfies(OptimalityGuarantee.SOLVED_OPTIMALLY)
    numeric = up.Problem("numeric")
    fuel = up.Fluent("fuel", up.IntType())
    numeric.add_fluent(fuel, default_initial_value=0)
    goal = up.Fluent("done", up.BoolType())
    numeric.add_fluent(goal, default_initial_value=False)
    burn = up.InstantaneousAction("burn")
    burn.add_precondition(up.GE(fuel(), 1))
    burn.add_effect(goal(), True)
    numeric.add_action(burn)
    numeric.add_goal(goal())
    assert not engines.engine("tgc-fd-lama-first").supports(numeric.kind)
    with pytest.raises(UPUnsupportedProblemTypeError, match="numeric fluent"):
        from_up(numeric)


def test_prefer_puts_tgc_first():
    register(prefer=True)
    try:
        with up.OneshotPlanner(problem_kind=_clashing_names().kind) as planner:
            assert planner.name.startswith("tgc-")
    finally:
        factory = up.get_environment().factory
        factory.preference_list = [n for n in factory.preference_list if not n.startswith("tgc-")]


def test_fd_lama_is_an_anytime_planner():
    problem = _roads()
    with up.AnytimePlanner(name="tgc-fd-lama") as planner:
        results = list(planner.get_solutions(problem, timeout=30))
    intermediate = [r for r in results if r.status.name == "INTERMEDIATE"]
    assert intermediate and all(_valid(problem, r.plan) for r in intermediate)
    assert len(intermediate[-1].plan.actions) == 3  # better plans come later: the three hops
    assert results[-1].status.name == "SOLVED_SATISFICING"


def test_up_engines_as_tgc_planners(tmp_path):
    listed = run_tgc("planners")
    assert "up:NAME" in listed.stdout and "fast-downward" in listed.stdout
    args = [str(COSTS / "roads-domain.pddl"), str(COSTS / "roads-problem.pddl")]
    result = run_tgc("plan", *args, "--planner", "up:fast-downward-opt", "--timeout", "60", "--json")
    assert result.returncode == 0, result.stderr
    assert '"cost": 6' in result.stdout
    unknown = run_tgc("plan", *args, "--planner", "up:fast-downwardd")
    assert unknown.returncode == 2 and "did you mean fast-downward" in unknown.stderr


def test_up_engine_children_get_the_timeout(tmp_path, monkeypatch):
    from tgc.backends.planners import up_engine

    seen = {}

    def fake(command, workdir, timeout, memory_mb):
        seen["command"] = command
        raise RuntimeError("stop")

    monkeypatch.setattr(up_engine, "run_limited", fake)
    with pytest.raises(RuntimeError):
        up_engine.UpEngine("x", "enhsp", "up_enhsp").solve(Path("d"), Path("p"), tmp_path, 7.5, None)
    assert seen["command"][-1] == "7.5"


# ---------------------------------------------------------------- STRIPS output and pyperplan


SMALL = {
    "taskographyv1tiny1": {},
    "taskographyv2tiny2": {"k": "1"},
    "taskographyv3tiny5bagslots5": {"k": "1"},
    "taskographyv4tiny5": {"k": "1"},
    "taskographyv5tiny5bagslots5": {"k": "1"},
}
PYPERPLAN_GROUNDS_IT = {"taskographyv1tiny1", "taskographyv2tiny2", "taskographyv3tiny5bagslots5"}


@pytest.mark.parametrize("suite", sorted(SMALL))
def test_pyperplan_reads_the_strips_output_of_every_builtin_domain(suite, tmp_path):
    """pyperplan's parser takes each built-in domain's STRIPS output; where its own grounder
    is quick enough (not on the lifted domains' class objects), its command line solves the
    problem and the plan checks against the original."""
    from pyperplan.pddl.parser import Parser

    from tgc.suites import sample

    sizes = {"train": {"problems": 0, "scenes": 0}, "test": {"problems": 1, "scenes": 1}}
    sample(suite, tmp_path / "suite", seed=1, generate="tiny", quiet=True, overrides=SMALL[suite], sizes=sizes)
    domain_file = tmp_path / "suite" / "domain.pddl"
    problem_file = next((tmp_path / "suite" / "test").glob("*.pddl"))
    out = tmp_path / "strips"
    compiled = run_tgc("compile", domain_file, "--problem", problem_file, "--scrub", "--strips", "--out", out)
    assert compiled.returncode == 0, compiled.stderr
    text = (out / "domain.pddl").read_text()
    assert "(:requirements :strips :typing)" in text and "(not " not in text.split(":effect")[0]
    parser = Parser(str(out / "domain.pddl"), str(out / "problem.pddl"))
    parser.parse_problem(parser.parse_domain())
    if suite not in PYPERPLAN_GROUNDS_IT:
        return
    subprocess.run([sys.executable, "-m", "pyperplan", "domain.pddl", "problem.pddl"], cwd=out, check=True, timeout=120)
    checked = run_tgc("validate", domain_file, problem_file, out / "problem.pddl.soln")
    assert checked.returncode == 0, checked.stdout + checked.stderr


def test_strips_splits_disjunctions_and_conditional_effects(tmp_path):
    example = ROOT / "examples" / "authoring"
    out = tmp_path / "strips"
    assert (
        run_tgc(
            "compile", example / "carry.yaml", "--problem", example / "problem.pddl", "--strips", "--out", out
        ).returncode
        == 0
    )
    text = (out / "domain.pddl").read_text()
    for word in ("(or", "(when", "(exists", "(forall", "(=", "derived"):
        assert word not in text, word
    preconditions = re.findall(r":precondition(.*?):effect", text, re.S)
    assert preconditions and not any("(not" in p for p in preconditions)
    assert "--case" in text
    subprocess.run([sys.executable, "-m", "pyperplan", "domain.pddl", "problem.pddl"], cwd=out, check=True, timeout=120)
    checked = run_tgc("validate", example / "carry.yaml", example / "problem.pddl", out / "problem.pddl.soln")
    assert checked.returncode == 0 and "valid plan" in checked.stdout


def test_strips_errors(tmp_path):
    example = ROOT / "examples" / "authoring"
    alone = run_tgc("compile", example / "carry.yaml", "--strips", "--out", tmp_path / "a")
    assert alone.returncode == 2 and "quantifier has no STRIPS form without the problem" in alone.stderr
    either = (example / "problem.pddl").read_text().replace("(:goal (and", "(:goal (or")
    (tmp_path / "p.pddl").write_text(either)
    disjunctive = run_tgc(
        "compile", example / "carry.yaml", "--problem", tmp_path / "p.pddl", "--strips", "--out", tmp_path / "b"
    )
    assert disjunctive.returncode == 2 and "goal is a disjunction" in disjunctive.stderr
    assert run_tgc("compile", example / "carry.yaml", "--to", "up", "--strips").returncode == 2


def test_pyperplan_plans_on_tgcs_grounding(tmp_path):
    """A quantified precondition (a derived predicate) pyperplan's own reader cannot take."""
    example = ROOT / "examples" / "authoring"
    for planner in ("pyperplan-gbfs-hff", "pyperplan-astar-hmax"):
        result = run_tgc("plan", example / "carry.yaml", example / "problem.pddl", "--planner", planner, "--json")
        assert result.returncode == 0 and '"status": "solved"' in result.stdout, result.stdout + result.stderr


@needs_official
def test_pyperplan_solves_a_scrubbed_medium_problem():
    domain = OFFICIAL_PDDL / "taskographyv2medium1.pddl"
    problem = OFFICIAL_PDDL / "taskographyv2medium1" / "problem9.pddl"
    result = run_tgc("plan", domain, problem, "--planner", "pyperplan-gbfs-hff", "--scrub", "--timeout", "60")
    assert result.returncode == 0, result.stdout + result.stderr


def test_the_portfolio_is_an_anytime_planner_too():
    problem = _roads()
    with up.AnytimePlanner(name="tgc-portfolio") as planner:
        results = list(planner.get_solutions(problem, timeout=10))
    assert results[-1].status.name == "SOLVED_SATISFICING" and _valid(problem, results[-1].plan)
    assert all(_valid(problem, r.plan) for r in results if r.plan is not None)
