"""tgc's SAS+ translation (tgc.backends.sas), which Fast Downward's planners search instead of
the output of Fast Downward's own translator."""

from __future__ import annotations

import dataclasses
import re
import subprocess
from pathlib import Path

import pytest
from test_golden import check_golden
from test_sat import BUILTIN, CARRY, SAMPLE
from test_scrub import generated_problem

from conftest import OFFICIAL_PDDL, ROOT, needs_official, run_tgc
from tgc.backends import sas
from tgc.backends.pddl import write_pddl
from tgc.backends.planners import planner
from tgc.backends.planners.fast_downward import translator
from tgc.backends.sas import SOLVED, UNSOLVABLE, Operator, Variables, h2_reachable, sas_operator, sas_task, translate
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
    """No action makes `done` (not even relaxed-reachable); no state holds `on a` and `off a`
    together (h² sees it): tgc's task says so and the search reports unsolvable."""
    domain, problem = switches(tmp_path, DISJUNCTIVE.split("  (:action finish")[0] + ")", goal)
    assert sas_task(ground(domain, problem)) == UNSOLVABLE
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


CONDITIONAL = """(define (domain switch)
  (:requirements :strips :conditional-effects)
  (:predicates (on ?x) (off ?x) (done) (wired ?x))
  (:action flip :parameters (?x) :precondition (off ?x)
    :effect (and (on ?x) (not (off ?x)) (when (CONDITION) (done)))))
"""


@pytest.mark.parametrize("condition, translated", [("off ?x", False), ("wired ?x", True)])
def test_conditional_effects_are_known_before_grounding(condition, translated, tmp_path, monkeypatch):
    """A condition on a fluent goes to Fast Downward's translator without grounding first
    (assembly's problems ground for a third of a second for nothing); one on a static
    predicate is decided by grounding, and tgc's translation takes it."""
    domain, problem = switches(tmp_path, CONDITIONAL.replace("CONDITION", condition), "(done)")
    if not translated:
        monkeypatch.setattr("tgc.passes.ground.ground", lambda *_: pytest.fail("grounded"))
    assert (translate(domain, problem) is not None) is translated
    report = plan(domain, problem, "fd-lama-first", timeout=60)
    assert report.status == ("solved" if not translated else "unsolvable"), report.message


def reachable_states(state: list[int], operators: list[Operator]) -> set[tuple[int, ...]]:
    """Every state the operators reach from `state` (a breadth-first search)."""
    seen, frontier = {tuple(state)}, [tuple(state)]
    while frontier:
        successors = []
        for s in frontier:
            for op in operators:
                if all(s[var] == value for var, value in op.pre.items()):
                    after = list(s)
                    for condition, var, value in op.effects:
                        if all(s[v] == x for v, x in condition):
                            after[var] = value
                    if (t := tuple(after)) not in seen:
                        seen.add(t)
                        successors.append(t)
        frontier = successors
    return seen


def h2_cases():
    yield "carry", carry()
    for sampler, params, seed in [
        ("rearrangement", {"k": "2"}, 1),
        ("rearrangement", {"k": "2"}, 2),
        ("courier", {"n": "2", "k": "2"}, 1),
        ("lifted-rearrangement", {"k": "1"}, 1),
    ]:
        domain, full = generated_problem(sampler, params, seed)
        yield f"{sampler} {params} {seed}", (domain, scrub(domain, full, "paths"))


@pytest.mark.parametrize("name, case", list(h2_cases()), ids=lambda x: x if isinstance(x, str) else "")
def test_h2_holds_in_every_reachable_state(name, case):
    """Against the whole state space: every pair of facts some reachable state holds is a pair
    h² reaches, so no operator it drops applies anywhere; and it drops some."""
    domain, problem = case
    ground_problem = ground(domain, problem)
    variables = Variables(ground_problem)
    operators = [op for a in ground_problem.actions if (op := sas_operator(variables, a)) is not None]
    state = variables.initial_state(ground_problem)
    goal = [variables.fact[f] for f in ground_problem.goal]
    pairwise = h2_reachable(state, operators, goal)
    states = reachable_states(state, operators)
    assert len(states) > 10
    facts = sorted({fact for op in operators for fact in op.pre.items()} | set(goal))
    for s in states:
        held = [fact for fact in facts if s[fact[0]] == fact[1]]
        assert pairwise(held), name
    dropped = [op for op in operators if not pairwise(op.pre.items())]
    assert dropped, name
    for op in dropped:
        assert not any(all(s[var] == value for var, value in op.pre.items()) for s in states), op.name


@needs_official
def test_h2_puts_a_picked_item_where_its_receptacle_is():
    """Relaxed reachability keeps picking an item from every receptacle at every location it
    might be at; after h², only at the receptacle's own location, or where the item starts (the
    official data puts some items at another location of their receptacle's place)."""
    relative = "taskographyv2tiny10_test/problem40.pddl"
    domain = load_domain("rearrangement")
    problem = scrub(domain, load_problem(OFFICIAL_PDDL / relative, domain), "instances")
    at = {(f.args[0].name, f.args[1].name) for f in problem.init if f.predicate == "receptacleatlocation"}
    starts = {(f.args[0].name, f.args[1].name) for f in problem.init if f.predicate == "itematlocation"}
    ground_problem = ground(domain, problem)
    pickups = [a for a in ground_problem.actions if a.name == "pickupiteminreceptacle"]
    kept = [
        line.split()[1:] for line in sas_task(ground_problem).splitlines() if line.startswith("pickupiteminreceptacle ")
    ]
    assert len(kept) < len(pickups) / 5
    assert kept and all((r, location) in at or (i, location) in starts for _, i, r, location in kept)


@needs_official
def test_operators_that_do_the_same_are_written_once():
    """Courier's bags fill slots in any order: of the six orders of three slots, one operator
    (the first by name, its slots in order) stays."""
    domain = load_domain("courier")
    problem = load_problem(OFFICIAL_PDDL / "taskographyv3tiny10bagslots3scrub_test/problem44.pddl", domain)
    ground_problem = ground(domain, problem)
    stows = [a for a in ground_problem.actions if a.name == "stowinbagthreeslot"]
    written = [line.split() for line in sas_task(ground_problem).splitlines() if line.startswith("stowinbagthreeslot ")]
    assert len(stows) == 6 * len(written) > 0
    assert all([s1, s2, s3] == sorted([s1, s2, s3]) for *_, s1, s2, s3 in written)


def test_tasks_too_large_for_h2_keep_every_operator(monkeypatch):
    """Past H2_MAX_FACTS tracked facts h² is skipped: carry's two never-applicable `open-door`
    operators are written again, and the plan is still found."""
    domain, problem = carry()
    pruned = sas_task(ground(domain, problem)).count("begin_operator")
    monkeypatch.setattr(sas, "H2_MAX_FACTS", 0)
    assert sas_task(ground(domain, problem)).count("begin_operator") == pruned + 2
    assert plan(domain, problem, "fd-lama-first", timeout=60).status == "solved"


def _variables(task: str) -> list[frozenset[str]]:
    """Each variable of a SAS+ task as the set of its atoms."""
    blocks = re.findall(r"begin_variable\n(.*?)end_variable", task, re.S)
    return [frozenset(line for line in block.splitlines()[3:] if line.startswith("Atom")) for block in blocks]


def test_variables_come_in_fast_downwards_causal_graph_order(tmp_path):
    """On a task whose variables are Fast Downward's (examples/pddl/inspection), tgc numbers
    them as Fast Downward's translator does; numbered by fluent, most pairs were the other way."""
    domain_file = ROOT / "examples" / "pddl" / "inspection.pddl"
    problem_file = domain_file.with_name("inspection-problem.pddl")
    subprocess.run(translator(domain_file, problem_file), cwd=tmp_path, capture_output=True, check=True)
    theirs = _variables((tmp_path / "output.sas").read_text())
    domain = load_domain(str(domain_file))
    grounded = ground(domain, load_problem(problem_file, domain))
    ours, by_fluent = _variables(sas_task(grounded)), _variables(sas_task(grounded, causal_order=False))
    assert len(theirs) == 14 and set(ours) == set(theirs)
    assert ours == theirs and by_fluent != theirs


def test_causal_graph_order_puts_sources_first_and_breaks_cycles_by_weight():
    """0 depends on 1, 1 on 2 (one operator each); 3 and 4 depend on each other, 3 on 4 through
    two operators and 4 on 3 through one: 4 comes first; 5 is nothing the goal depends on."""

    def op(pre: dict[int, int], var: int) -> Operator:
        return Operator(f"set{var}", pre, [([], var, 1)])

    operators = [op({1: 0}, 0), op({2: 0}, 1), op({4: 0}, 3), op({4: 1}, 3), op({3: 0}, 4), op({}, 5)]
    order = sas.causal_graph_order(6, operators, [(0, 1), (3, 1)])
    position = {var: i for i, var in enumerate(order)}
    assert sorted(order) == list(range(6)) and order[-1] == 5
    assert position[2] < position[1] < position[0] and position[4] < position[3]
