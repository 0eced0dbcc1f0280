"""A problem as a graph for object scoring (PLOI, Silver et al. 2021): a node per object with
its type (and supertypes), unary predicates and unary goal predicates as features; an edge per
related pair for each binary predicate and binary goal predicate, in both directions (each
direction its own feature). Plain lists here; model.py turns them into tensors."""

from __future__ import annotations

from dataclasses import dataclass

from tgc import ir


@dataclass(frozen=True)
class Vocabulary:
    """Which feature each index stands for: fixed by the domain, saved with a model."""

    types: tuple[str, ...]
    unary: tuple[str, ...]
    binary: tuple[str, ...]
    actions: tuple[str, ...] = ()  # the schemas a relational policy scores, and their arities
    arities: tuple[int, ...] = ()

    @classmethod
    def of(cls, domain: ir.Domain) -> Vocabulary:
        arity = {p.name: p.arity for p in domain.predicates}
        actions = sorted(domain.actions, key=lambda a: a.name)
        return cls(
            tuple(sorted(t.name for t in domain.types)),
            tuple(sorted(n for n, a in arity.items() if a == 1)),
            tuple(sorted(n for n, a in arity.items() if a == 2)),
            tuple(a.name for a in actions),
            tuple(len(a.parameters) for a in actions),
        )

    @property
    def node_features(self) -> int:
        return len(self.types) + 2 * len(self.unary)

    @property
    def edge_features(self) -> int:
        return 4 * len(self.binary)  # (init, goal) × (forward, reverse)


@dataclass(frozen=True)
class Graph:
    objects: tuple[str, ...]
    nodes: list[list[float]]
    senders: list[int]
    receivers: list[int]
    edges: list[list[float]]
    edge_width: int  # features per edge, so a graph without edges still has its shape


def goal_atoms(problem: ir.Problem) -> list[ir.Atom]:
    return [f for f in ir.walk(problem.goal) if isinstance(f, ir.Atom)]


def goal_objects(problem: ir.Problem) -> set[str]:
    return {t.name for a in goal_atoms(problem) for t in a.args}


def problem_graph(domain: ir.Domain, problem: ir.Problem, vocabulary: Vocabulary) -> Graph:
    types = ir.TypeHierarchy(domain)
    objects = tuple(sorted(o.name for o in problem.objects))
    index = {name: i for i, name in enumerate(objects)}
    type_of = {o.name: o.type for o in problem.objects}
    nodes = []
    for name in objects:
        row = [0.0] * vocabulary.node_features
        for t in {type_of[name], *types.ancestors(type_of[name])}:
            if t in vocabulary.types:
                row[vocabulary.types.index(t)] = 1.0
        nodes.append(row)
    edges: dict[tuple[int, int], list[float]] = {}
    for offset, atoms in ((0, problem.init), (1, goal_atoms(problem))):
        for atom in atoms:
            args = [index.get(t.name) for t in atom.args]
            if None in args:
                continue  # a constant of the domain, not an object of the problem
            if len(args) == 1 and atom.predicate in vocabulary.unary:
                nodes[args[0]][len(vocabulary.types) + 2 * vocabulary.unary.index(atom.predicate) + offset] = 1.0
            elif len(args) == 2 and atom.predicate in vocabulary.binary:
                base = 4 * vocabulary.binary.index(atom.predicate) + 2 * offset
                for (a, b), direction in (((args[0], args[1]), 0), ((args[1], args[0]), 1)):
                    edges.setdefault((a, b), [0.0] * vocabulary.edge_features)[base + direction] = 1.0
    pairs = sorted(edges)
    senders, receivers = [a for a, _ in pairs], [b for _, b in pairs]
    return Graph(objects, nodes, senders, receivers, [edges[p] for p in pairs], vocabulary.edge_features)
