"""SCRUB (Agia et al., CoRL 2021, Sec. 5, Algorithm 1): sparsify a problem for its goal.

Start from the goal's objects and the objects of the `keep` types (the agent, the bag slots);
close over the declared relations, from a kept object to its ancestors (`follow`:
item → location → place → room) and from a kept ancestor to what entering it needs
(`follow_back`: a room's door place, a place's centre location, a goal class's instances).
Objects outside the closure and the facts that mention them are dropped. Which predicates play
which role is declared in the domain spec (`scrub:`), so the pass serves any domain that
declares them. Three modes:

- `authors`: the authors' SCRUB, which keeps every room of the room graph (`connectivity`).
- `paths`: keeps only the rooms on some simple path of the room graph between rooms the
  closure reached (the agent's, the goal objects'), with what entering them needs. Every other
  room is a detour no plan needs: rooms carry no state of their own, so a plan of the full
  problem with its detours cut out is a plan here, and shortest routes, hence optimal plan
  lengths, survive. A plan of the result is a plan of the full problem (same facts on the
  kept objects), so this mode is sufficient and complete.
- `routes`: keeps the rooms of short routes between those rooms: a Steiner tree of the room
  graph by the greedy rule (from the agent's rooms, join the nearest room not yet joined by one
  of its shortest paths; Takahashi & Matsuyama 1980, within twice the fewest rooms). Where the
  room graph is a tree (Gibson's buildings) it is `paths`; where it has cycles (a grid of rooms,
  a campus) `paths` keeps nearly every room and this mode one route: complete as `paths` is (any
  connected set of rooms between the terminals carries every plan's work), but an optimal plan
  of the full problem may take a route it dropped (`tgc scrub --check` counts those).
- `instances`: `routes`, where a goal object with instances (declared `instances:` relations,
  e.g. a lifted goal's item and receptacle classes) keeps one instance per goal literal,
  instead of all of them: those a greedy tour of the room graph from the agent reaches first
  (see _nearest_instances). Sufficient but not
  complete: a caller plans on it and falls back to `paths` when that fails.
"""

from __future__ import annotations

import dataclasses
from collections import Counter, defaultdict, deque
from collections.abc import Iterable, Iterator
from functools import cache, partial

from tgc import ir
from tgc.errors import TgcError, did_you_mean

MODES = ("authors", "paths", "routes", "instances")
COMPLETE_MODES = ("authors", "paths", "routes")  # instances keeps one instance a class: never complete


def proven_complete(domain: ir.Domain, mode: str | None) -> bool:
    """Whether the domain's spec declares that SCRUB's `mode` keeps a plan wherever the full
    problem has one (`scrub: complete:`, or `optimal:`, which keeps more; the built-in domains
    do, tgc scrub --check tests it)."""
    relations = domain.relations
    return mode is None or (relations is not None and mode in relations.complete + relations.optimal)


def optimal_mode(domain: ir.Domain) -> str | None:
    """A SCRUB mode the domain's spec declares to keep an optimal plan of every problem
    (`scrub: optimal:`, checked by tgc scrub --check), whose smaller problem has the full one's
    optimum; None where it declares none."""
    return domain.relations.optimal[0] if domain.relations is not None and domain.relations.optimal else None


def check_scrub_relations(domain: ir.Domain, entries) -> None:
    """Every declared name is a binary predicate (or, for `keep`, a type) of the domain."""
    types = ir.TypeHierarchy(domain)
    for key, items in entries.items():
        for node, _ in items:
            name = node.text("a name")
            if key == "keep":
                types.require(name, node.span)
                continue
            if key in ("complete", "optimal"):
                if name not in COMPLETE_MODES:
                    kept = "every plan" if key == "complete" else "an optimal plan"
                    raise node.error(
                        f"scrub.{key} lists SCRUB modes that keep {kept}; '{name}' is not one",
                        did_you_mean(name, COMPLETE_MODES) or "modes: " + ", ".join(COMPLETE_MODES),
                    )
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
            hint="add a 'scrub:' section (keep, follow, follow_back, connectivity) to its spec, or give one "
            "with --relations FILE.yaml (a file of scene: and scrub: sections; for a PDDL domain too)",
        )
    return domain.relations


class _Links:
    """The problem's initial facts along the declared relations, as adjacency lists."""

    def __init__(self, problem: ir.Problem, relations: ir.ScrubRelations, mode: str):
        self.forward: dict[str, list[str]] = defaultdict(list)
        self.backward: dict[str, list[str]] = defaultdict(list)
        self.instances: dict[str, list[str]] = defaultdict(list)  # class → its instances
        self.rooms: dict[str, set[str]] = defaultdict(set)  # the room graph, undirected
        skip_back = set(relations.instances) if mode == "instances" else set()
        follow, instances, connectivity = set(relations.follow), set(relations.instances), set(relations.connectivity)
        back = set(relations.follow_back) - skip_back
        read = follow | back | instances | connectivity
        for fact in problem.init:
            if fact.predicate not in read or len(fact.args) != 2:  # most facts of a building: one test
                continue
            a, b = fact.args[0].name, fact.args[1].name
            if fact.predicate in follow:
                self.forward[a].append(b)
            if fact.predicate in back:
                self.backward[b].append(a)
            if fact.predicate in instances:
                self.instances[b].append(a)
            if fact.predicate in connectivity:
                self.rooms[a].add(b)
                self.rooms[b].add(a)

    def close(self, kept: set[str], frontier) -> set[str]:
        """`kept` grown by everything the relations lead to from `frontier`."""
        frontier = list(frontier)
        while frontier:
            node = frontier.pop()
            for other in self.forward.get(node, []) + self.backward.get(node, []):
                if other not in kept:
                    kept.add(other)
                    frontier.append(other)
        return kept

    def room_distances(self, sources: set[str]) -> dict[str, int]:
        distance = dict.fromkeys(sources, 0)
        queue = deque(sources)
        while queue:
            room = queue.popleft()
            for other in self.rooms.get(room, ()):
                if other not in distance:
                    distance[other] = distance[room] + 1
                    queue.append(other)
        return distance


def rooms_between(graph: dict[str, set[str]], terminals: set[str]) -> set[str]:
    """The vertices on some simple path between two of `terminals`: the blocks (biconnected
    components) on the block-cut tree's paths between the terminals. Its own Tarjan rather than
    networkx's, whose import alone (0.11 s) would double `tgc plan --scrub`'s compile time."""
    kept = set(terminals)
    for component in _components(graph, terminals):
        inside = sorted(terminals & component)
        if len(inside) < 2:
            continue
        blocks = _blocks(graph, inside[0])
        count = Counter(vertex for block in blocks for vertex in block)
        tree: dict = defaultdict(set)  # the block-cut tree: blocks (frozensets) and cut vertices
        holder: dict = {}  # a vertex's node in the tree
        for block in blocks:
            for vertex in block:
                if count[vertex] > 1:
                    tree[block].add(vertex)
                    tree[vertex].add(block)
                    holder[vertex] = vertex
                else:
                    holder[vertex] = block
        ends = [holder[t] for t in inside]
        parent = _tree_parents(tree, ends[0])
        for end in ends[1:]:
            while end is not None:
                kept |= end if isinstance(end, frozenset) else {end}
                end = parent[end]
    return kept


def _components(graph: dict[str, set[str]], seeds) -> list[set[str]]:
    seen: set[str] = set()
    components = []
    for seed in seeds:
        if seed in seen:
            continue
        component, stack = {seed}, [seed]
        while stack:
            for other in graph.get(stack.pop(), ()):
                if other not in component:
                    component.add(other)
                    stack.append(other)
        seen |= component
        components.append(component)
    return components


def _blocks(graph: dict[str, set[str]], root: str) -> list[frozenset]:
    """Tarjan's biconnected components of root's component, by an iterative DFS."""
    order, low, blocks, edges = {root: 0}, {root: 0}, [], []
    stack = [(root, None, iter(sorted(graph.get(root, ()))))]
    while stack:
        vertex, parent, children = stack[-1]
        child = next(children, None)
        if child is None:
            stack.pop()
            if parent is not None:
                low[parent] = min(low[parent], low[vertex])
                if low[vertex] >= order[parent]:  # parent separates vertex's subtree: one block
                    block = set()
                    while True:
                        a, b = edges.pop()
                        block |= {a, b}
                        if (a, b) == (parent, vertex):
                            break
                    blocks.append(frozenset(block))
        elif child not in order:
            order[child] = low[child] = len(order)
            edges.append((vertex, child))
            stack.append((child, vertex, iter(sorted(graph.get(child, ())))))
        elif child != parent and order[child] < order[vertex]:
            low[vertex] = min(low[vertex], order[child])
            edges.append((vertex, child))
    return blocks


def _tree_parents(tree: dict, root) -> dict:
    parent, queue = {root: None}, deque([root])
    while queue:
        node = queue.popleft()
        for other in tree[node]:
            if other not in parent:
                parent[other] = node
                queue.append(other)
    return parent


def scrub(
    domain: ir.Domain,
    problem: ir.Problem,
    mode: str = "paths",
    seeds: frozenset[str] = frozenset(),
    choices: int = 1,
) -> ir.Problem:
    """`problem` sparsified for its goal (see the module docstring for the modes); `seeds` are
    kept like goal objects, with what reaching them needs (SEEK's closure); in `instances` mode,
    `choices` instances per goal literal (more, for a plan's improvement to choose among)."""
    if mode not in MODES:
        raise TgcError(f"unknown SCRUB mode '{mode}'", hint=did_you_mean(mode, MODES) or "modes: " + ", ".join(MODES))
    relations = _relations(domain)
    links = _Links(problem, relations, mode)
    agents = always_needed(domain, problem)
    literals = [[a.name for a in f.args] for f in ir.walk(problem.goal) if isinstance(f, ir.Atom)]
    kept = links.close(set(agents), agents)
    agent_rooms = kept & links.rooms.keys()
    if mode == "instances":
        kept |= _nearest_instances(links, literals, agent_rooms, choices)
    kept |= {name for literal in literals for name in literal} | seeds
    kept = links.close(kept, kept)
    if mode == "authors":
        kept = links.close(kept | links.rooms.keys(), links.rooms.keys())
    else:
        join = rooms_between if mode == "paths" else partial(steiner_rooms, start=agent_rooms)
        while not (between := join(links.rooms, kept & links.rooms.keys())) <= kept:
            kept = links.close(kept | between, between - kept)
    return restrict(problem, kept)


def steiner_rooms(graph: dict[str, set[str]], terminals: set[str], start: set[str] = frozenset()) -> set[str]:
    """The rooms of a tree joining `terminals` within each component of the room graph: from
    the first room of `start` in it (else its first terminal), the nearest terminal not yet joined
    is joined by a shortest path from the tree (breadth first, neighbours in name order, so
    the same tree every time), until all are."""
    kept = set(terminals)
    for component in _components(graph, sorted(terminals)):
        inside = terminals & component
        tree = {min(start & component or inside)}  # one room: the rest of start is joined as a terminal
        inside |= start & component
        while not inside <= tree:
            parent = {room: None for room in sorted(tree)}
            queue, reached = deque(sorted(tree)), None
            while queue and reached is None:
                room = queue.popleft()
                for other in sorted(graph.get(room, ())):
                    if other not in parent:
                        parent[other] = room
                        if other in inside:
                            reached = other
                            break
                        queue.append(other)
            while reached is not None and reached not in tree:
                tree.add(reached)
                reached = parent[reached]
        kept |= tree
    return kept


def always_needed(domain: ir.Domain, problem: ir.Problem) -> set[str]:
    """The objects of the `keep` types (the agent, bag slots), which every plan may need."""
    types = ir.TypeHierarchy(domain)
    keep = set(_relations(domain).keep)
    kept_types = {t for t in {o.type for o in problem.objects} if keep.intersection(types.ancestors(t))}
    return {o.name for o in problem.objects if o.type in kept_types}


def ancestors(domain: ir.Domain, problem: ir.Problem, names: set[str]) -> set[str]:
    """`names` with their hierarchy ancestors: the closure over the `follow` relations only
    (an item's location, place and room), as SEEK adds them."""
    follow = dataclasses.replace(_relations(domain), follow_back=(), connectivity=())
    return _Links(problem, follow, "paths").close(set(names), names)


def rooms_by_object(domain: ir.Domain, problem: ir.Problem) -> dict[str, set[str]]:
    """Each object's rooms: the room-graph nodes its closure reaches (a room: itself)."""
    links = _Links(problem, _relations(domain), "instances")
    return {o.name: links.close({o.name}, [o.name]) & links.rooms.keys() for o in problem.objects}


def restrict(problem: ir.Problem, kept: set[str]) -> ir.Problem:
    """`problem` with only the `kept` objects and the facts and function values over them."""
    objects = tuple(o for o in problem.objects if o.name in kept)
    init = tuple(_within(problem.init, kept))
    values = tuple((t, v) for t, v in problem.function_values if all(a.name in kept for a in t.args))
    return dataclasses.replace(problem, objects=objects, init=init, function_values=values)


def _within(facts: Iterable[ir.Atom], kept: set[str]) -> Iterator[ir.Atom]:
    """The facts all of whose arguments are kept (a plain loop: a fourth of `all()`'s time over
    a large building's facts, most of which fail on their first argument)."""
    for fact in facts:
        for term in fact.args:
            if term.name not in kept:
                break
        else:
            yield fact


def _nearest_instances(links: _Links, literals: list[list[str]], start: set[str], tours: int = 1) -> set[str]:
    """Instances for the goal literals' class arguments, chosen along a greedy tour of the room
    graph from the agent's rooms `start`: next comes the literal whose instances (each argument's
    nearest to the one before it, a different instance per literal while the class has enough)
    the fewest room hops reach, and the tour goes on from its last instance. Nearest to the
    agent alone would pair an item with a receptacle on another floor. Each of `tours` tours
    takes instances the ones before did not, while a class has more: the first is the one tour."""

    @cache
    def rooms(instance: str) -> frozenset:
        return frozenset(links.close({instance}, [instance]) & links.rooms.keys())

    @cache
    def distances(here: frozenset) -> dict[str, int]:
        return links.room_distances(set(here))

    def hops(here: frozenset, instance: str) -> tuple[int, str]:
        reached = distances(here)
        return (min((reached[r] for r in rooms(instance) if r in reached), default=len(links.rooms) + 1), instance)

    taken: dict[str, set[str]] = defaultdict(set)

    def tour() -> set[str]:
        pending = [literal for literal in literals if any(links.instances.get(name) for name in literal)]
        here, chosen = frozenset(start), set()
        while pending:
            options = []
            for number, literal in enumerate(pending):
                position, total, picks = here, 0, []
                for name in literal:
                    candidates = links.instances.get(name)
                    if not candidates:
                        continue
                    fresh = [c for c in candidates if c not in taken[name]] or candidates
                    steps, pick = min(hops(position, c) for c in fresh)
                    total, position = total + steps, rooms(pick) or position
                    picks.append((name, pick))
                options.append((total, number, picks, position))
            _, number, picks, here = min(options, key=lambda option: option[:2])
            for name, pick in picks:
                taken[name].add(pick)
                chosen.add(pick)
            del pending[number]
        return chosen

    return set().union(*(tour() for _ in range(tours)))
