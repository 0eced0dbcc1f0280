"""`(either t1 t2 ...)` types, as Fast Downward's translator reads them: compiled away when a
PDDL domain is read, so the IR keeps one type per name.

A parameter, quantified variable or predicate argument of type `(either a b)` gets the nearest
type both lie below (`object` at the top), and where the choice matters — an action's
parameter, a quantifier's variable, a derived predicate's argument — a static derived predicate
`either-a-b(?x)`, true of the objects of a or b, says which objects it ranges over:

    (:derived (either-a-b ?x - object) (or (exists (?y - a) (= ?x ?y)) (exists (?y - b) (= ?x ?y))))

Plans are unchanged: no action is renamed, none split.
"""

from __future__ import annotations

import dataclasses

from tgc import ir

PREFIX = "either-"


def either_name(types: list[str]) -> str:
    """The synthetic type name the reader gives `(either ...)`: also the derived predicate's."""
    return PREFIX + "-".join(sorted(dict.fromkeys(types)))


def compile_either(domain: ir.Domain, eithers: dict[str, tuple[str, ...]]) -> ir.Domain:
    """`domain` with every `either` type (`eithers`: synthetic name → its types) compiled away."""
    if not eithers:
        return domain
    hierarchy = ir.TypeHierarchy(dataclasses.replace(domain, types=domain.types))
    common = {name: _common_supertype(hierarchy, members) for name, members in eithers.items()}
    used: set[str] = set()

    def typed(v: ir.TypedName) -> ir.TypedName:
        return dataclasses.replace(v, type=common[v.type]) if v.type in eithers else v

    def guard(variables) -> list[ir.Formula]:
        out = []
        for v in variables:
            if v.type in eithers:
                used.add(v.type)
                out.append(ir.Atom(v.type, (ir.Variable(v.name),), v.span))
        return out

    def formula(f: ir.Formula) -> ir.Formula:
        if isinstance(f, (ir.Exists, ir.Forall)):
            body, guards = formula(f.body), guard(f.variables)
            variables = tuple(typed(v) for v in f.variables)
            if not guards:
                return dataclasses.replace(f, variables=variables, body=body)
            condition = ir.combine(ir.And, guards)
            body = ir.combine(ir.And, [condition, body]) if isinstance(f, ir.Exists) else ir.Imply(condition, body)
            return dataclasses.replace(f, variables=variables, body=body)
        if isinstance(f, ir.Not):
            return dataclasses.replace(f, operand=formula(f.operand))
        if isinstance(f, (ir.And, ir.Or)):
            return dataclasses.replace(f, operands=tuple(formula(o) for o in f.operands))
        if isinstance(f, ir.Imply):
            return dataclasses.replace(f, condition=formula(f.condition), consequence=formula(f.consequence))
        return f

    def effect(e: ir.Effect) -> ir.Effect:
        if isinstance(e, ir.When):
            return dataclasses.replace(e, condition=formula(e.condition), effects=tuple(map(effect, e.effects)))
        if isinstance(e, ir.ForallEffect):
            inner, guards = tuple(map(effect, e.effects)), guard(e.variables)
            if guards:
                inner = (ir.When(ir.combine(ir.And, guards), inner, e.span),)
            return dataclasses.replace(e, variables=tuple(typed(v) for v in e.variables), effects=inner)
        return e

    actions = tuple(
        dataclasses.replace(
            a,
            parameters=tuple(typed(p) for p in a.parameters),
            precondition=ir.combine(ir.And, [*guard(a.parameters), formula(a.precondition)], a.precondition.span),
            effects=tuple(map(effect, a.effects)),
        )
        for a in domain.actions
    )
    derived = tuple(
        dataclasses.replace(
            d,
            predicate=dataclasses.replace(d.predicate, parameters=tuple(typed(p) for p in d.predicate.parameters)),
            body=ir.combine(ir.And, [*guard(d.predicate.parameters), formula(d.body)]),
        )
        for d in domain.derived
    )
    predicates = tuple(
        dataclasses.replace(p, parameters=tuple(typed(v) for v in p.parameters)) for p in domain.predicates
    )
    functions = tuple(
        dataclasses.replace(f, parameters=tuple(typed(v) for v in f.parameters)) for f in domain.functions
    )
    members = tuple(_membership(name, eithers[name], common[name]) for name in sorted(used))
    return dataclasses.replace(
        domain, predicates=predicates, functions=functions, actions=actions, derived=members + derived
    )


def _common_supertype(hierarchy: ir.TypeHierarchy, types: tuple[str, ...]) -> str:
    """The nearest type every one of `types` lies below (or is)."""
    shared = None
    for t in types:
        line = list(hierarchy.ancestors(t))
        shared = line if shared is None else [a for a in shared if a in line]
    return shared[0] if shared else ir.OBJECT


def _membership(name: str, types: tuple[str, ...], common: str) -> ir.DerivedPredicate:
    """`name(?x)`: ?x is an object of one of `types`."""
    x = ir.Variable("x")
    cases = [ir.Exists((ir.TypedName("y", t),), ir.Equals(x, ir.Variable("y"))) for t in types]
    return ir.DerivedPredicate(ir.Predicate(name, (ir.TypedName("x", common),)), ir.combine(ir.Or, cases))
