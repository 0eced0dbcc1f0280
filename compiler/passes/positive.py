"""Compile negation and equality away, for planners that read STRIPS only (pyperplan), or
equality alone, for one that reads negative literals but not equality (LAPKT).

Formulas go to negation normal form; each negated atom `not p(x)` becomes `tgc_not_p(x)`, a
predicate the actions keep equal to the complement of p and the initial state sets for every
tuple p does not hold for. Equality becomes the static `tgc_same(x, y)`, set for the objects of
the types it compares. The compiled problem has exactly the plans of the original.
"""

from __future__ import annotations

import dataclasses
import itertools

from tgc import ir
from tgc.passes.inline_derived import inline_derived

SAME = "tgc_same"


def negated_name(predicate: str) -> str:
    return f"tgc_not_{predicate}"


def nnf(f: ir.Formula, negate: bool = False) -> ir.Formula:
    """`f` (or `not f`) with negation on atoms and equalities only."""
    if isinstance(f, (ir.Atom, ir.Equals)):
        return ir.Not(f) if negate else f
    if isinstance(f, ir.Not):
        return nnf(f.operand, not negate)
    if isinstance(f, ir.Imply):
        return nnf(ir.Or((ir.Not(f.condition), f.consequence)), negate)
    if isinstance(f, (ir.And, ir.Or)):
        kind = (ir.Or if isinstance(f, ir.And) else ir.And) if negate else type(f)
        return ir.combine(kind, [nnf(o, negate) for o in f.operands])
    flipped = (ir.Forall if isinstance(f, ir.Exists) else ir.Exists) if negate else type(f)
    return flipped(f.variables, nnf(f.body, negate))


def _rewrite(f: ir.Formula, keep_negation: bool = False) -> ir.Formula:
    """An NNF formula with `x == y` → tgc_same(x, y) and, but with `keep_negation`, `not p(...)` →
    tgc_not_p(...)."""
    if isinstance(f, ir.Equals):
        return ir.Atom(SAME, (f.left, f.right))
    if isinstance(f, ir.Not):
        inner = _rewrite(f.operand, keep_negation)
        if keep_negation and inner.predicate != SAME:
            return ir.Not(inner, f.span)
        return ir.Atom(negated_name(inner.predicate), inner.args)
    if isinstance(f, (ir.And, ir.Or)):
        return ir.combine(type(f), [_rewrite(o, keep_negation) for o in f.operands])
    if isinstance(f, (ir.Exists, ir.Forall)):
        return type(f)(f.variables, _rewrite(f.body, keep_negation))
    return f


def _effects(effects, negated: set[str], keep_negation: bool):
    out = []
    for e in effects:
        if isinstance(e, ir.Literal):
            out.append(e)
            if e.atom.predicate in negated:
                out.append(ir.Literal(ir.Atom(negated_name(e.atom.predicate), e.atom.args), not e.negated))
        elif isinstance(e, ir.When):
            out.append(ir.When(_rewrite(nnf(e.condition), keep_negation), _effects(e.effects, negated, keep_negation)))
        else:
            out.append(ir.ForallEffect(e.variables, _effects(e.effects, negated, keep_negation)))
    return tuple(out)


def _compared_types(domain: ir.Domain, problem: ir.Problem) -> set[str]:
    """The types of the terms that equalities compare (a variable's declared type)."""
    found = set()
    kinds = {c.name: c.type for c in (*domain.constants, *problem.objects)}
    scopes = [({p.name: p.type for p in a.parameters}, a.precondition) for a in domain.actions]
    scopes.append(({}, problem.goal))
    for variables, formula in scopes:
        for node in ir.walk(formula):
            if isinstance(node, (ir.Exists, ir.Forall)):
                variables = {**variables, **{v.name: v.type for v in node.variables}}
            if isinstance(node, ir.Equals):
                for t in (node.left, node.right):
                    found.add(
                        variables.get(t.name, ir.OBJECT) if isinstance(t, ir.Variable) else kinds.get(t.name, ir.OBJECT)
                    )
    return found


def positive(domain: ir.Domain, problem: ir.Problem, keep_negation: bool = False) -> tuple[ir.Domain, ir.Problem]:
    """Domain and problem without equality in conditions and, but with `keep_negation`, without
    negation (derived predicates are inlined first)."""
    domain, problem = inline_derived(domain, problem)
    conditions = [nnf(a.precondition) for a in domain.actions] + [nnf(problem.goal)]
    conditions += [
        nnf(e.condition) for a in domain.actions for e in ir.walk_effects(a.effects) if isinstance(e, ir.When)
    ]
    nodes = [n for c in conditions for n in ir.walk(c)]
    negated = {
        n.operand.predicate
        for n in nodes
        if not keep_negation and isinstance(n, ir.Not) and isinstance(n.operand, ir.Atom)
    }
    uses_equality = any(isinstance(n, ir.Equals) for n in nodes)
    types = ir.TypeHierarchy(domain)
    objects = [*domain.constants, *problem.objects]

    def of_type(t: str) -> list[str]:
        return [o.name for o in objects if types.is_subtype(o.type, t)]

    predicates = list(domain.predicates)
    init = list(problem.init)
    if uses_equality:  # tgc_same and its complement, over the objects of the types compared
        compared = sorted(
            {o.name for t in _compared_types(domain, problem) for o in objects if types.is_subtype(o.type, t)}
        )
        predicates.append(ir.Predicate(SAME, (ir.TypedName("x"), ir.TypedName("y"))))
        predicates.append(ir.Predicate(negated_name(SAME), (ir.TypedName("x"), ir.TypedName("y"))))
        init += [ir.Atom(SAME, (ir.Constant(o), ir.Constant(o))) for o in compared]
        init += [
            ir.Atom(negated_name(SAME), (ir.Constant(a), ir.Constant(b)))
            for a, b in itertools.permutations(compared, 2)
        ]
    true = {(f.predicate, tuple(a.name for a in f.args)) for f in problem.init}
    for p in domain.predicates:
        if p.name in negated:
            predicates.append(ir.Predicate(negated_name(p.name), p.parameters))
            for args in itertools.product(*(of_type(x.type) for x in p.parameters)):
                if (p.name, args) not in true:
                    init.append(ir.Atom(negated_name(p.name), tuple(ir.Constant(a) for a in args)))
    actions = tuple(
        dataclasses.replace(
            a,
            precondition=_rewrite(nnf(a.precondition), keep_negation),
            effects=_effects(a.effects, negated, keep_negation),
        )
        for a in domain.actions
    )
    domain = dataclasses.replace(domain, predicates=tuple(predicates), actions=actions)
    problem = dataclasses.replace(problem, init=tuple(init), goal=_rewrite(nnf(problem.goal), keep_negation))
    return domain, problem
