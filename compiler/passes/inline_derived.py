"""Inline derived predicates: replace each use by its definition.

For backends without axioms (unified-planning). Exact for non-recursive derived predicates;
recursive ones are reported, since no finite unfolding is equivalent.
"""

from __future__ import annotations

import dataclasses
import itertools

from tgc.errors import TgcError
from tgc.ir import (
    Action,
    And,
    Atom,
    DerivedPredicate,
    Domain,
    Effect,
    Equals,
    Exists,
    Forall,
    ForallEffect,
    Formula,
    Imply,
    Literal,
    Not,
    Or,
    Problem,
    Term,
    TypedName,
    Variable,
    When,
    walk,
)

_fresh = itertools.count()


def _rename(term: Term, mapping: dict[str, Term]) -> Term:
    return mapping.get(term.name, term) if isinstance(term, Variable) else term


def _expand(f: Formula, mapping: dict[str, Term], definitions: dict[str, DerivedPredicate]) -> Formula:
    """`f` with variables renamed by `mapping` and derived atoms replaced by their bodies."""
    if isinstance(f, Atom):
        args = tuple(_rename(a, mapping) for a in f.args)
        axiom = definitions.get(f.predicate)
        if axiom is None:
            return Atom(f.predicate, args, f.span)
        inner = {p.name: a for p, a in zip(axiom.predicate.parameters, args)}
        return _expand(axiom.body, inner, definitions)
    if isinstance(f, Equals):
        return Equals(_rename(f.left, mapping), _rename(f.right, mapping), f.span)
    if isinstance(f, Not):
        return Not(_expand(f.operand, mapping, definitions), f.span)
    if isinstance(f, (And, Or)):
        return type(f)(tuple(_expand(o, mapping, definitions) for o in f.operands), f.span)
    if isinstance(f, Imply):
        return Imply(_expand(f.condition, mapping, definitions), _expand(f.consequence, mapping, definitions), f.span)
    if isinstance(f, (Exists, Forall)):
        # fresh names, so a definition's bound variables never capture the caller's
        fresh = tuple(TypedName(f"{v.name}_{next(_fresh)}", v.type, v.span) for v in f.variables)
        inner = {**mapping, **{v.name: Variable(n.name) for v, n in zip(f.variables, fresh)}}
        return type(f)(fresh, _expand(f.body, inner, definitions), f.span)
    raise TypeError(f"not a formula: {f!r}")


def _effects(effects: tuple[Effect, ...], definitions: dict[str, DerivedPredicate]) -> tuple[Effect, ...]:
    out = []
    for e in effects:
        if isinstance(e, When):
            out.append(When(_expand(e.condition, {}, definitions), _effects(e.effects, definitions), e.span))
        elif isinstance(e, ForallEffect):
            out.append(ForallEffect(e.variables, _effects(e.effects, definitions), e.span))
        else:
            assert isinstance(e, Literal)
            out.append(e)
    return tuple(out)


def _check_not_recursive(definitions: dict[str, DerivedPredicate]) -> None:
    graph = {name: {f.predicate for f in walk(axiom.body) if isinstance(f, Atom) and f.predicate in definitions}
             for name, axiom in definitions.items()}
    state: dict[str, int] = {}

    def visit(name: str, path: list[str]) -> None:
        if state.get(name) == 2:
            return
        if state.get(name) == 1:
            cycle = path[path.index(name):] + [name]
            raise TgcError(f"derived predicate '{name}' is recursive ({' -> '.join(cycle)})",
                           definitions[name].span, "this backend has no axioms, so only non-recursive "
                           "derived predicates can be compiled for it; use the PDDL backend")
        state[name] = 1
        for used in sorted(graph[name]):
            visit(used, path + [name])
        state[name] = 2

    for name in definitions:
        visit(name, [])


def inline_derived(domain: Domain, problem: Problem | None = None) -> tuple[Domain, Problem | None]:
    if not domain.derived:
        return domain, problem
    definitions = {d.predicate.name: d for d in domain.derived}
    _check_not_recursive(definitions)
    actions = tuple(
        Action(a.name, a.parameters, _expand(a.precondition, {}, definitions), _effects(a.effects, definitions), a.span)
        for a in domain.actions)
    domain = dataclasses.replace(domain, actions=actions, derived=())
    if problem is not None:
        problem = dataclasses.replace(problem, goal=_expand(problem.goal, {}, definitions))
    return domain, problem
