"""The YAML domain DSL: every construct of the expression language, families and extends."""

from __future__ import annotations

import pytest

from tgc.backends.pddl import render_domain
from tgc.dsl.spec import read_domain_spec
from tgc.errors import Source, TgcError
from tgc.ir import (
    And,
    Atom,
    Constant,
    DerivedPredicate,
    Equals,
    Exists,
    Forall,
    ForallEffect,
    Imply,
    Literal,
    Not,
    Or,
    Variable,
    When,
)
from tgc.loading import load_domain

SPEC = """\
domain: demo
parameters:
  n_arms: {default: 2, min: 1}
types:
  thing:
  box: thing
  robot:
constants:
  home: box
predicates:
  at: "r: robot, b: box"
  inside: "t: thing, b: box"
  "free{k}": {parameters: "r: robot", foreach: for k in 1..n_arms}
  big: "t: thing"
derived:
  occupied:
    parameters: "b: box"
    body: "exists(t: thing): inside(t, b)"
actions:
  move:
    parameters: "r: robot, from, to: box"
    precondition: at(r, from) and from != to and (big(from) or not occupied(to)) and (big(to) implies at(r, home))
    effect: |
      at(r, to) and not at(r, from)
      and when big(to): (forall(t: thing): when inside(t, from): inside(t, to) and not inside(t, from))
  "grab{k}":
    foreach: for k in 1..n_arms
    parameters: "r: robot, t: thing"
    precondition:
      - free{k}(r)
      - all(free{j}(r) for j in 1..k)
      - "forall(b: box): inside(t, b) -> at(r, b)"
    effect: not free{k}(r)
"""


def demo(params=None):
    return read_domain_spec(Source("demo.yaml", SPEC), params or {})


def test_types_constants_predicates():
    d = demo()
    assert [(t.name, t.parent) for t in d.types] == [("thing", "object"), ("box", "thing"), ("robot", "object")]
    assert [(c.name, c.type) for c in d.constants] == [("home", "box")]
    assert [p.name for p in d.predicates] == ["at", "inside", "free1", "free2", "big"]
    assert [p.type for p in d.predicate("at").parameters] == ["robot", "box"]


def test_expression_constructs():
    move = demo().action("move")
    r, frm, to, t = Variable("r"), Variable("from"), Variable("to"), Variable("t")
    assert move.precondition == And(
        (
            Atom("at", (r, frm)),
            Not(Equals(frm, to)),
            Or((Atom("big", (frm,)), Not(Atom("occupied", (to,))))),
            Imply(Atom("big", (to,)), Atom("at", (r, Constant("home")))),
        )
    )
    assert move.effects == (
        Literal(Atom("at", (r, to))),
        Literal(Atom("at", (r, frm)), negated=True),
        When(
            Atom("big", (to,)),
            (
                ForallEffect(
                    (move.effects[2].effects[0].variables[0],),
                    (
                        When(
                            Atom("inside", (t, frm)),
                            (Literal(Atom("inside", (t, to))), Literal(Atom("inside", (t, frm)), True)),
                        ),
                    ),
                ),
            ),
        ),
    )
    assert move.effects[2].effects[0].variables[0].type == "thing"


def test_derived_predicate():
    (occupied,) = demo().derived
    assert isinstance(occupied, DerivedPredicate)
    assert occupied.body == Exists(occupied.body.variables, Atom("inside", (Variable("t"), Variable("b"))))


def test_family_parameter_and_foreach():
    assert [a.name for a in demo().actions] == ["move", "grab1", "grab2"]
    three = demo({"n_arms": "3"})
    assert [a.name for a in three.actions] == ["move", "grab1", "grab2", "grab3"]
    grab3 = three.action("grab3")
    free = [Atom(f"free{j}", (Variable("r"),)) for j in (1, 2, 3)]
    # free3(r), then all(free{j}(r) for j in 1..3) merged into the same conjunction
    assert grab3.precondition.operands[:4] == (free[2], *free)
    assert isinstance(grab3.precondition.operands[4], Forall)


def test_parameter_bounds_and_types():
    with pytest.raises(TgcError, match="outside 1..None"):
        demo({"n_arms": "0"})
    with pytest.raises(TgcError, match="takes a int"):
        demo({"n_arms": "many"})
    with pytest.raises(TgcError, match="no parameter 'n_armz'") as err:
        demo({"n_armz": "2"})
    assert "did you mean n_arms?" in err.value.render()


def test_compiled_pddl_requirements():
    text = render_domain(demo())
    assert (
        "(:requirements :strips :typing :negative-preconditions :disjunctive-preconditions :equality "
        ":existential-preconditions :universal-preconditions :conditional-effects :derived-predicates)" in text
    )
    assert "(:derived (occupied ?b - box)" in text


def test_courier_family_gives_official_names_for_three_slots():
    names = [a.name for a in load_domain("courier").actions]
    for n in ("one", "two", "three"):
        assert f"stowinbag{n}slot" in names and f"retrievefrombag{n}slot" in names
    assert "stowinbagfourslot" not in names


def test_courier_family_grows():
    d = load_domain("courier", {"max_item_slots": "4", "item_sizes": "[small, medium, large, huge]"})
    four = d.action("stowinbagfourslot")
    assert [p.name for p in four.parameters] == ["a", "i", "s1", "s2", "s3", "s4"]
    distinct = [o for o in four.precondition.operands if isinstance(o, Not) and isinstance(o.operand, Equals)]
    assert len(distinct) == 6  # every pair of the four slots
    assert d.predicate("hugeitem") is not None


def test_courier_family_needs_size_names():
    with pytest.raises(TgcError, match="out of range") as err:
        load_domain("courier", {"max_item_slots": "4"})
    assert "--param" in err.value.hint


def test_extends_overrides_in_place():
    lifted = load_domain("lifted-rearrangement")
    put = lifted.action("putiteminreceptacle")
    assert [p.name for p in put.parameters] == ["a", "i", "ic", "r", "rc", "l"]
    assert [a.name for a in lifted.actions] == [a.name for a in load_domain("rearrangement").actions]


def test_multiple_extends():
    both = load_domain("lifted-courier")
    assert both.action("stowinbagtwoslot") is not None
    assert [p.name for p in both.action("pickupiteminreceptacle").parameters] == ["a", "i", "ic", "r", "rc", "l"]
