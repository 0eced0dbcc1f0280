"""`tgc plan --bound`: lower bounds on the optimal cost, checked against optima that two optimal
planners agree on (Fast Downward's own translator and LM-cut search on the files, SymK through
tgc), on the feature domains, generated cases and official problems."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import written_problem
from differential import Generator
from tgc.backends.planners.fast_downward import proves_unsolvable, translate_and_search
from tgc.backends.planners.runner import run_limited
from tgc.bounds import gap, lower_bound
from tgc.errors import Source
from tgc.loading import load_domain, load_problem
from tgc.planning import plan
from tgc.validate import parse_plan, validate_plan

DATA = Path(__file__).parent / "data"
FEATURES = sorted(p for p in (DATA / "features").glob("*.pddl") if not p.stem.endswith("-problem"))
SHARED = Path(__file__).resolve().parents[2] / "shared" / "benchmark" / "taskography-pddl"


def fd_optimum(domain_file: Path, problem_file: Path, domain, problem, work: Path) -> int | str:
    """The optimal cost by Fast Downward's own translator and blind A* on the files (not tgc's
    translation, nor LM-cut: blind search takes axioms and conditional effects), or "unsolvable",
    or why it has neither."""
    work.mkdir(parents=True, exist_ok=True)
    run = run_limited(translate_and_search(["--search", "astar(blind())"], domain_file, problem_file), work, 60, 2000)
    if (work / "plan").is_file():
        return validate_plan(domain, problem, parse_plan(Source("fd", (work / "plan").read_text()))).cost
    return "unsolvable" if proves_unsolvable(run) else f"{run.returncode}: {run.tail()}"


@pytest.mark.parametrize("domain_file", FEATURES, ids=lambda p: p.stem)
def test_the_bound_is_the_optimum_two_optimal_planners_agree_on(domain_file, tmp_path):
    problem_file = domain_file.with_name(f"{domain_file.stem}-problem.pddl")
    domain = load_domain(str(domain_file))
    problem = load_problem(problem_file, domain)
    optimum = fd_optimum(domain_file, problem_file, domain, problem, tmp_path)
    symk = plan(domain, problem, "symk", timeout=30)
    assert symk.status == "solved" and symk.cost == optimum  # the two optimal planners agree
    bound = lower_bound(domain, problem, 30)
    assert bound.optimum and bound.value == optimum, bound


@pytest.mark.parametrize("seed", range(24))
def test_generated_bounds_never_exceed_the_optimum(seed, tmp_path):
    """Generated domains (every construct of tests/differential.py): a bound is at most Fast
    Downward's optimum, equal where it says it is the optimum, and none where there is no plan."""
    domain_text, problem_text = Generator(seed).case()
    files = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    files[0].write_text(domain_text)
    files[1].write_text(problem_text)
    domain = load_domain(str(files[0]))
    problem = load_problem(files[1], domain)
    optimum = fd_optimum(*files, domain, problem, tmp_path / "fd")
    bound = lower_bound(domain, problem, 10)
    if optimum == "unsolvable":
        assert bound.value is None, bound
    elif isinstance(optimum, int):
        assert bound.value is not None and bound.value <= optimum, (bound, optimum)
        if bound.optimum:
            assert bound.value == optimum, (bound, optimum)


def _counting_bounds(domain, problem, integer_seconds: float = 30.0):
    """tgc's LP bound, the bound its integer program proves in `integer_seconds`, and its own
    LM-cut value on the problem's SAS+ task (by length where the problem is not judged by cost,
    as the bound is); None where tgc grounds no SAS+ task of it."""
    import time

    from tgc.bounds import counted_task
    from tgc.ir import judged_by_cost
    from tgc.lpbound import Budget, counting_bounds, delete_relaxation, lm_cut
    from tgc.passes.costs import drop_costs

    if not judged_by_cost(domain, problem):
        domain, problem = drop_costs(domain, problem)
    counted = counted_task(domain, problem)
    if counted is None:
        return None
    task, costs = counted
    if task.verdict is not None:
        return (0, 0, 0) if task.verdict == "solved" else (None, None, None)
    cut = lm_cut(delete_relaxation(task), costs)
    lp, integer = counting_bounds(task, costs, Budget(until=time.perf_counter() + integer_seconds, integer=True))
    return lp, integer, None if cut is None else cut[1]


def test_the_counting_bounds_lie_between_lm_cut_and_the_optimum(tmp_path):
    """The operator-counting LP and integer program (tgc.lpbound) on generated domains (those of
    tests/differential.py that tgc grounds to a SAS+ task: quantifiers, conditional effects,
    costs, negative conditions): LM-cut's value (whose cost partition solves the LP's dual) ≤
    the LP ≤ the integer program (the LP's constraints and more) ≤ Fast Downward's optimum;
    none only where Fast Downward finds no plan."""
    checked = 0
    for seed in range(100):
        domain_text, problem_text = Generator(seed).case()
        work = tmp_path / str(seed)
        work.mkdir()
        files = work / "domain.pddl", work / "problem.pddl"
        files[0].write_text(domain_text)
        files[1].write_text(problem_text)
        domain = load_domain(str(files[0]))
        problem = load_problem(files[1], domain)
        found = _counting_bounds(domain, problem)
        if found is None:  # tgc's grounder does not take it (a disjunction over fluents): no LP bound
            continue
        lp, integer, lm = found
        checked += 1
        optimum = fd_optimum(*files, domain, problem, work / "fd")
        if lp is None:  # no plan, by the relaxation: Fast Downward finds none either
            assert integer is None and not isinstance(optimum, int), (seed, lm, optimum)
            continue
        assert lm is not None and lm - 1e-9 <= lp <= integer, (seed, lm, lp, integer)
        if isinstance(optimum, int):
            assert integer <= optimum, (seed, integer, optimum)
    assert checked >= 25, checked


def test_an_effect_that_may_not_happen_consumes_nothing(tmp_path):
    """`o` makes g and, only where c holds (another action makes it), leaves a: a plan of one `o`
    keeps a and reaches the goal. Counted as surely consuming a, the state equation would allow
    no `o` at all."""
    domain, problem = written_problem(
        tmp_path,
        "(define (domain maybe) (:requirements :strips :conditional-effects) (:predicates (a) (b) (c) (g))"
        " (:action o :parameters () :precondition (a) :effect (and (g) (when (c) (and (not (a)) (b)))))"
        " (:action make-c :parameters () :precondition (and) :effect (c)))",
        "(define (problem p) (:domain maybe) (:init (a)) (:goal (and (g) (a))))",
    )
    assert _counting_bounds(domain, problem) == (1, 1, 1)


def test_a_solver_that_cannot_run_gives_no_counting_bound(tmp_path):
    """The counting bound's solver under a memory cap it cannot start in (numpy and scipy take
    more): no bound, and no error; with room, the bound of the same task."""
    from tgc.bounds import counted_task
    from tgc.lpbound import Budget, counting_bounds

    task, costs = counted_task(
        *written_problem(
            tmp_path,
            "(define (domain two) (:requirements :strips) (:predicates (a) (b))"
            " (:action make-a :parameters () :precondition (and) :effect (a))"
            " (:action make-b :parameters () :precondition (a) :effect (b)))",
            "(define (problem p) (:domain two) (:init) (:goal (b)))",
        )
    )
    assert counting_bounds(task, costs, Budget(memory_mb=20)) == (None, None)
    assert counting_bounds(task, costs) == (2, None)


def test_the_counting_bounds_count_what_lm_cut_misses():
    """On an official rearrangement(10) problem the LP is above LM-cut's value: the state
    equation makes the agent leave each place it enters to reach the next, which the delete
    relaxation lets it skip; the integer program is above the LP: its relaxed plan reaches
    every place the counts visit from the start, where the LP's walk may fall into loops apart
    (or halves of a walk); all are below the plan tgc validates."""
    if not SHARED.is_dir():
        pytest.skip("the official benchmark (../shared/benchmark/taskography-pddl) is not beside this checkout")
    from tgc.passes.scrub import scrub

    domain = load_domain(str(SHARED / "taskographyv2medium10.pddl"))
    problem = scrub(domain, load_problem(SHARED / "taskographyv2medium10" / "problem0.pddl", domain), "paths")
    lp, integer, lm = _counting_bounds(domain, problem, integer_seconds=60)
    assert lm < lp < integer <= plan(domain, problem, scrub=None, timeout=60).length


def test_an_empty_goal_costs_nothing():
    """A goal static facts decide (folded away by grounding) is reached by the empty plan: LM-cut
    says 0, not unreachable (the goal's own operator once had no precondition to start from)."""
    from tgc.lpbound import Relaxation, lm_cut

    assert lm_cut(Relaxation({(0, 0): 0}, {0}, [], [[0]], [[0]]), [1]) == ([], 0)
    assert lm_cut(Relaxation({(0, 0): 0, (0, 1): 1}, {0}, [1], [[]], [[1]]), [3]) == ([[0]], 3)


def test_a_short_search_gives_a_bound_below_the_plan_not_a_verdict():
    """One second is too short for A* on an official courier(10, 10) problem: the bound is the
    f-value it reached, the tour bound or the LP's, below the validated plan's length, never
    called the optimum (its bag is not a hand the transport search takes)."""
    if not SHARED.is_dir():
        pytest.skip("the official benchmark (../shared/benchmark/taskography-pddl) is not beside this checkout")
    domain = load_domain(str(SHARED / "taskographyv3tiny10bagslots10.pddl"))
    problem = load_problem(SHARED / "taskographyv3tiny10bagslots10" / "problem1.pddl", domain)
    report = plan(domain, problem, scrub="instances", bound_seconds=1)
    assert report.status == "solved"
    assert not report.bound.optimum and 0 < report.bound.value < report.cost
    sources = ("f-layer", "initial state", "tour bound", "operator-counting bound")
    assert any(how in report.bound.source for how in sources)
    assert report.as_json()["gap"] == pytest.approx((report.cost - report.bound.value) / report.bound.value)


def test_the_declared_scrub_mode_gives_the_optimum_on_fewer_objects():
    if not SHARED.is_dir():
        pytest.skip("the official benchmark (../shared/benchmark/taskography-pddl) is not beside this checkout")
    domain = load_domain(str(SHARED / "taskographyv2tiny1.pddl"))
    problem = load_problem(SHARED / "taskographyv2tiny1" / "problem1.pddl", domain)
    bound = lower_bound(domain, problem, 30)
    assert bound.optimum and "SCRUBbed problem (paths" in bound.source
    undeclared = dataclasses.replace(domain, relations=dataclasses.replace(domain.relations, optimal=()))
    full = lower_bound(undeclared, problem, 120)  # the full problem's optimum: the declaration holds here
    assert full.optimum and "the full problem" in full.source and full.value == bound.value


def test_gap():
    assert gap(105, 100) == pytest.approx(0.05)
    assert gap(0, 0) == 0.0 and gap(3, 0) is None and gap(None, 4) is None and gap(4, None) is None


def test_plan_bound_on_the_command_line(tmp_path):
    domain, problem = DATA / "features" / "costs.pddl", DATA / "features" / "costs-problem.pddl"
    command = [sys.executable, "-m", "tgc", "plan", str(domain), str(problem), "--bound", "20"]
    done = subprocess.run([*command, "--json"], capture_output=True, text=True, timeout=120)
    report = json.loads(done.stdout)
    assert report["lower_bound_optimum"] and report["lower_bound"] <= report["cost"]
    assert report["gap"] == pytest.approx((report["cost"] - report["lower_bound"]) / report["lower_bound"])
    assert {"lower_bound_source", "lower_bound_seconds"} <= set(report)
    text = subprocess.run(command, capture_output=True, text=True, timeout=120).stdout
    assert "; optimum " in text and "above it" in text
    plain = subprocess.run(command[:-2] + ["--json"], capture_output=True, text=True, timeout=120).stdout
    assert "lower_bound" not in json.loads(plain)  # asked for only


def test_a_search_that_stops_itself_is_no_proof_of_unsolvability(tmp_path):
    """Fast Downward's exit 12 ("unsolved incomplete") is a proof only where its log says it
    explored the whole state space: a search stopped by its own max_time is not."""
    if not SHARED.is_dir():
        pytest.skip("the official benchmark (../shared/benchmark/taskography-pddl) is not beside this checkout")
    from tgc.backends.planners.fast_downward import FastDownward

    domain = load_domain(str(SHARED / "taskographyv2tiny10.pddl"))
    problem = load_problem(SHARED / "taskographyv2tiny10" / "problem1.pddl", domain)
    stopped = FastDownward("blind-1s", ["--search", "astar(blind(), max_time=1)"], optimal=True)
    result = stopped.solve_ir(domain, problem, tmp_path, 60, None)
    assert result.status not in ("unsolvable", "solved"), result
    from tgc.backends.planners.runner import Run

    def run(code: int, log: str) -> Run:
        return Run(code, log, "", 0.1, False)

    assert proves_unsolvable(run(11, "")) and proves_unsolvable(
        run(12, "Completely explored state space -- no solution!")
    )
    assert proves_unsolvable(run(12, "BOUND: 2147483647 < 2147483647 [0/1 plans], dir: BW"))  # SymK's proof
    assert not proves_unsolvable(
        run(12, "BOUND: 41 < 2147483647 [0/1 plans]\nSearch stopped without finding a solution.")
    )
    assert not proves_unsolvable(run(12, "Time limit reached. Abort search.")) and not proves_unsolvable(run(23, ""))


def test_the_api_gives_the_bound_with_the_plan():
    import tgc

    domain = tgc.load_domain(str(DATA / "features" / "costs.pddl"))
    problem = tgc.load_problem(DATA / "features" / "costs-problem.pddl", domain)
    report = tgc.plan(domain, problem, bound=20)
    assert report.bound.optimum and report.bound.value <= report.cost
