"""SCRUB (Agia et al., CoRL 2021, Sec. 5, Algorithm 1): sparsify a problem for its goal.

Start from the goal's objects and the objects of the `keep` types (the agent, the bag slots);
close over the declared relations, from a kept object to its ancestors (`follow`:
item → location → place → room) and from a kept ancestor to what entering it needs
(`follow_back`: a room's door place, a place's centre location, a goal class's instances);
like the authors, keep every room of the room graph (`connectivity`) so any path stays
possible. Objects outside the closure and the facts that mention them are dropped; a plan of
the result is a plan of the full problem. Which predicates play which role is declared in the
domain spec (`scrub:`), so the pass serves any domain that declares them.
"""

from __future__ import annotations

import dataclasses
from collections import defaultdict

from tgc import ir
from tgc.errors import TgcError, did_you_mean


def check_scrub_relations(domain: ir.Domain, entries) -> None:
    """Every declared name is a binary predicate (or, for `keep`, a type) of the domain."""
    types = ir.TypeHierarchy(domain)
    for key, items in entries.items():
        for node, _ in items:
            name = node.text("a name")
            if key == "keep":
                types.require(name, node.span)
                continue
            predicate = domain.predicate(name)
            if predicate is None:
                raise node.error(
                    f"unknown predicate '{name}' in scrub.{key}",
                    did_you_mean(name, [p.name for p in domain.predicates]),
                )
            if predicate.arity != 2:
                raise node.error(f"scrub.{key} takes binary predicates; '{name}' has {predicate.arity} argument(s)")


def _relations(domain: ir.Domain) -> ir.ScrubRelations:
    if domain.relations is None:
        raise TgcError(
            f"domain '{domain.name}' does not declare the relations SCRUB follows",
            hint="add a 'scrub:' section (keep, follow, follow_back, connectivity) to its spec",
        )
    return domain.relations


def scrub(domain: ir.Domain, problem: ir.Problem) -> ir.Problem:
    """The authors' SCRUB of `problem`."""
    relations = _relations(domain)
    types = ir.TypeHierarchy(domain)
    kept = {a.name for f in ir.walk(problem.goal) if isinstance(f, ir.Atom) for a in f.args}
    kept |= {o.name for o in problem.objects if any(types.is_subtype(o.type, t) for t in relations.keep)}
    forward: dict[str, list[str]] = defaultdict(list)
    backward: dict[str, list[str]] = defaultdict(list)
    for fact in problem.init:
        a, b = (t.name for t in fact.args) if len(fact.args) == 2 else (None, None)
        if fact.predicate in relations.follow:
            forward[a].append(b)
        if fact.predicate in relations.follow_back:
            backward[b].append(a)
        if fact.predicate in relations.connectivity:
            kept |= {a, b}
    frontier = list(kept)
    while frontier:
        node = frontier.pop()
        for other in forward.get(node, []) + backward.get(node, []):
            if other not in kept:
                kept.add(other)
                frontier.append(other)
    objects = tuple(o for o in problem.objects if o.name in kept)
    init = tuple(f for f in problem.init if all(a.name in kept for a in f.args))
    return dataclasses.replace(problem, objects=objects, init=init)
