"""One SceneGraph model for every scene source, on networkx.

Nodes are named as Taskography names the PDDL objects (room22_living_room,
place55_receptacle31_couch, location_Xneg101_Ypos21_place55_room22_floorB, ...), so a scene's
node names are its planning objects. Edges carry a `relation`:

- `contains`: the hierarchy building → floor → room → place → location → receptacle / item;
- `connects`: a door between two rooms (both directions are stored);
- `supports`: a receptacle holds an item (the item also sits at a location).

A room names its door place (`door`) and a place its centre location (`center`).
"""

from __future__ import annotations

import bisect
from typing import Iterator

import networkx as nx

from tgc.errors import TgcError
from tgc.scenes.vocabulary import (  # noqa: F401 - re-exported: the model's vocabulary
    KINDS,
    LEVELS,
    PARENT_KIND,
    SCENE_RELATIONS,
    cell_name,
    class_object,
    natural_key,
    pddl_name,
)


class SceneGraph:
    """A building's scene graph. Build it with the add_* methods, then call `check`."""

    def __init__(self, name: str, source: str = ""):
        self.name = name
        self.source = source
        self.graph = nx.DiGraph()
        self.graph.add_node(name, kind="building")
        self._parent: dict[str, str] = {}  # the hierarchy, child → parent (a tree: one parent each)
        self._derived: dict = {}  # relations and kinds' sorted names: computed once, dropped on change

    # ------------------------------------------------------------ building

    def _changed(self) -> None:
        self._derived = {}

    def _add(self, name: str, kind: str, parent: str, **attrs) -> str:
        self._changed()
        if name in self.graph:
            raise TgcError.in_file(self.source, f"{kind} '{name}' appears twice in the scene")
        if parent not in self.graph:
            raise TgcError.in_file(
                self.source,
                f"{kind} '{name}' has an unknown parent '{parent}'",
                hint="every entity must name a parent that the scene defines",
            )
        self.graph.add_node(name, kind=kind, **attrs)
        self.graph.add_edge(parent, name, relation="contains")
        self._parent[name] = parent
        return name

    def add_floor(self, label: str) -> str:
        return self._add(f"floor{label}", "floor", self.name, label=label)

    def add_room(self, name: str, floor: str, room_id: int, category: str, centroid=None) -> str:
        return self._add(name, "room", floor, id=room_id, category=category, centroid=centroid)

    def add_place(self, name: str, room: str, role: str) -> str:
        return self._add(name, "place", room, role=role)

    def add_location(self, name: str, place: str, cell: tuple[int, int]) -> str:
        return self._add(name, "location", place, cell=tuple(cell))

    def add_receptacle(self, name: str, location: str, cls: str, openable: bool, position=None) -> str:
        return self._add(name, "receptacle", location, cls=cls, openable=openable, position=position)

    def add_item(self, name: str, location: str, cls: str, size: str, position=None) -> str:
        return self._add(name, "item", location, cls=cls, size=size, position=position)

    def _require(self, name: str, kind: str, what: str) -> None:
        """A relation between entities names only entities of the kinds it relates."""
        if self.graph.nodes.get(name, {}).get("kind") != kind:
            found = self.graph.nodes[name]["kind"] if name in self.graph else None
            raise TgcError.in_file(
                self.source,
                f"{what} names '{name}', which is {f'a {found}' if found else 'not in the scene'}, not a {kind}",
            )

    def set_door(self, room: str, place: str) -> None:
        self._require(room, "room", "a door")
        self._require(place, "place", f"the door of '{room}'")
        self._changed()
        self.graph.nodes[room]["door"] = place

    def set_center(self, place: str, location: str) -> None:
        self._require(place, "place", "a centre")
        self._require(location, "location", f"the centre of '{place}'")
        self._changed()
        self.graph.nodes[place]["center"] = location

    def connect(self, a: str, b: str) -> None:
        for end in (a, b):
            self._require(end, "room", "a connection")
        self._changed()
        self.graph.add_edge(a, b, relation="connects")
        self.graph.add_edge(b, a, relation="connects")

    def support(self, receptacle: str, item: str) -> None:
        self._require(receptacle, "receptacle", f"what holds '{item}'")
        self._require(item, "item", f"what '{receptacle}' holds")
        self._changed()
        self.graph.add_edge(receptacle, item, relation="supports")

    # ------------------------------------------------------------ edits that keep what was derived

    def _leaf_tuples(self, name: str) -> dict[str, set[tuple[str, ...]]]:
        """The relation tuples that mention a receptacle or an item: all a change to it changes."""
        out: dict[str, set[tuple[str, ...]]] = {"parent": {(name, self._parent[name])}, "supports": set()}
        out["within"] = set(self._within(name))
        for u, v, r in (*self.graph.in_edges(name, data="relation"), *self.graph.out_edges(name, data="relation")):
            if r == "supports":
                out["supports"].add((u, v))
        for relation, t in self._own_tuples(name, self.graph.nodes[name]):
            out.setdefault(relation, set()).add(t)
        return out

    def _within(self, name: str) -> Iterator[tuple[str, str]]:
        """`within` of one entity: it and each of its ancestors."""
        node = self._parent.get(name)
        while node is not None:
            yield name, node
            node = self._parent.get(node)

    @staticmethod
    def _own_tuples(name: str, data: dict) -> Iterator[tuple[str, tuple[str, ...]]]:
        """The relation tuples an entity's own attributes give: a room's door, a place's centre, a
        receptacle's or an item's class, an item's size, an openable receptacle."""
        kind = data["kind"]
        if kind == "room" and data.get("door"):
            yield "door", (data["door"], name)
        elif kind == "place" and data.get("center"):
            yield "center", (data["center"], name)
        elif kind in ("receptacle", "item"):
            yield "classof", (name, class_object(data["cls"]))
            if kind == "item":
                yield "sized", (name, data["size"])
            elif data.get("openable"):
                yield "openable", (name,)

    def _edit_leaf(self, name: str, change) -> dict[str, tuple[set, set]]:
        """Run `change` (which adds, removes or moves the leaf `name`) keeping the derived
        relations and kinds, and return each changed relation's (added, removed) tuples."""
        derived = self._derived  # _add drops it: kept here, and brought up to date below
        kind = self.graph.nodes[name]["kind"] if name in self.graph else None
        before = self._leaf_tuples(name) if name in self.graph else {}
        change()
        kind = kind or self.graph.nodes[name]["kind"]
        after = self._leaf_tuples(name) if name in self.graph else {}
        delta = {}
        for relation in before.keys() | after.keys():
            added = after.get(relation, set()) - before.get(relation, set())
            removed = before.get(relation, set()) - after.get(relation, set())
            if added or removed:
                delta[relation] = (added, removed)
        relations = derived.get("relations")
        if relations is not None:
            for relation, (added, removed) in delta.items():
                relations[relation] -= removed
                relations[relation] |= added
        kinds = derived.get("kinds")
        self._derived = {key: value for key, value in (("relations", relations), ("kinds", kinds)) if value is not None}
        if kinds is not None:
            names = kinds.setdefault(kind, [])
            if name in self.graph and name not in names:
                bisect.insort(names, name, key=natural_key)
            elif name not in self.graph:
                names.remove(name)
        return delta

    def add_leaf(self, kind: str, name: str, location: str, supporter: str | None = None, **attrs) -> dict:
        """A receptacle or an item added at `location` (an item on `supporter`): the relation delta."""
        if kind not in ("receptacle", "item"):
            raise TgcError(f"only receptacles and items are added to a scene in place, not a {kind}")
        self._require(location, "location", f"where '{name}' is")

        def change():
            self._add(name, kind, location, **attrs)
            if supporter is not None:
                self._require(supporter, "receptacle", f"what holds '{name}'")
                self.graph.add_edge(supporter, name, relation="supports")

        return self._edit_leaf(name, change)

    def remove_leaf(self, name: str) -> dict:
        """A receptacle (holding nothing) or an item taken out of the scene: the relation delta."""
        kind = self.graph.nodes.get(name, {}).get("kind")
        if kind not in ("receptacle", "item"):
            raise TgcError(
                f"'{name}' is {f'a {kind}' if kind else 'not in the scene'}: only receptacles and items are removed"
            )
        held = [v for _, v, r in self.graph.out_edges(name, data="relation") if r == "supports"]
        if held:
            raise TgcError(f"receptacle '{name}' holds {', '.join(held[:3])}", hint="move or remove those first")

        def change():
            self.graph.remove_node(name)
            del self._parent[name]

        return self._edit_leaf(name, change)

    def move_leaf(self, name: str, location: str, supporter: str | None = None) -> dict:
        """A receptacle or an item moved to `location` (an item onto `supporter`, or onto none):
        the relation delta."""
        kind = self.graph.nodes.get(name, {}).get("kind")
        if kind not in ("receptacle", "item"):
            raise TgcError(
                f"'{name}' is {f'a {kind}' if kind else 'not in the scene'}: only receptacles and items move"
            )
        self._require(location, "location", f"where '{name}' moves")
        if supporter is not None:
            self._require(supporter, "receptacle", f"what holds '{name}'")

        def change():
            self.graph.remove_edge(self._parent[name], name)
            self.graph.add_edge(location, name, relation="contains")
            self._parent[name] = location
            for u, _, r in list(self.graph.in_edges(name, data="relation")):
                if r == "supports":
                    self.graph.remove_edge(u, name)
            if supporter is not None:
                self.graph.add_edge(supporter, name, relation="supports")

        return self._edit_leaf(name, change)

    # ------------------------------------------------------------ reading

    def of_kind(self, kind: str) -> list[str]:
        """The entities of `kind` in name order (a new list: the caller may change it)."""
        return list(self._by_kind().get(kind, ()))

    def _by_kind(self) -> dict[str, list[str]]:
        if "kinds" not in self._derived:
            kinds: dict[str, list[str]] = {}
            for n, k in self.graph.nodes(data="kind"):
                kinds.setdefault(k, []).append(n)
            self._derived["kinds"] = {k: sorted(names, key=natural_key) for k, names in kinds.items()}
        return self._derived["kinds"]

    def attrs(self, name: str) -> dict:
        return self.graph.nodes[name]

    def parent(self, name: str) -> str | None:
        return self._parent.get(name)

    def children(self, name: str) -> list[str]:
        return sorted(
            (v for _, v, r in self.graph.out_edges(name, data="relation") if r == "contains"), key=natural_key
        )

    def ancestor(self, name: str, kind: str) -> str | None:
        node: str | None = name
        while node is not None and self.graph.nodes[node]["kind"] != kind:
            node = self.parent(node)
        return node

    def edges(self, relation: str) -> Iterator[tuple[str, str]]:
        found = [(u, v) for u, v, r in self.graph.edges(data="relation") if r == relation]
        yield from sorted(found, key=lambda e: (natural_key(e[0]), natural_key(e[1])))

    def supporter(self, item: str) -> str | None:
        return next((u for u, _, r in self.graph.in_edges(item, data="relation") if r == "supports"), None)

    def vocabulary(self, which: str) -> list[str] | None:
        """The classes ('items' or 'receptacles') this scene's problems name, where the source
        says (a lifted PDDL problem); None means the knowledge base's."""
        return (self.graph.nodes[self.name].get("vocabulary") or {}).get(which)

    def counts(self) -> dict[str, int]:
        return {kind: len(self._by_kind().get(kind, ())) for kind in KINDS if kind != "building"}

    def relations(self) -> dict[str, set[tuple[str, ...]]]:
        """The scene as relations, the vocabulary of a domain spec's `scene.facts` rules."""
        if "relations" not in self._derived:
            self._derived["relations"] = self._compute_relations()
        return self._derived["relations"]

    def _compute_relations(self) -> dict[str, set[tuple[str, ...]]]:
        nodes = self.graph.nodes
        rel: dict[str, set[tuple[str, ...]]] = {name: set() for name in SCENE_RELATIONS}
        for u, v, r in self.graph.edges(data="relation"):
            if r == "contains":
                rel["parent"].add((v, u))
            elif r == "connects":
                rel["connected"].add((u, v))
            elif r == "supports":
                rel["supports"].add((u, v))
        for child in self._parent:
            rel["within"].update(self._within(child))
        for name, data in nodes(data=True):
            for relation, t in self._own_tuples(name, data):
                rel[relation].add(t)
        return rel

    def room_graph(self) -> nx.Graph:
        rooms = nx.Graph()
        rooms.add_nodes_from(self.of_kind("room"))
        rooms.add_edges_from(self.edges("connects"))
        return rooms

    # ------------------------------------------------------------ checks

    def check(self) -> "SceneGraph":
        """One building, a tree-shaped hierarchy, every entity reachable, rooms connected: one
        pass over the nodes and one over the edges."""
        where = self.source or self.name
        buildings = self._by_kind().get("building", [])
        if len(buildings) != 1:
            raise TgcError.in_file(where, f"a scene has one building, this one has {len(buildings)}")
        parents: dict[str, list[str]] = {}
        nodes = self.graph.nodes
        for u, v, r in self.graph.edges(data="relation"):
            if r == "contains":
                parents.setdefault(v, []).append(u)
            elif r == "supports" and (nodes[u]["kind"] != "receptacle" or nodes[v]["kind"] != "item"):
                raise TgcError.in_file(where, f"'{u}' supports '{v}', but only receptacles hold items")
        for node, data in nodes(data=True):  # in the order the scene was built: the first error is the same
            kind, above = data.get("kind"), parents.get(node, [])
            if node == self.name:
                continue
            if len(above) != 1:
                raise TgcError(
                    f"{where}: {kind} '{node}' has {len(above)} parents in the hierarchy",
                    hint="the hierarchy is a tree: each entity lies in exactly one parent",
                )
            expected = PARENT_KIND[kind]
            if nodes[above[0]]["kind"] != expected:
                raise TgcError(
                    f"{where}: {kind} '{node}' lies in {nodes[above[0]]['kind']} '{above[0]}', expected a {expected}"
                )
            # each parent one level up (PARENT_KIND): every chain ends at the one building
            if kind == "room" and (data.get("door") is None or self.parent(data["door"]) != node):
                raise TgcError.in_file(where, f"room '{node}' has no door place", hint="every room needs a door place")
            if kind == "place" and (data.get("center") is None or self.parent(data["center"]) != node):
                raise TgcError.in_file(where, f"place '{node}' has no centre location among its locations")
        rooms = self.room_graph()
        if rooms.number_of_nodes() > 1 and not nx.is_connected(rooms):
            parts = sorted((sorted(c, key=natural_key) for c in nx.connected_components(rooms)), key=len)
            raise TgcError.in_file(
                where,
                f"the rooms are not connected: {', '.join(parts[0][:5])} cannot be reached from {parts[-1][0]}",
                hint="add the missing doors, or load the scene without connectivity to derive it",
            )
        return self
