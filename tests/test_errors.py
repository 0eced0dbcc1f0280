"""Every kind of bad input gets one message: file:line:col, the line with a caret, a hint;
exit code 2, no traceback, nothing written to --out."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from conftest import run_tgc

GOOD_ACTION = """\
domain: d
types: [agent, room]
predicates:
  inroom: "a: agent, r: room"
actions:
  move:
    parameters: "a: agent, r1, r2: room"
    precondition: inroom(a, r1)
    effect: inroom(a, r2) and not inroom(a, r1)
"""

# (what is wrong, spec text, expected message, expected line:col, a word the hint contains)
YAML_CASES = [
    ("YAML syntax", GOOD_ACTION.replace("  move:\n", "  move\n  : x: y\n"), "YAML syntax error", None, ""),
    (
        "expression syntax",
        GOOD_ACTION.replace("inroom(a, r1)\n", "inroom(a, r1) and and\n"),
        "syntax error in formula",
        "8:37",
        "keyword",
    ),
    (
        "unknown predicate",
        GOOD_ACTION.replace("precondition: inroom(a, r1)", "precondition: inrom(a, r1)"),
        "unknown predicate 'inrom'",
        "8:19",
        "did you mean inroom?",
    ),
    (
        "unknown type",
        GOOD_ACTION.replace('"a: agent, r1, r2: room"', '"a: agnet, r1, r2: room"'),
        "unknown type 'agnet'",
        "7:21",
        "did you mean agent?",
    ),
    (
        "unknown variable",
        GOOD_ACTION.replace("effect: inroom(a, r2)", "effect: inroom(a, r3)"),
        "unknown variable or constant 'r3'",
        "9:23",
        "r1, r2",
    ),
    (
        "wrong arity",
        GOOD_ACTION.replace("precondition: inroom(a, r1)", "precondition: inroom(a)"),
        "takes 2 argument(s), got 1",
        "8:19",
        "inroom(a: agent, r: room)",
    ),
    (
        "wrong argument type",
        GOOD_ACTION.replace("precondition: inroom(a, r1)", "precondition: inroom(r1, a)"),
        "has type 'room', expected 'agent'",
        "8:26",
        "takes a agent",
    ),
    (
        "undeclared family parameter",
        GOOD_ACTION.replace('  inroom: "a: agent, r: room"\n', '  inroom: "a: agent, r: room"\n  "p{n}": "a: agent"\n'),
        "unknown name 'n' in a compile-time value",
        "5:6",
        "foreach",
    ),
    (
        "unknown key",
        GOOD_ACTION.replace("    effect:", "    efect:"),
        "unknown key 'efect'",
        "9:5",
        "did you mean effect?",
    ),
    ("duplicate key", GOOD_ACTION + "  move:\n    effect: inroom(a, r1)\n", "'move' appears twice", "10:3", "line 6"),
    (
        "python tag",
        GOOD_ACTION.replace("domain: d", "domain: !!python/object/apply:os.system [echo hi]"),
        "YAML tag 'tag:yaml.org,2002:python/object/apply:os.system' is not allowed",
        "1:9",
        "plain",
    ),
    ("keyword as a name", GOOD_ACTION.replace("  move:", "  forall:"), "unexpected 'forall'", "6:3", "keyword"),
    (
        "variable written PDDL-style",
        GOOD_ACTION.replace("inroom(a, r1)\n", "inroom(?a, r1)\n"),
        "syntax error",
        "8:26",
        "without '?'",
    ),
]


def _check(result, tmp_out: Path, message: str, where: str | None, hint: str, file_name: str):
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr
    first = result.stderr.splitlines()[0]
    assert message in first, result.stderr
    if where:
        assert first.startswith(f"{file_name}:{where}: error:"), result.stderr
    else:
        assert re.match(rf"{re.escape(file_name)}:\d+:\d+: error:", first), result.stderr
    lines = result.stderr.splitlines()
    caret = next(i for i, line in enumerate(lines) if line.strip() and set(line.strip()) == {"^"})
    column = int(first.split(":")[2])
    assert lines[caret].index("^") - 2 == column - 1, "caret under the reported column"
    assert lines[caret - 1].startswith("  ")
    assert any(line.startswith("hint: ") and hint in line for line in lines), result.stderr
    assert not tmp_out.exists()


@pytest.mark.parametrize("what,text,message,where,hint", YAML_CASES, ids=[c[0] for c in YAML_CASES])
def test_spec_errors(what, text, message, where, hint, tmp_path):
    spec = tmp_path / "spec.yaml"
    spec.write_text(text)
    out = tmp_path / "out"
    result = run_tgc("compile", "spec.yaml", "--out", "out", cwd=tmp_path)
    _check(result, out, message, where, hint, "spec.yaml")


PROBLEM = """(define (problem p) (:domain d)
  (:objects robot - agent kitchen hall - room)
  (:init (inroom robot kitchen))
  (:goal (inroom robot hall)))
"""

PDDL_CASES = [
    (
        "unbalanced parenthesis",
        PROBLEM.replace("(inroom robot kitchen))", "(inroom robot kitchen)"),
        "PDDL syntax error",
        "4:4",
        "parenthesis",
    ),
    (
        "unknown object",
        PROBLEM.replace("(inroom robot hall)", "(inroom robot hal)"),
        "unknown object or constant 'hal'",
        "4:24",
        "did you mean hall?",
    ),
    (
        "unknown predicate in problem",
        PROBLEM.replace("(:init (inroom", "(:init (inrom"),
        "unknown predicate 'inrom'",
        "3:11",
        "did you mean inroom?",
    ),
    (
        "undeclared function",
        PROBLEM.replace("(:init (inroom robot kitchen))", "(:init (= (cost) 3))"),
        "unknown function 'cost'",
        "3:14",
        "(:functions ...)",
    ),
    (
        "fractional cost",
        PROBLEM.replace("(:init (inroom robot kitchen))", "(:init (= (cost) 2.5))"),
        "the number 2.5 is not a whole number",
        "3:20",
        "non-negative integers",
    ),
    (
        "other metric",
        PROBLEM.replace("(:init (inroom robot kitchen))", "(:init) (:metric maximize (total-cost))"),
        "metric maximize (total-cost) is not supported",
        None,
        "(:metric minimize (total-cost))",
    ),
    (
        "numeric fluents",
        PROBLEM.replace("(define (problem p) (:domain d)", "(define (problem p) (:domain d) (:requirements :fluents)"),
        "requirement :fluents (numeric fluents) is not supported",
        "1:48",
        "action costs",
    ),
]


@pytest.mark.parametrize("what,text,message,where,hint", PDDL_CASES, ids=[c[0] for c in PDDL_CASES])
def test_pddl_problem_errors(what, text, message, where, hint, tmp_path):
    (tmp_path / "spec.yaml").write_text(GOOD_ACTION)
    (tmp_path / "p.pddl").write_text(text)
    out = tmp_path / "out"
    result = run_tgc("compile", "spec.yaml", "--problem", "p.pddl", "--out", "out", cwd=tmp_path)
    _check(result, out, message, where, hint, "p.pddl")


def test_malformed_pddl_domain(tmp_path):
    (tmp_path / "d.pddl").write_text(
        "(define (domain d)\n  (:predicates (p ?x))\n  (:action a :parameters (?x)\n"
        "   :precondition (and (p ?x) (q ?x))\n   :effect (not (p ?x))))\n"
    )
    out = tmp_path / "out"
    result = run_tgc("compile", "d.pddl", "--out", "out", cwd=tmp_path)
    _check(result, out, "unknown predicate 'q'", "4:31", "known: p", "d.pddl")


def test_unknown_builtin_domain(tmp_path):
    result = run_tgc("compile", "courrier", "--out", tmp_path / "out", cwd=tmp_path)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert "'courrier' is neither a built-in domain nor a file" in result.stderr
    assert "hint: did you mean courier" in result.stderr


def test_bad_param_value(tmp_path):
    result = run_tgc("compile", "courier", "--param", "max_item_slots=lots", "--out", tmp_path / "o")
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert result.stderr.startswith("--param max_item_slots:1:16: error: parameter 'max_item_slots' takes a int")
    assert not (tmp_path / "o").exists()


def test_param_on_pddl_domain(tmp_path):
    (tmp_path / "d.pddl").write_text("(define (domain d) (:predicates (p)))")
    result = run_tgc("compile", "d.pddl", "--param", "n=1", "--out", tmp_path / "o", cwd=tmp_path)
    assert result.returncode == 2 and "--param applies to YAML specs" in result.stderr


def test_a_failed_compile_leaves_existing_output_alone(tmp_path):
    out = tmp_path / "out"
    assert run_tgc("compile", "rearrangement", "--out", out).returncode == 0
    before = (out / "domain.pddl").read_text()
    (tmp_path / "bad.pddl").write_text("(define (problem p) (:domain d) (:objects x - nosuchtype))")
    result = run_tgc("compile", "rearrangement", "--problem", tmp_path / "bad.pddl", "--out", out)
    assert result.returncode == 2 and "unknown type 'nosuchtype'" in result.stderr
    assert (out / "domain.pddl").read_text() == before
    assert sorted(p.name for p in out.iterdir()) == ["domain.pddl"]
