"""The PDDL frontend reads every construct the DSL has into the same IR."""

from __future__ import annotations

import dataclasses

import pytest

from conftest import OFFICIAL_PDDL, ROOT, needs_official
from tgc import ir
from tgc.backends.pddl import render_domain
from tgc.errors import Source, TgcError, read_source
from tgc.loading import load_domain
from tgc.passes.inline_derived import inline_derived
from tgc.pddl import grammar
from tgc.pddl.problems import read_problem
from tgc.pddl.reader import parse_domain, parse_problem

ADL = """; every construct, in mixed case as PDDL allows
(define (domain Doors)
  (:requirements :adl :derived-predicates)
  (:types room key - object  gold-key - key)
  (:constants hall - room)
  (:predicates (at ?r - room) (door ?a ?b - room) (open ?a ?b - room) (has ?k - key) (lit ?r - room)
               (safe))
  (:derived (safe) (forall (?r - room) (imply (at ?r) (lit ?r))))
  (:action Walk
    :parameters (?FROM ?to - room)
    :precondition (and (AT ?from) (not (= ?from ?to)) (or (open ?from ?to) (exists (?k - gold-key) (has ?k))))
    :effect (and (at ?to) (not (at ?from))
                 (forall (?r - room) (when (door ?to ?r) (lit ?r)))))
  (:action wait :parameters () :precondition () :effect ()))
"""


def test_reads_every_construct():
    d = parse_domain(Source("doors.pddl", ADL))
    assert d.name == "doors"
    assert [(t.name, t.parent) for t in d.types] == [("room", "object"), ("key", "object"), ("gold-key", "key")]
    assert [c.name for c in d.constants] == ["hall"]
    assert [p.name for p in d.predicates] == ["at", "door", "open", "has", "lit"]  # safe is derived
    assert d.derived[0].predicate.name == "safe" and isinstance(d.derived[0].body, ir.Forall)
    walk = d.action("walk")
    assert [p.name for p in walk.parameters] == ["from", "to"]
    f, t = ir.Variable("from"), ir.Variable("to")
    assert walk.precondition.operands[:2] == (ir.Atom("at", (f,)), ir.Not(ir.Equals(f, t)))
    assert isinstance(walk.precondition.operands[2], ir.Or)
    assert isinstance(walk.effects[2], ir.ForallEffect) and isinstance(walk.effects[2].effects[0], ir.When)
    wait = d.action("wait")
    assert wait.precondition == ir.TRUE and wait.effects == ()


def test_round_trip_of_every_construct():
    d = parse_domain(Source("doors.pddl", ADL))
    text = render_domain(d)
    assert parse_domain(Source("again", text)) == d
    assert (
        "(:requirements :strips :typing :disjunctive-preconditions :equality :existential-preconditions "
        ":universal-preconditions :conditional-effects :derived-predicates)"
    ) in text


def test_dsl_and_pddl_give_the_same_ir():
    spec = load_domain(str(ROOT / "examples" / "authoring" / "carry.yaml"))
    assert parse_domain(Source("carry.pddl", render_domain(spec))) == spec


def test_problem_with_untyped_objects_and_constants():
    d = parse_domain(Source("doors.pddl", ADL))
    p = parse_problem(
        Source(
            "p.pddl",
            "(define (problem P) (:domain doors) (:objects kitchen - room k - gold-key)"
            " (:init (AT hall) (door hall kitchen)) (:goal (and (at kitchen) (safe))))",
        ),
        d,
    )
    assert p.init[0] == ir.Atom("at", (ir.Constant("hall"),))
    assert [o.type for o in p.objects] == ["room", "gold-key"]


def test_recursive_derived_predicates_cannot_be_inlined():
    text = ADL.replace(
        "(:derived (safe) (forall (?r - room) (imply (at ?r) (lit ?r))))",
        "(:derived (reach ?a ?b - room) (or (door ?a ?b) (exists (?c - room) (and (door ?a ?c) (reach ?c ?b)))))",
    ).replace("(safe))", "(reach ?a ?b - room))")
    d = parse_domain(Source("reach.pddl", text))
    with pytest.raises(TgcError, match=r"derived predicate 'reach' is recursive \(reach -> reach\)"):
        inline_derived(d)


def test_inlining_renames_bound_variables():
    d = parse_domain(
        Source(
            "doors.pddl",
            ADL.replace(
                "(:action wait :parameters () :precondition ()",
                "(:action wait :parameters (?r - room) :precondition (safe)",
            ),
        )
    )
    inlined, _ = inline_derived(d)
    body = inlined.action("wait").precondition
    assert isinstance(body, ir.Forall) and body.variables[0].name != "r"
    assert not inlined.derived


def _with_spans(node):
    """`node` as nested tuples, spans (line, column, length) included: IR equality leaves them out."""
    if dataclasses.is_dataclass(node) and not isinstance(node, type):
        return (type(node).__name__, *(_with_spans(getattr(node, f.name)) for f in dataclasses.fields(node)))
    if isinstance(node, (tuple, list)):
        return tuple(_with_spans(x) for x in node)
    return node.name if isinstance(node, Source) else node


@needs_official
def test_fast_problem_reader_gives_the_grammars_ir():
    """Every 20th shared problem: the fast reader's IR is the grammar's, spans included."""
    paths = sorted(OFFICIAL_PDDL.glob("*/problem*.pddl"))[::20]
    assert len(paths) > 100
    for path in paths:
        source = read_source(path)
        fast = read_problem(source)
        assert fast is not None, path
        assert _with_spans(fast) == _with_spans(grammar.parse(source)), path


def test_fast_problem_reader_gives_the_grammars_ir_on_the_projects_own_problems():
    """Every problem file of the repository the fast reader reads (action costs' function values
    and metric included) gives the grammar's IR, spans included."""
    paths = [p for p in sorted(ROOT.glob("[et]*/**/*.pddl")) if "domain" not in p.name and "(problem" in p.read_text()]
    read = 0
    for path in paths:
        source = read_source(path)
        fast = read_problem(source)
        if fast is not None:
            read += 1
            assert _with_spans(fast) == _with_spans(grammar.parse(source)), path
    costs = read_problem(read_source(ROOT / "tests" / "data" / "costs" / "roads-problem.pddl"))
    assert costs is not None and costs.metric and len(costs.function_values) == 3
    assert read > 20


@pytest.mark.parametrize(
    "text",
    [
        "(define (problem p) (:domain d) (:init (= (f a) 1.5)) (:goal (at a)))",
        "(define (problem p) (:domain d) (:init (= (f a) -1)) (:goal (at a)))",
        "(define (problem p) (:domain d) (:init (= (f ?x) 1)) (:goal (at a)))",
        "(define (problem p) (:domain d) (:init (= (and a) 1)) (:goal (at a)))",
        "(define (problem p) (:domain d) (:init (= (f a) \u0663)) (:goal (at a)))",  # an Arabic-Indic 3
        "(define (problem p) (:domain d) (:init (increase a)) (:goal (at a)))",
        "(define (problem p) (:domain d) (:init (at a)) (:goal (when a)))",
        "(define (problem p) (:domain d) (:goal (at a)) (:metric maximize (total-cost)))",
        "(define (problem p) (:domain d) (:goal (at a)) (:metric minimize (f a)))",
        "(define (problem p) (:domain d) (:objects a) (:init (at a)) (:goal (forall (?x) (at ?x))))",
        "(define (problem p) (:domain d) (:init (= a a)) (:goal (at a)))",
        "(define (problem p) (:domain d) (:objects a - (either t u)) (:goal (at a)))",
        "(define (problem p) (:domain d) (:init (at a)) (:goal (and (at a) (or (at a) (at b)))))",
        "(define (problem p) (:domain d) (:init (at a) (:goal (at a)))",
        "(define (domain d) (:predicates (at ?x)))",
    ],
)
def test_fast_problem_reader_declines_the_unusual(text):
    """Function values that are no whole number or no function of objects, a metric tgc does
    not plan with, quantifiers, equality, either types, disjunction, a syntax error, a domain:
    the grammar reads these (and reports the error with its position)."""
    assert read_problem(Source("p.pddl", text)) is None


def test_syntax_errors_in_problems_keep_their_position():
    domain = parse_domain(Source("doors.pddl", ADL))
    with pytest.raises(TgcError) as error:
        parse_problem(
            Source("p.pddl", "(define (problem p) (:domain doors)\n  (:init (at hall) (:goal (at hall)))"), domain
        )
    assert str(error.value).startswith("p.pddl:2:21: error: PDDL syntax error: unexpected ':goal'")
