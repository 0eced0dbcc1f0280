"""The SAT backend: the grounder against Fast Downward's translator, golden CNF, the horizon
at which the encodings become satisfiable, decoding, and the SAT planner's optimality."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from pysat.formula import CNF
from pysat.solvers import Solver
from test_golden import check_golden

from conftest import OFFICIAL_PDDL, ROOT, needs_official, run_tgc
from tgc.backends.pddl import render_problem
from tgc.backends.sat import encode
from tgc.loading import load_domain, load_problem
from tgc.passes.ground import ground, mutex_groups
from tgc.passes.scrub import scrub
from tgc.planning import plan
from tgc.stats import problem_stats

CARRY = ROOT / "examples" / "authoring"
BUILTIN = {"2": "rearrangement", "3": "courier", "4": "lifted-rearrangement", "5": "lifted-courier"}
SAMPLE = [
    "taskographyv2tiny1scrub_test/problem40.pddl",
    "taskographyv2tiny1_test/problem90.pddl",
    "taskographyv2tiny2scrub_test/problem61.pddl",
    "taskographyv3tiny10bagslots3scrub_test/problem44.pddl",
    "taskographyv4tiny5scrub_test/problem96.pddl",
    "taskographyv5tiny5bagslots5scrub_test/problem60.pddl",
]


def official(relative: str):
    path = OFFICIAL_PDDL / relative
    domain = load_domain(BUILTIN[Path(relative).parts[0][12]])
    return domain, load_problem(path, domain)


@needs_official
@pytest.mark.parametrize("relative", SAMPLE)
def test_grounder_agrees_with_fast_downwards_translator(relative):
    domain, problem = official(relative)
    assert len(ground(domain, problem).actions) == problem_stats(domain, problem)["ground operators"]


def compile_sat(out: Path, horizon: int, *extra: str, problem: Path = CARRY / "problem.pddl", domain=None):
    spec = domain or str(CARRY / "carry.yaml")
    result = run_tgc(
        "compile", spec, "--problem", problem, "--to", "sat", "--horizon", str(horizon), *extra, "--out", out
    )
    assert result.returncode == 0, result.stderr
    return (out / "problem.cnf").read_text(), (out / "varmap.json").read_text()


def test_golden_cnf_and_determinism(tmp_path):
    cnf, varmap = compile_sat(tmp_path / "a", 3, "--mutexes")
    check_golden("sat/carry-sequential-3.cnf", cnf)
    check_golden("sat/carry-sequential-3.varmap.json", varmap)
    assert (cnf, varmap) == compile_sat(tmp_path / "b", 3, "--mutexes")
    header = next(line for line in cnf.splitlines() if line.startswith("p cnf"))
    variables, clauses = map(int, header.split()[2:])
    body = [line for line in cnf.splitlines() if line and line[0] not in "cp"]
    assert len(body) == clauses and all(line.endswith(" 0") for line in body)
    assert max(abs(int(x)) for line in body for x in line.split()) <= variables == len(json.loads(varmap)["variables"])


def solve(cnf_text: str) -> list[int] | None:
    with Solver(name="glucose4", bootstrap_with=CNF(from_string=cnf_text).clauses) as solver:
        return solver.get_model() if solver.solve() else None


def decode_and_validate(tmp_path: Path, folder: Path, model: list[int], domain: str, problem: Path) -> str:
    (tmp_path / "model.txt").write_text("s SATISFIABLE\nv " + " ".join(map(str, model)) + " 0\n")
    decoded = run_tgc("sat", "decode", folder, tmp_path / "model.txt", "--out", tmp_path / "plan.txt")
    assert decoded.returncode == 0, decoded.stderr
    checked = run_tgc("validate", domain, problem, tmp_path / "plan.txt")
    assert checked.returncode == 0, checked.stdout
    return checked.stdout


def test_unsatisfiable_below_the_optimal_horizon(tmp_path):
    """carry's optimal plan has 12 steps (symk), recharge has conditional effects: the
    sequential CNF is unsatisfiable at 11 and its model at 12 decodes to a valid 12-step plan."""
    domain = load_domain(str(CARRY / "carry.yaml"))
    assert plan(domain, load_problem(CARRY / "problem.pddl", domain), "symk").length == 12
    below, _ = compile_sat(tmp_path / "below", 11)
    at, _ = compile_sat(tmp_path / "at", 12, "--mutexes")
    assert solve(below) is None
    text = decode_and_validate(tmp_path, tmp_path / "at", solve(at), str(CARRY / "carry.yaml"), CARRY / "problem.pddl")
    assert text.startswith("valid plan of 12 steps")


def test_exists_step_needs_no_more_steps(tmp_path):
    """The first satisfiable exists-step horizon is at most the sequential one, and its model,
    steps ordered in the encoding's fixed order, is a valid plan."""
    for horizon in range(1, 13):
        cnf, _ = compile_sat(tmp_path / str(horizon), horizon, "--encoding", "exists-step")
        model = solve(cnf)
        if model is not None:
            break
    assert model is not None
    decode_and_validate(tmp_path, tmp_path / str(horizon), model, str(CARRY / "carry.yaml"), CARRY / "problem.pddl")


@needs_official
@pytest.mark.parametrize("number", [40, 45, 52])
def test_sat_planner_is_optimal_on_scrubbed_rearrangement(number, tmp_path):
    """sat (sequential) returns fd-opt-lmcut's length; the CNF at one step less is unsatisfiable
    and the one at that length decodes to a valid plan of the full problem."""
    domain, full = official(f"taskographyv2tiny1_test/problem{number}.pddl")
    small = scrub(domain, full)
    reference, ours = plan(domain, small, "fd-opt-lmcut", timeout=60), plan(domain, small, "sat", timeout=60)
    assert reference.status == ours.status == "solved" and ours.length == reference.length
    (tmp_path / "small.pddl").write_text(render_problem(small))
    below, _ = compile_sat(tmp_path / "b", ours.length - 1, domain="rearrangement", problem=tmp_path / "small.pddl")
    at, _ = compile_sat(tmp_path / "a", ours.length, domain="rearrangement", problem=tmp_path / "small.pddl")
    assert solve(below) is None
    decode_and_validate(
        tmp_path,
        tmp_path / "a",
        solve(at),
        "rearrangement",
        OFFICIAL_PDDL / "taskographyv2tiny1_test" / f"problem{number}.pddl",
    )


def test_mutex_groups_are_invariants():
    """The robot is in one room; each hand holds at most one thing (balanced groups)."""
    domain = load_domain(str(CARRY / "carry.yaml"))
    grounded = ground(domain, load_problem(CARRY / "problem.pddl", domain))
    groups = {tuple(grounded.fluents[f] for f in g) for g in mutex_groups(grounded)}
    assert (("at", "rover", "base"), ("at", "rover", "hall"), ("at", "rover", "lab")) in groups
    with_mutexes, without = encode(grounded, 12, mutexes=True), encode(grounded, 12)
    assert len(with_mutexes.clauses) > len(without.clauses)


def test_bad_input_is_reported(tmp_path):
    result = run_tgc(
        "compile", CARRY / "carry.yaml", "--problem", CARRY / "problem.pddl", "--to", "sat", "--out", tmp_path
    )
    assert result.returncode == 2 and "--horizon" in result.stderr and not (tmp_path / "problem.cnf").exists()
    compile_sat(tmp_path / "c", 2)
    (tmp_path / "junk.txt").write_text("v 1 two 3 0\n")
    junk = run_tgc("sat", "decode", tmp_path / "c", tmp_path / "junk.txt")
    assert junk.returncode == 2 and "'two' is not a literal" in junk.stderr
    (tmp_path / "unsat.txt").write_text("s UNSATISFIABLE\n")
    unsat = run_tgc("sat", "decode", tmp_path / "c", tmp_path / "unsat.txt")
    assert unsat.returncode == 2 and "unsatisfiable" in unsat.stderr and "raise --horizon" in unsat.stderr
    spec = tmp_path / "or.yaml"
    spec.write_text(
        'domain: d\ntypes: [room]\npredicates:\n  at: "r: room"\n  lit: "r: room"\n'
        'actions:\n  go:\n    parameters: "a, b: room"\n'
        "    precondition: at(a) or lit(b)\n    effect: at(b) and lit(a)\n"
    )
    (tmp_path / "p.pddl").write_text(
        "(define (problem p) (:domain d) (:objects x y - room) (:init (at x)) (:goal (at y)))"
    )
    result = run_tgc(
        "compile", spec, "--problem", tmp_path / "p.pddl", "--to", "sat", "--horizon", "1", "--out", tmp_path / "o"
    )
    assert result.returncode == 2 and "or.yaml:9:19: error: the grounder needs" in result.stderr
