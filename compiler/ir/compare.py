"""When two domains are the same domain: equal up to the order of their declarations and the
names of action parameters (?s and ?s1 in the same place are the same slot).

A PDDL domain file carries no scene binding or SCRUB relations; where it is one of the built-in
domains (every official Taskography file is), it takes the built-in's.
"""

from __future__ import annotations

import dataclasses

from tgc.ir import nodes as ir


def _positional(action: ir.Action) -> ir.Action:
    """The action with its parameters renamed by position, spans dropped."""
    names = {p.name: f"p{i}" for i, p in enumerate(action.parameters)}

    def rename(node):
        if isinstance(node, ir.Variable):
            return ir.Variable(names.get(node.name, node.name))
        if isinstance(node, tuple):
            return tuple(rename(n) for n in node)
        if dataclasses.is_dataclass(node):
            return dataclasses.replace(
                node, **{f.name: rename(getattr(node, f.name)) for f in dataclasses.fields(node) if f.name != "span"}
            )
        return node

    return rename(action)


def signature(domain: ir.Domain) -> tuple:
    """Types, predicates with their parameter types, and per action its parameter types,
    precondition conjuncts and effects, as sets: what makes a domain the domain it is."""

    def conjuncts(f):
        return frozenset(f.operands if isinstance(f, ir.And) else (f,))

    actions = {a.name: _positional(a) for a in domain.actions}
    return (
        frozenset((t.name, t.parent) for t in domain.types),
        frozenset((p.name, tuple(x.type for x in p.parameters)) for p in domain.predicates),
        frozenset(
            (name, tuple(p.type for p in a.parameters), conjuncts(a.precondition), frozenset(a.effects))
            for name, a in actions.items()
        ),
    )
