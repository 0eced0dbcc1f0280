"""The five built-in specs have the official Taskography domains' names and semantics.

Compared as sets (of predicates with their parameter types, and per action of parameter
types, precondition conjuncts and effects), since the order of declarations carries no
meaning; the official files are read with tgc's own PDDL frontend.
"""

from __future__ import annotations

import dataclasses

import pytest

from conftest import OFFICIAL_DOMAINS, OFFICIAL_PDDL, needs_official
from tgc.errors import read_source
from tgc.ir import Action, And, Domain, Variable
from tgc.loading import load_domain
from tgc.pddl.reader import parse_domain

VERSIONS = {1: "flat-rearrangement", 2: "rearrangement", 3: "courier", 4: "lifted-rearrangement", 5: "lifted-courier"}


def positional(action: Action) -> Action:
    """The action with its parameters renamed by position (?s and ?s1 are the same slot)."""
    names = {p.name: f"p{i}" for i, p in enumerate(action.parameters)}

    def rename(node):
        if isinstance(node, Variable):
            return Variable(names.get(node.name, node.name))
        if isinstance(node, tuple):
            return tuple(rename(n) for n in node)
        if dataclasses.is_dataclass(node):
            return dataclasses.replace(
                node, **{f.name: rename(getattr(node, f.name)) for f in dataclasses.fields(node) if f.name != "span"}
            )
        return node

    return rename(action)


def signature(domain: Domain):
    def conjuncts(f):
        return frozenset(f.operands if isinstance(f, And) else (f,))

    actions = {a.name: positional(a) for a in domain.actions}
    return (
        frozenset((t.name, t.parent) for t in domain.types),
        frozenset((p.name, tuple(x.type for x in p.parameters)) for p in domain.predicates),
        {
            name: (tuple(p.type for p in a.parameters), conjuncts(a.precondition), frozenset(a.effects))
            for name, a in actions.items()
        },
    )


@needs_official
@pytest.mark.parametrize("version", sorted(VERSIONS))
def test_same_as_original_domain_file(version):
    official = parse_domain(read_source(OFFICIAL_DOMAINS / f"taskographyv{version}.pddl"))
    assert signature(load_domain(VERSIONS[version])) == signature(official)


@needs_official
@pytest.mark.parametrize(
    "path", sorted(OFFICIAL_PDDL.glob("*.pddl")) if OFFICIAL_PDDL.is_dir() else [], ids=lambda p: p.stem
)
def test_same_as_every_benchmark_domain_file(path):
    version = int(path.stem[len("taskographyv")])
    assert signature(load_domain(VERSIONS[version])) == signature(parse_domain(read_source(path)))
