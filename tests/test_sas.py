"""tgc's SAS+ translation (tgc.backends.sas), which Fast Downward's planners search instead of
the output of Fast Downward's own translator."""

from __future__ import annotations

import dataclasses
import random
import re
import subprocess
from pathlib import Path

import pytest
from test_golden import check_golden
from test_sat import BUILTIN, CARRY, SAMPLE
from test_scrub import generated_problem

from conftest import OFFICIAL_PDDL, ROOT, needs_official, run_tgc, written_problem
from differential import Generator
from tgc.backends import sas
from tgc.backends.pddl import write_pddl
from tgc.backends.planners import planner
from tgc.backends.planners.fast_downward import translator
from tgc.backends.sas import SOLVED, UNSOLVABLE, Operator, Variables, h2_reachable, sas_operator, sas_task, translate
from tgc.errors import Source, TgcError
from tgc.loading import load_domain, load_problem
from tgc.passes.ground import ground, successor
from tgc.passes.scrub import scrub
from tgc.pddl.reader import parse_domain, parse_problem
from tgc.planning import plan
from tgc.validate import _Simulator, parse_plan, validate_plan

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
    return written_problem(tmp_path, domain_text, DISJUNCTIVE_PROBLEM.replace("(done)))", goal + "))"))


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


TOKENS = """(define (domain tokens) (:requirements :adl)
  (:types token place switch)
  (:constants s0 s1 - switch)
  (:predicates (at ?t - token ?p - place) (held ?t - token) (on ?s - switch) (lit ?p - place)
    (link ?p ?q - place))
  ACTIONS)
"""
# actions that move tokens by conditional effects, in the shapes ADL domains use: a condition
# that holds the atom its effect deletes (citycar's cars on a road), one that does not (the
# delete then needs its own condition), adds that win over deletes, two moves under two
# conditions, toggles by negative conditions, deletes of what no condition says, quantifiers
# over a static relation (the grounder enumerates its facts, not every object)
TOKEN_ACTIONS = {
    "move": """(:action move :parameters (?t - token ?p ?q - place) :precondition (and (at ?t ?p) (link ?p ?q))
    :effect (and (at ?t ?q) (not (at ?t ?p)) (when (on s0) (lit ?q))))""",
    "flip": """(:action flip :parameters (?s - switch) :precondition (and)
    :effect (and (when (on ?s) (not (on ?s))) (when (not (on ?s)) (on ?s))))""",
    "sweep": """(:action sweep :parameters (?p ?q - place) :precondition (link ?p ?q)
    :effect (forall (?t - token) (when (at ?t ?p) (and (at ?t ?q) (not (at ?t ?p))))))""",
    "drop": """(:action drop :parameters (?p - place) :precondition (lit ?p)
    :effect (forall (?t - token) (when (held ?t) (and (at ?t ?p) (not (held ?t))))))""",
    "vanish": """(:action vanish :parameters (?t - token ?p - place) :precondition (at ?t ?p)
    :effect (and (not (at ?t ?p)) (when (on s1) (at ?t ?p)) (when (on s0) (held ?t))))""",
    "grab": """(:action grab :parameters (?t - token ?p - place) :precondition (and (at ?t ?p) (not (held ?t)))
    :effect (and (held ?t) (not (at ?t ?p))))""",
    "scatter": """(:action scatter :parameters (?t - token ?p ?q ?r - place)
    :precondition (and (at ?t ?p) (link ?p ?q) (link ?p ?r))
    :effect (and (when (on s0) (and (at ?t ?q) (not (at ?t ?p)))) (when (on s1) (and (at ?t ?r) (not (at ?t ?p))))))""",
    "carry": """(:action carry :parameters (?p ?q - place) :precondition (and (link ?p ?q) (lit ?p))
    :effect (and (not (lit ?p)) (lit ?q)
      (forall (?t - token) (when (and (held ?t) (not (on s1))) (and (at ?t ?q) (not (held ?t)))))))""",
    "evict": """(:action evict :parameters (?p - place) :precondition (and)
    :effect (forall (?t - token) (when (on s1) (not (at ?t ?p)))))""",
    "forget": """(:action forget :parameters (?t - token ?p - place) :precondition (lit ?p)
    :effect (not (at ?t ?p)))""",
    "gather": """(:action gather :parameters (?p - place)
    :precondition (forall (?q - place) (imply (lit ?q) (link ?q ?p)))
    :effect (and (lit ?p) (when (forall (?q - place) (imply (link ?p ?q) (not (lit ?q)))) (on s0))
      (when (forall (?q - place) (or (not (lit ?q)) (link ?p ?q))) (on s1))))""",
    "unlight": """(:action unlight :parameters (?p - place) :precondition (lit ?p)
    :effect (and (not (lit ?p)) (forall (?t - token) (when (at ?t ?p) (and (not (at ?t ?p)) (held ?t))))))""",
}


def token_case(seed: int) -> tuple[str, str]:
    """A random domain of some of TOKEN_ACTIONS and a random problem of it (PDDL texts)."""
    rng = random.Random(seed)
    chosen = [name for name in TOKEN_ACTIONS if rng.random() < 0.55] or ["move"]
    domain = TOKENS.replace("ACTIONS", "\n  ".join(TOKEN_ACTIONS[name] for name in chosen))
    tokens = [f"t{i}" for i in range(rng.randint(1, 3))]
    places = [f"p{i}" for i in range(rng.randint(2, 4))]
    init = [f"(link {p} {q})" for p in places for q in places if p != q and rng.random() < 0.5]
    init += [f"(held {t})" if rng.random() < 0.2 else f"(at {t} {rng.choice(places)})" for t in tokens]
    init += [f"(on {s})" for s in ("s0", "s1") if rng.random() < 0.5]
    init += [f"(lit {p})" for p in places if rng.random() < 0.4]
    goal = [f"(at {t} {rng.choice(places)})" for t in rng.sample(tokens, rng.randint(1, len(tokens)))]
    if rng.random() < 0.3:
        goal.append(f"(lit {rng.choice(places)})")
    problem = (
        f"(define (problem tokens-{seed}) (:domain tokens) (:objects {' '.join(tokens)} - token "
        f"{' '.join(places)} - place) (:init {' '.join(init)}) (:goal (and {' '.join(goal)})))"
    )
    return domain, problem


def sas_state(variables: Variables, fluents) -> tuple[int, ...]:
    """The SAS+ state of the ground state that holds `fluents` (two of one variable's: a failure)."""
    state = [len(names) - 1 for names in variables.values]
    for f in fluents:
        var, value = variables.fact[f]
        assert var in variables.binary or state[var] == len(variables.values[var]) - 1, "two atoms of a group"
        state[var] = value
    return tuple(state)


def sas_successor(op: Operator, state: tuple[int, ...]) -> tuple[int, ...] | None:
    """The state after `op` (None: not applicable); two effects that fire must not set one
    variable to two values (the search would take one of them, whichever it applies last)."""
    if any(state[var] != value for var, value in op.pre.items()):
        return None
    after, fired = list(state), {}
    for condition, var, value in op.effects:
        if all(state[v] == x for v, x in condition):
            assert fired.setdefault(var, value) == value, f"{op.name} sets {var} to {fired[var]} and {value}"
            after[var] = value
    return tuple(after)


def validator_successors(simulator: _Simulator, state: frozenset) -> set[frozenset]:
    """Every state one action reaches from `state`, by the validator's semantics (every binding
    of every action's parameters, no grounding)."""
    view = simulator.closure(set(state))
    found = set()
    for action in simulator.domain.actions:
        for binding in simulator.bindings(action.parameters, {}):
            if simulator.holds(action.precondition, binding, view):
                adds, deletes = set(), set()
                simulator.changes(action.effects, view, binding, adds, deletes)
                found.add(frozenset((state - deletes) | adds))
    return found


def check_translation(domain, problem, limit: int = 400) -> int:
    """Breadth-first from the initial state (`limit` states at most): in every state, the
    ground problem's actions and the SAS+ task's operators reach what the validator's
    semantics reach, and the goal holds in each alike. Returns the count of effects with a
    condition on a variable of more than two values (where the translation is least simple)."""
    simulator = _Simulator(domain, problem)
    grounded = ground(domain, problem)
    number = {atom: i for i, atom in enumerate(grounded.fluents)}
    fixed = frozenset(a for a in simulator.initial if a not in number)  # what no ground action changes
    task = sas.pruned_task(grounded)
    variables = task.variables if task.verdict is None else None
    seen, frontier = {simulator.initial}, [simulator.initial]
    while frontier and len(seen) < limit:
        following = []
        for state in frontier:
            fluents = frozenset(number[a] for a in state if a in number)
            assert fixed | {grounded.fluents[f] for f in fluents} == state
            reached = validator_successors(simulator, state) - {state}
            by_ground = {
                fixed | {grounded.fluents[f] for f in after}
                for a in grounded.actions
                if (after := successor(a, fluents)) is not None
            }
            assert reached == by_ground - {state}
            goal = simulator.holds(simulator.problem.goal, {}, simulator.closure(set(state)))
            assert goal == (
                grounded.goal_reachable and set(grounded.goal) <= fluents and not set(grounded.goal_false) & fluents
            )
            if variables is not None:
                now = sas_state(variables, fluents)
                by_task = {sas_successor(op, now) for op in task.operators} - {None, now}
                assert by_task == {sas_state(variables, (number[a] for a in s if a in number)) for s in reached} - {now}
                assert goal == all(now[var] == value for var, value in task.goal)
            following += [s for s in reached if s not in seen]
            seen.update(reached)
        frontier = following
    if task.verdict == "unsolvable":
        assert not any(simulator.holds(simulator.problem.goal, {}, simulator.closure(set(s))) for s in seen)
    if variables is None:
        return 0
    return sum(1 for op in task.operators for c, var, _ in op.effects if c and var not in variables.binary)


def test_translation_moves_as_the_validator_does():
    """The ground problem and tgc's SAS+ task against the validator's semantics, state by state,
    on random domains of conditional effects that move tokens between places and on
    tests/differential.py's domains (quantifiers, negative and derived conditions, equality)."""
    cases = [token_case(seed) for seed in range(120)] + [Generator(seed).case() for seed in range(300)]
    checked = multi_valued = 0
    for domain_text, problem_text in cases:
        domain = parse_domain(Source("domain.pddl", domain_text))
        problem = parse_problem(Source("problem.pddl", problem_text), domain)
        try:
            conditioned = check_translation(domain, problem)
        except TgcError:  # the grounder declines it (a disjunction over fluents)
            continue
        checked += 1
        multi_valued += conditioned > 0
    assert checked >= 220 and multi_valued >= 20, (checked, multi_valued)


def test_conditional_effects_on_fluents_are_tgcs_own_task(tmp_path):
    """sweep moves every token at a place to the next by a conditional effect whose condition
    holds the atom it deletes (citycar's cars leaving a destroyed road): a token's places are one
    variable (exactly one of them holds: no `<none of those>`), the effect one on it, and Fast
    Downward searches tgc's task (not its translator's)."""
    domain_text = TOKENS.replace("ACTIONS", TOKEN_ACTIONS["sweep"])
    problem_text = """(define (problem sweep) (:domain tokens) (:objects t0 t1 - token p0 p1 p2 - place)
      (:init (link p0 p1) (link p1 p2) (at t0 p0) (at t1 p1)) (:goal (and (at t0 p2) (at t1 p2))))"""
    domain, problem = written_problem(tmp_path, domain_text, problem_text)
    task = translate(domain, problem)
    assert "3\nAtom at(t0, p0)\nAtom at(t0, p1)\nAtom at(t0, p2)\nend_variable" in task  # always one
    assert re.search(r"^1 (\d+) 0 \1 -1 1$", task, re.M), "sweep p0 p1: where t0 is at p0, it is at p1"
    report = plan(domain, problem, "fd-lama-first", timeout=60)
    assert report.plan == ["(sweep p0 p1)", "(sweep p1 p2)"], report.message  # both tokens, in the second


def test_a_delete_of_too_many_cases_goes_to_fast_downwards_translator(tmp_path):
    """`hop` empties a token's place and puts it at ?h where another token is there: its
    delete, written as effects, is one per way that none of four tokens is at ?h (5^4 > 64), so
    tgc declines the task and Fast Downward's translator reads the PDDL; the plan validates."""
    hop = """(:action hop :parameters (?t - token ?p ?h - place) :precondition (at ?t ?p)
      :effect (and (not (at ?t ?p)) (forall (?u - token) (when (and (at ?u ?h) (not (= ?u ?t))) (at ?t ?h)))))"""
    places = " ".join(f"(at t{i} p{i})" for i in range(5))
    domain, problem = written_problem(
        tmp_path,
        TOKENS.replace("ACTIONS", hop),
        "(define (problem hop) (:domain tokens) (:objects t0 t1 t2 t3 t4 - token p0 p1 p2 p3 p4 - place)"
        f" (:init {places}) (:goal (and (at t0 p1) (at t4 p1))))",
    )
    with pytest.raises(TgcError, match="more than 64 cases"):
        sas_task(ground(domain, problem))
    assert translate(domain, problem) is None
    report = plan(domain, problem, "fd-lama-first", timeout=60)
    assert report.status == "solved" and report.length == 2, report.message


def test_a_quantifier_over_a_static_relation_takes_its_own_type_only(tmp_path):
    """`near` relates places and tools alike; `open ?p` needs every *place* near ?p lit. The
    grounder takes ?q from near's facts (not every place), and a tool near p0 is no ?q: p0
    opens once p1 is lit, though the tool is not (and cannot be)."""
    domain, problem = written_problem(
        tmp_path,
        """(define (domain near) (:requirements :adl) (:types place tool)
          (:predicates (near ?a ?b - object) (lit ?p - object) (opened ?p - place))
          (:action light :parameters (?p - place) :precondition (and) :effect (lit ?p))
          (:action open :parameters (?p - place)
            :precondition (forall (?q - place) (imply (near ?p ?q) (lit ?q))) :effect (opened ?p)))""",
        """(define (problem near-1) (:domain near) (:objects p0 p1 - place t0 - tool)
          (:init (near p0 p1) (near p0 t0)) (:goal (opened p0)))""",
    )
    opens = [a for a in ground(domain, problem).actions if a.name == "open" and a.args == ("p0",)]
    assert len(opens) == 1 and [ground(domain, problem).fluents[f] for f in opens[0].pre] == [("lit", "p1")]
    report = plan(domain, problem, "fd-lama-first", timeout=60)
    assert report.plan == ["(light p1)", "(open p0)"], report.message


def test_an_effect_condition_reached_late_still_adds(tmp_path):
    """`a` adds r only where q holds, which `b` makes later; the grounder looks at `a` again when
    q is reached, though nothing its precondition reads changed (it once did not: `c`, which
    needs r, was never grounded, and the problem was called unsolvable)."""
    domain, problem = written_problem(
        tmp_path,
        """(define (domain late) (:requirements :strips :conditional-effects) (:predicates (p) (q) (r) (s) (g))
          (:action a :parameters () :precondition (p) :effect (when (q) (r)))
          (:action b :parameters () :precondition (s) :effect (q))
          (:action c :parameters () :precondition (r) :effect (g)))""",
        "(define (problem late-1) (:domain late) (:init (p) (s)) (:goal (g)))",
    )
    assert [a.name for a in ground(domain, problem).actions] == ["a", "b", "c"]
    report = plan(domain, problem, "fd-lama-first", timeout=60)
    assert report.status == "solved" and report.plan == ["(b)", "(a)", "(c)"], report.message


def reachable_states(state: list[int], operators: list[Operator]) -> set[tuple[int, ...]]:
    """Every state the operators reach from `state` (a breadth-first search)."""
    seen, frontier = {tuple(state)}, [tuple(state)]
    while frontier:
        successors = []
        for s in frontier:
            for op in operators:
                if (t := sas_successor(op, s)) is not None and t not in seen:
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
