"""Inline derived predicates: replace each use by its definition.

For backends without axioms (unified-planning). Exact for non-recursive derived predicates;
recursive ones are reported, since no finite unfolding is equivalent.
"""

from __future__ import annotations

import dataclasses
import itertools

from tgc import ir
from tgc.errors import TgcError

_fresh = itertools.count()


def _rename(term: ir.Term, mapping: dict[str, ir.Term]) -> ir.Term:
    return mapping.get(term.name, term) if isinstance(term, ir.Variable) else term


def _expand(f: ir.Formula, mapping: dict[str, ir.Term], definitions: dict[str, ir.DerivedPredicate]) -> ir.Formula:
    """`f` with variables renamed by `mapping` and derived atoms replaced by their bodies."""
    if isinstance(f, ir.Atom):
        args = tuple(_rename(a, mapping) for a in f.args)
        axiom = definitions.get(f.predicate)
        if axiom is None:
            return ir.Atom(f.predicate, args, f.span)
        inner = {p.name: a for p, a in zip(axiom.predicate.parameters, args)}
        return _expand(axiom.body, inner, definitions)
    if isinstance(f, ir.Equals):
        return ir.Equals(_rename(f.left, mapping), _rename(f.right, mapping), f.span)
    if isinstance(f, ir.Not):
        return ir.Not(_expand(f.operand, mapping, definitions), f.span)
    if isinstance(f, (ir.And, ir.Or)):
        return type(f)(tuple(_expand(o, mapping, definitions) for o in f.operands), f.span)
    if isinstance(f, ir.Imply):
        return ir.Imply(
            _expand(f.condition, mapping, definitions), _expand(f.consequence, mapping, definitions), f.span
        )
    if isinstance(f, (ir.Exists, ir.Forall)):
        # fresh names, so a definition's bound variables never capture the caller's
        fresh = tuple(ir.TypedName(f"{v.name}_{next(_fresh)}", v.type, v.span) for v in f.variables)
        inner = {**mapping, **{v.name: ir.Variable(n.name) for v, n in zip(f.variables, fresh)}}
        return type(f)(fresh, _expand(f.body, inner, definitions), f.span)
    raise TypeError(f"not a formula: {f!r}")


def _effects(effects: tuple[ir.Effect, ...], definitions: dict[str, ir.DerivedPredicate]) -> tuple[ir.Effect, ...]:
    out = []
    for e in effects:
        if isinstance(e, ir.When):
            out.append(ir.When(_expand(e.condition, {}, definitions), _effects(e.effects, definitions), e.span))
        elif isinstance(e, ir.ForallEffect):
            out.append(ir.ForallEffect(e.variables, _effects(e.effects, definitions), e.span))
        else:
            assert isinstance(e, ir.Literal)
            out.append(e)
    return tuple(out)


def _check_not_recursive(definitions: dict[str, ir.DerivedPredicate]) -> None:
    graph = {
        name: {f.predicate for f in ir.walk(axiom.body) if isinstance(f, ir.Atom) and f.predicate in definitions}
        for name, axiom in definitions.items()
    }
    state: dict[str, int] = {}

    def visit(name: str, path: list[str]) -> None:
        if state.get(name) == 2:
            return
        if state.get(name) == 1:
            cycle = path[path.index(name) :] + [name]
            raise TgcError(
                f"derived predicate '{name}' is recursive ({' -> '.join(cycle)})",
                definitions[name].span,
                "this backend has no axioms, so only non-recursive "
                "derived predicates can be compiled for it; use the PDDL backend",
            )
        state[name] = 1
        for used in sorted(graph[name]):
            visit(used, path + [name])
        state[name] = 2

    for name in definitions:
        visit(name, [])


def inline_derived(domain: ir.Domain, problem: ir.Problem | None = None) -> tuple[ir.Domain, ir.Problem | None]:
    if not domain.derived:
        return domain, problem
    definitions = {d.predicate.name: d for d in domain.derived}
    _check_not_recursive(definitions)
    actions = tuple(
        dataclasses.replace(
            a, precondition=_expand(a.precondition, {}, definitions), effects=_effects(a.effects, definitions)
        )
        for a in domain.actions
    )
    domain = dataclasses.replace(domain, actions=actions, derived=())
    if problem is not None:
        problem = dataclasses.replace(problem, goal=_expand(problem.goal, {}, definitions))
    return domain, problem
