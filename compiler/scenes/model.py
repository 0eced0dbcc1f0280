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
        self._relations: dict[str, set[tuple[str, ...]]] | None = None  # computed once, dropped on change

    # ------------------------------------------------------------ building

    def _add(self, name: str, kind: str, parent: str, **attrs) -> str:
        self._relations = None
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
        self._relations = None
        self.graph.nodes[room]["door"] = place

    def set_center(self, place: str, location: str) -> None:
        self._require(place, "place", "a centre")
        self._require(location, "location", f"the centre of '{place}'")
        self._relations = None
        self.graph.nodes[place]["center"] = location

    def connect(self, a: str, b: str) -> None:
        for end in (a, b):
            self._require(end, "room", "a connection")
        self._relations = None
        self.graph.add_edge(a, b, relation="connects")
        self.graph.add_edge(b, a, relation="connects")

    def support(self, receptacle: str, item: str) -> None:
        self._require(receptacle, "receptacle", f"what holds '{item}'")
        self._require(item, "item", f"what '{receptacle}' holds")
        self._relations = None
        self.graph.add_edge(receptacle, item, relation="supports")

    # ------------------------------------------------------------ reading

    def of_kind(self, kind: str) -> list[str]:
        return sorted((n for n, k in self.graph.nodes(data="kind") if k == kind), key=natural_key)

    def attrs(self, name: str) -> dict:
        return self.graph.nodes[name]

    def parent(self, name: str) -> str | None:
        return next((u for u, _, r in self.graph.in_edges(name, data="relation") if r == "contains"), None)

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
        for u, v, r in sorted(self.graph.edges(data="relation"), key=lambda e: (natural_key(e[0]), natural_key(e[1]))):
            if r == relation:
                yield u, v

    def supporter(self, item: str) -> str | None:
        return next((u for u, _, r in self.graph.in_edges(item, data="relation") if r == "supports"), None)

    def vocabulary(self, which: str) -> list[str] | None:
        """The classes ('items' or 'receptacles') this scene's problems name, where the source
        says (a lifted PDDL problem); None means the knowledge base's."""
        return (self.graph.nodes[self.name].get("vocabulary") or {}).get(which)

    def counts(self) -> dict[str, int]:
        return {kind: len(self.of_kind(kind)) for kind in KINDS if kind != "building"}

    def relations(self) -> dict[str, set[tuple[str, ...]]]:
        """The scene as relations, the vocabulary of a domain spec's `scene.facts` rules."""
        if self._relations is None:
            self._relations = self._compute_relations()
        return self._relations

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
        for child, parent in list(rel["parent"]):
            node = parent
            while node is not None:
                rel["within"].add((child, node))
                node = self.parent(node)
        for name, data in nodes(data=True):
            kind = data["kind"]
            if kind == "room" and data.get("door"):
                rel["door"].add((data["door"], name))
            elif kind == "place" and data.get("center"):
                rel["center"].add((data["center"], name))
            elif kind == "receptacle":
                rel["classof"].add((name, class_object(data["cls"])))
                if data.get("openable"):
                    rel["openable"].add((name,))
            elif kind == "item":
                rel["classof"].add((name, class_object(data["cls"])))
                rel["sized"].add((name, data["size"]))
        return rel

    def room_graph(self) -> nx.Graph:
        rooms = nx.Graph()
        rooms.add_nodes_from(self.of_kind("room"))
        rooms.add_edges_from(self.edges("connects"))
        return rooms

    # ------------------------------------------------------------ checks

    def check(self) -> "SceneGraph":
        """One building, a tree-shaped hierarchy, every entity reachable, rooms connected."""
        where = self.source or self.name
        buildings = self.of_kind("building")
        if len(buildings) != 1:
            raise TgcError.in_file(where, f"a scene has one building, this one has {len(buildings)}")
        for node, kind in self.graph.nodes(data="kind"):
            if kind == "building":
                continue
            parents = [u for u, _, r in self.graph.in_edges(node, data="relation") if r == "contains"]
            if len(parents) != 1:
                raise TgcError(
                    f"{where}: {kind} '{node}' has {len(parents)} parents in the hierarchy",
                    hint="the hierarchy is a tree: each entity lies in exactly one parent",
                )
            expected = PARENT_KIND[kind]
            if self.graph.nodes[parents[0]]["kind"] != expected:
                raise TgcError(
                    f"{where}: {kind} '{node}' lies in {self.graph.nodes[parents[0]]['kind']} "
                    f"'{parents[0]}', expected a {expected}"
                )
        hierarchy = nx.DiGraph((u, v) for u, v, r in self.graph.edges(data="relation") if r == "contains")
        hierarchy.add_nodes_from(self.graph)
        unreachable = set(self.graph) - nx.descendants(hierarchy, self.name) - {self.name}
        if unreachable:
            first = min(unreachable, key=natural_key)
            raise TgcError.in_file(
                where,
                f"{self.graph.nodes[first]['kind']} '{first}' is not reachable from the "
                f"building ({len(unreachable)} entities are not)",
            )
        for room in self.of_kind("room"):
            door = self.graph.nodes[room].get("door")
            if door is None or self.parent(door) != room:
                raise TgcError.in_file(where, f"room '{room}' has no door place", hint="every room needs a door place")
        for place in self.of_kind("place"):
            center = self.graph.nodes[place].get("center")
            if center is None or self.parent(center) != place:
                raise TgcError.in_file(where, f"place '{place}' has no centre location among its locations")
        for receptacle, item in self.edges("supports"):
            if self.graph.nodes[receptacle]["kind"] != "receptacle" or self.graph.nodes[item]["kind"] != "item":
                raise TgcError.in_file(where, f"'{receptacle}' supports '{item}', but only receptacles hold items")
        rooms = self.room_graph()
        if rooms.number_of_nodes() > 1 and not nx.is_connected(rooms):
            parts = sorted((sorted(c, key=natural_key) for c in nx.connected_components(rooms)), key=len)
            raise TgcError.in_file(
                where,
                f"the rooms are not connected: {', '.join(parts[0][:5])} cannot be reached from {parts[-1][0]}",
                hint="add the missing doors, or load the scene without connectivity to derive it",
            )
        return self
