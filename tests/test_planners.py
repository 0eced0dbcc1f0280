"""`tgc plan`, `tgc validate`, `tgc planners`: Fast Downward under hard limits, every plan validated."""

from __future__ import annotations

import json
import time

import pytest

from conftest import OFFICIAL_PDDL, ROOT, needs_official, run_tgc
from tgc.backends.planners import PLANNERS
from tgc.backends.planners.fast_downward import FastDownward
from tgc.backends.planners.learned import LearnedPlanner
from tgc.backends.planners.pyperplan import Pyperplan
from tgc.backends.planners.up_engine import UpEngine
from tgc.loading import load_domain, load_problem
from tgc.planning import plan

SMALL = [OFFICIAL_PDDL / "taskographyv2tiny1scrub_test" / f"problem{n}.pddl" for n in (90, 92, 94)]
FULL = OFFICIAL_PDDL / "taskographyv2tiny1_test" / "problem40.pddl"


@needs_official
@pytest.mark.parametrize("path", SMALL, ids=lambda p: p.stem)
def test_planners_solve_small_official_problems(path):
    domain = load_domain("rearrangement")
    problem = load_problem(path, domain)
    # pyperplan (~7 s a problem) is tested below; the UP engines time out on these domains (docs/planners.md);
    # the learned planners and the relational policy need a model (tests/test_learning.py)
    slow = (Pyperplan, UpEngine, LearnedPlanner)
    fast = [n for n, p in PLANNERS.items() if not isinstance(p, slow) and not p.needs_model and p.unavailable() is None]
    reports = {name: plan(domain, problem, name, timeout=60) for name in fast}
    for name, report in reports.items():
        assert report.status == "solved", (name, report.message)
        assert report.length == len(report.plan) > 0
    assert reports["fd-opt-lmcut"].length == reports["symk"].length == reports["sat"].length  # all optimal
    assert reports["fd-opt-lmcut"].length <= reports["fd-lama-first"].length
    assert reports["fd-opt-lmcut"].length <= reports["fd-lama"].length


@needs_official
def test_plan_cli_json_and_plan_file(tmp_path):
    out = tmp_path / "plan.txt"
    result = run_tgc("plan", "rearrangement", SMALL[0], "--json", "--out", out)
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["status"] == "solved" and report["length"] == len(report["plan"])
    for key in ("compile_seconds", "planner_seconds", "validate_seconds", "wall_seconds", "expansions"):
        assert report[key] is not None
    check = run_tgc("validate", "rearrangement", SMALL[0], out)
    assert check.returncode == 0 and check.stdout.startswith(f"valid plan of {report['length']} steps")


@needs_official
def test_scrub_plans_are_validated_on_the_full_problem():
    domain = load_domain("rearrangement")
    problem = load_problem(OFFICIAL_PDDL / "taskographyv2tiny1_test" / "problem90.pddl", domain)
    report = plan(domain, problem, "fd-lama-first", timeout=60, scrub="instances")
    assert report.status == "solved" and report.objects_kept < report.objects_total == len(problem.objects)


@needs_official
def test_timeout_kills_the_planner():
    domain = load_domain("rearrangement")
    problem = load_problem(FULL, domain)
    start = time.perf_counter()
    report = plan(domain, problem, "fd-lama-first", timeout=0.5)
    assert report.status == "timeout" and report.plan == []
    assert time.perf_counter() - start < 10
    result = run_tgc("plan", "rearrangement", FULL, "--timeout", "0.5")
    assert result.returncode == 1 and "; status: timeout" in result.stdout


@needs_official
def test_memory_limit():
    domain = load_domain("rearrangement")
    report = plan(domain, load_problem(FULL, domain), "fd-lama-first", timeout=60, memory_mb=60)
    assert report.status == "memout"


@needs_official
def test_memory_cap_counts_beyond_what_the_planner_inherits():
    """The planner is a fork of this process: its translation gets the cap on top of this
    process's address space (300 MB more here), the search the cap itself."""
    domain = load_domain("rearrangement")
    ballast = bytearray(300 * 1024 * 1024)  # address space, not resident memory (calloc'd)
    report = plan(domain, load_problem(SMALL[0], domain), "fd-lama-first", timeout=60, memory_mb=200)
    assert report.status == "solved" and len(ballast)


@needs_official
def test_a_crashing_planner_reports_error(monkeypatch):
    monkeypatch.setitem(PLANNERS, "broken", FastDownward("broken", ["--search", "no_such_search()"], optimal=False))
    domain = load_domain("rearrangement")
    report = plan(domain, load_problem(SMALL[0], domain), "broken", timeout=60)
    assert report.status == "error" and "no_such_search" in report.message


@needs_official
def test_validate_reports_broken_plans(tmp_path):
    out = tmp_path / "plan.txt"
    assert run_tgc("plan", "rearrangement", SMALL[0], "--out", out).returncode == 0
    steps = [line for line in out.read_text().splitlines() if line.startswith("(")]
    (tmp_path / "short.txt").write_text("\n".join(steps[:-1]))
    short = run_tgc("validate", "rearrangement", SMALL[0], tmp_path / "short.txt")
    assert short.returncode == 1 and "the goal is not reached: (inreceptacle" in short.stdout
    (tmp_path / "skip.txt").write_text("\n".join(steps[1:]))
    skip = run_tgc("validate", "rearrangement", SMALL[0], tmp_path / "skip.txt")
    assert skip.returncode == 1 and skip.stdout.startswith("invalid: step 1 ") and "is false" in skip.stdout
    (tmp_path / "junk.txt").write_text("gotoroom robot\n")
    junk = run_tgc("validate", "rearrangement", SMALL[0], tmp_path / "junk.txt")
    assert junk.returncode == 2 and "junk.txt:1:1: error: a plan step must look like" in junk.stderr


def test_planners_listing_and_unknown_planner(tmp_path):
    listing = run_tgc("planners")
    assert listing.returncode == 0
    for name in PLANNERS:
        assert name in listing.stdout
    apartment = ROOT / "examples" / "apartment" / "problem.pddl"
    result = run_tgc("plan", "rearrangement", apartment, "--planner", "fd-lama-frist")
    assert result.returncode == 2 and "did you mean fd-lama-first" in result.stderr


@needs_official
def test_pyperplan_after_compiling_negation_away():
    domain = load_domain("rearrangement")
    problem = load_problem(SMALL[0], domain)
    greedy = plan(domain, problem, "pyperplan-gbfs-hff", timeout=120)
    optimal = plan(domain, problem, "pyperplan-astar-hmax", timeout=120)
    assert greedy.status == optimal.status == "solved", (greedy.message, optimal.message)
    assert optimal.length == plan(domain, problem, "fd-opt-lmcut", timeout=60).length


@needs_official
def test_positive_compilation_keeps_the_plans(tmp_path):
    """Negation and equality compiled away: Fast Downward's plan for the compiled courier problem
    is a plan of the original."""
    from conftest import solve_lama_first
    from tgc.backends.pddl import render_domain, render_problem
    from tgc.errors import Source
    from tgc.passes.positive import positive
    from tgc.validate import parse_plan, validate_plan

    domain = load_domain("courier", {"bag_slots": "3"})
    problem = load_problem(OFFICIAL_PDDL / "taskographyv3tiny10bagslots3scrub_test" / "problem90.pddl", domain)
    compiled_domain, compiled_problem = positive(domain, problem)
    text = render_domain(compiled_domain)
    assert "(not " not in text.split("(:action", 1)[1].split(":effect")[0] and "(= " not in text
    (tmp_path / "d.pddl").write_text(text)
    (tmp_path / "p.pddl").write_text(render_problem(compiled_problem))
    steps = parse_plan(Source("plan", solve_lama_first(tmp_path / "d.pddl", tmp_path / "p.pddl", tmp_path / "fd")))
    verdict = validate_plan(domain, problem, steps)
    assert verdict, verdict.message


@needs_official
@pytest.mark.skipif(PLANNERS["bfws"].unavailable() is not None, reason=str(PLANNERS["bfws"].unavailable()))
def test_bfws_solves_courier():
    domain = load_domain("courier", {"bag_slots": "7"})
    problem = load_problem(OFFICIAL_PDDL / "taskographyv3tiny10bagslots7scrub_test" / "problem90.pddl", domain)
    for name in ("bfws", "bfws-f5"):
        report = plan(domain, problem, name, timeout=120)
        assert report.status == "solved" and report.length > 10, (name, report.message)


@needs_official
@pytest.mark.skipif(PLANNERS["tamer"].unavailable() is not None, reason=str(PLANNERS["tamer"].unavailable()))
def test_a_up_engine_that_ignores_timeouts_is_killed():
    """Tamer ignores UP's timeout; tgc's limit holds because it runs in a child process."""
    domain = load_domain("rearrangement")
    start = time.perf_counter()
    report = plan(domain, load_problem(SMALL[0], domain), "tamer", timeout=2)
    assert report.status in ("timeout", "solved") and time.perf_counter() - start < 20


def test_unavailable_planners_say_why():
    listing = run_tgc("planners")
    for p in PLANNERS.values():
        reason = p.unavailable()
        if reason is not None:
            assert f"no: {reason}" in listing.stdout


TRAP_DOMAIN = """(define (domain trap)
  (:predicates (start) (trap) (l1) (l2) (l3) (a) (b) (c) (done))
  (:action go-trap :parameters () :precondition (start) :effect (and (trap) (not (start))))
  (:action go-l1 :parameters () :precondition (start) :effect (and (l1) (not (start))))
  (:action go-l2 :parameters () :precondition (l1) :effect (and (l2) (not (l1))))
  (:action go-l3 :parameters () :precondition (l2) :effect (and (l3) (not (l2))))
  (:action finish :parameters () :precondition (l3) :effect (done))
  (:action turn-c :parameters () :precondition (and (trap) (a) (b)) :effect (and (c) (not (a))))
  (:action turn-a :parameters () :precondition (and (trap) (b) (c)) :effect (and (a) (not (b))))
  (:action turn-b :parameters () :precondition (and (trap) (c) (a)) :effect (and (b) (not (c))))
  (:action finish-trap :parameters () :precondition (and (trap) (a) (b) (c)) :effect (done)))"""
TRAP_PROBLEM = "(define (problem t) (:domain trap) (:init (start) (a) (b)) (:goal (done)))"


def test_ff_falls_back_when_hill_climbing_meets_a_dead_end(tmp_path, monkeypatch):
    """h_FF leads into the trap (2 relaxed steps left; really a dead end: a, b and c never hold
    together, though every pair does, so h² keeps finish-trap); enforced hill-climbing fails
    there, and FF's complete fallback finds the long way."""
    (tmp_path / "d.pddl").write_text(TRAP_DOMAIN)
    (tmp_path / "p.pddl").write_text(TRAP_PROBLEM)
    domain = load_domain(str(tmp_path / "d.pddl"))
    problem = load_problem(tmp_path / "p.pddl", domain)
    monkeypatch.setitem(
        PLANNERS, "ehc", FastDownward("ehc", ["--search", "ehc(ff(), preferred=[ff()])"], optimal=False)
    )
    assert plan(domain, problem, "ehc", timeout=30).status != "solved"  # hill-climbing alone is trapped
    report = plan(domain, problem, "ff", timeout=30)
    assert report.status == "solved" and report.plan == ["(go-l1)", "(go-l2)", "(go-l3)", "(finish)"]


def test_ff_solves_the_carry_example_and_a_scrubbed_official_problem():
    domain = load_domain(str(ROOT / "examples" / "authoring" / "carry.yaml"))
    report = plan(domain, load_problem(ROOT / "examples" / "authoring" / "problem.pddl", domain), "ff", timeout=30)
    assert report.status == "solved" and report.length == len(report.plan) > 0
    if SMALL[0].is_file():
        rearrangement = load_domain("rearrangement")
        report = plan(rearrangement, load_problem(SMALL[0], rearrangement), "ff", timeout=30)
        assert report.status == "solved"


def test_regression_solves_small_problems_and_proves_a_dead_end_unsolvable(tmp_path):
    carry = load_domain(str(ROOT / "examples" / "authoring" / "carry.yaml"))
    report = plan(
        carry, load_problem(ROOT / "examples" / "authoring" / "problem.pddl", carry), "regression", timeout=60
    )
    assert report.status == "solved" and report.length == 12  # validated on the problem by plan()
    (tmp_path / "d.pddl").write_text(TRAP_DOMAIN)
    (tmp_path / "p.pddl").write_text(TRAP_PROBLEM)
    trap = load_domain(str(tmp_path / "d.pddl"))
    report = plan(trap, load_problem(tmp_path / "p.pddl", trap), "regression", timeout=60)
    assert report.status == "solved" and report.plan == ["(go-l1)", "(go-l2)", "(go-l3)", "(finish)"]
    # inside the trap: every pair of a, b, c holds somewhere, all three never; relaxed, done is reachable
    (tmp_path / "in.pddl").write_text(TRAP_PROBLEM.replace("(start)", "(trap)"))
    report = plan(trap, load_problem(tmp_path / "in.pddl", trap), "regression", timeout=60)
    assert report.status == "unsolvable"
    if SMALL[0].is_file():
        rearrangement = load_domain("rearrangement")
        report = plan(rearrangement, load_problem(SMALL[0], rearrangement), "regression", timeout=60)
        assert report.status == "solved"


def test_mcts_finds_valid_plans_of_small_problems(tmp_path):
    (tmp_path / "d.pddl").write_text(TRAP_DOMAIN)
    (tmp_path / "p.pddl").write_text(TRAP_PROBLEM)
    trap = load_domain(str(tmp_path / "d.pddl"))
    assert plan(trap, load_problem(tmp_path / "p.pddl", trap), "mcts", timeout=60).status == "solved"
    carry = load_domain(str(ROOT / "examples" / "authoring" / "carry.yaml"))
    report = plan(carry, load_problem(ROOT / "examples" / "authoring" / "problem.pddl", carry), "mcts", timeout=60)
    assert report.status == "solved" and report.length >= 12  # valid on the problem (plan() validates), not short
    if SMALL[0].is_file():
        rearrangement = load_domain("rearrangement")
        report = plan(rearrangement, load_problem(SMALL[0], rearrangement), "mcts", timeout=60)
        assert report.status == "solved"
