"""From a raw scene (rooms with centroids, objects with classes and positions) to a SceneGraph,
with Taskography's derivations (paper, appendix A.1):

- support: an item lies in the nearest receptacle of its room within `support_radius`;
- places: a door place per room, a place per unsupported item, a place per receptacle;
- locations: cells of a 2D grid of side `voxel`; a supported item gets a location in its
  receptacle's place;
- connectivity, when the source has none: a minimum spanning tree over the room centroids of
  each floor, and one link between each pair of consecutive floors (their closest rooms).

Gibson .npz files, Spark-DSG graphs, tgc's raw scene files and the generator all come here.
"""

from __future__ import annotations

import itertools
import math
import numbers
from dataclasses import dataclass

import networkx as nx

from tgc.errors import TgcError, did_you_mean
from tgc.limits import MAX_COORDINATE, MAX_INT_DIGITS, check_int_size
from tgc.scenes.knowledge import Knowledge, knowledge
from tgc.scenes.model import SceneGraph, cell_name, pddl_name

Point = tuple[float, float, float]
_ID_BOUND = 10**MAX_INT_DIGITS  # an id of fewer digits passes check_int_size


def point(value, what: str, where: str) -> Point:
    """A position read from a scene file: three finite numbers within MAX_COORDINATE metres
    (the first three of a longer list)."""
    try:
        coordinates = list(value)[:3] if not isinstance(value, (str, bytes, dict)) else []
    except TypeError:
        coordinates = []
    if len(coordinates) < 3 or not all(_is_number(v) for v in coordinates):
        raise TgcError.in_file(where, f"{what} has no 3D position (three numbers), but {str(value)[:80]!r}")
    x, y, z = (float(v) for v in coordinates)
    if not all(math.isfinite(v) and abs(v) <= MAX_COORDINATE for v in (x, y, z)):
        raise TgcError.in_file(
            where,
            f"{what} lies at ({x}, {y}, {z})",
            f"positions are finite numbers of metres, within {MAX_COORDINATE:g} of the origin",
        )
    return x, y, z


VOXEL_RANGE = (1e-3, 1e3)  # metres: a millimetre grid to a kilometre one


def _metres(value, what: str, where: str, bounds: tuple[float, float]) -> float:
    """A length a derivation uses, within `bounds`."""
    low, high = bounds
    if not _is_number(value) or not (low <= value <= high):
        raise TgcError.in_file(where, f"{what} must be from {low:g} to {high:g} metres, not {value!r}")
    return float(value)


def _is_number(value) -> bool:
    if type(value) in (int, float):  # JSON's numbers, without the ABC check: a tenth of a scene's read
        return True
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def entity_id(value, what: str, where: str) -> int:
    """An entity's id read from a scene file: an integer (or a float with an integer value)."""
    if type(value) is int and abs(value) < _ID_BOUND:
        return value
    if _is_number(value) and (isinstance(value, numbers.Integral) or float(value).is_integer()):
        check_int_size(str(int(value)), where=where)
        return int(value)
    raise TgcError.in_file(where, f"{what} has the id {str(value)[:80]!r}, not an integer")


@dataclass
class RawRoom:
    id: int
    category: str
    floor: str
    centroid: Point


@dataclass
class RawObject:
    id: int
    cls: str
    position: Point
    room: int
    # for a class outside the knowledge base (a Hydra label), what it is: 'receptacle' or an
    # item size ('small', 'medium', 'large'); None: the class must be one the knowledge base has
    own_kind: str | None = None
    place: int | None = None  # the source's own place it lies in (Spark-DSG places), if any


@dataclass
class RawPlace:
    """A place the source has (a Spark-DSG places node in a room): kept instead of derived."""

    id: int
    room: int
    position: Point


@dataclass
class RawScene:
    name: str
    rooms: list[RawRoom]
    objects: list[RawObject]
    connections: list[tuple[int, int]] | None = None  # None: derive them
    source: str = ""
    voxel: float | None = None
    support_radius: float | None = None
    places: list[RawPlace] | None = None  # the source's own places; None: derive them


def _distance(a: Point, b: Point) -> float:
    return math.dist(a, b)


def _cell(p: Point, voxel: float) -> tuple[int, int]:
    return round(p[0] / voxel), round(p[1] / voxel)


def _own_places(raw: RawScene, rooms: dict[int, RawRoom], where: str) -> dict[int, list[RawPlace]]:
    """The source's places by room (none where it has none: they are derived)."""
    out: dict[int, list[RawPlace]] = {}
    for p in sorted(raw.places or [], key=lambda p: p.id):
        if p.room not in rooms:
            raise TgcError.in_file(where, f"place {p.id} names room {p.room}, which the scene does not have")
        out.setdefault(p.room, []).append(p)
    return out


def derive_connections(rooms: list[RawRoom]) -> list[tuple[int, int]]:
    """A minimum spanning tree over each floor's room centroids, plus the closest pair of rooms
    between consecutive floors."""
    links: list[tuple[int, int]] = []
    floors = sorted({r.floor for r in rooms})
    by_floor = {f: [r for r in rooms if r.floor == f] for f in floors}
    for f in floors:
        graph = nx.Graph()
        graph.add_nodes_from(r.id for r in by_floor[f])
        for a, b in itertools.combinations(by_floor[f], 2):
            graph.add_edge(a.id, b.id, weight=_distance(a.centroid, b.centroid))
        links += sorted(tuple(sorted(e)) for e in nx.minimum_spanning_edges(graph, data=False))
    for lower, upper in zip(floors, floors[1:]):
        a, b = min(
            itertools.product(by_floor[lower], by_floor[upper]),
            key=lambda pair: (math.dist(pair[0].centroid[:2], pair[1].centroid[:2]), pair[0].id, pair[1].id),
        )
        links.append((a.id, b.id))
    return links


def build_scene(raw: RawScene, kb: Knowledge | None = None) -> SceneGraph:
    """The checked SceneGraph of a raw scene; errors name the file and the entity."""
    kb = kb or knowledge()
    where = raw.source or raw.name
    voxel = _metres(raw.voxel if raw.voxel is not None else kb.voxel, "the voxel (grid cell side)", where, VOXEL_RANGE)
    radius = raw.support_radius if raw.support_radius is not None else kb.support_radius
    radius = _metres(radius, "the support radius", where, (0.0, MAX_COORDINATE))
    rooms = {}
    for r in sorted(raw.rooms, key=lambda r: r.id):
        if r.id in rooms:
            raise TgcError.in_file(where, f"room id {r.id} appears twice")
        rooms[r.id] = r
    if not rooms:
        raise TgcError.in_file(where, "the scene has no rooms")
    receptacles, items = [], []
    own: dict[str, str] = {}  # the source's own classes: 'receptacle' or an item's size
    seen_objects = set()
    for o in sorted(raw.objects, key=lambda o: o.id):
        if o.id in seen_objects:
            raise TgcError.in_file(where, f"object id {o.id} appears twice")
        seen_objects.add(o.id)
        label = pddl_name(o.cls)
        if label not in kb.vocabulary and o.own_kind is None:
            raise TgcError.in_file(
                where,
                f"object {o.id} has the unknown class '{o.cls}'",
                hint=did_you_mean(label, kb.vocabulary) or "classes are listed in specs/knowledge.yaml",
            )
        if o.room not in rooms:
            raise TgcError.in_file(
                where,
                f"object {o.id} ({o.cls}) names room {o.room}, which the scene does not have",
                hint=f"rooms: {', '.join(map(str, sorted(rooms)))}",
            )
        if label in kb.vocabulary:
            kind = kb.classify(label)
        else:  # a class of the source's own
            kind = "receptacle" if o.own_kind == "receptacle" else "item"
            own[label] = o.own_kind
        if kind == "receptacle":
            receptacles.append((o, label))
        elif kind == "item":
            items.append((o, label))

    scene = SceneGraph(pddl_name(raw.name), where)
    for floor in sorted({r.floor for r in rooms.values()}):
        scene.add_floor(pddl_name(floor))
    room_name = {}
    for r in rooms.values():
        room_name[r.id] = scene.add_room(
            f"room{r.id}_{pddl_name(r.category)}", f"floor{pddl_name(r.floor)}", r.id, pddl_name(r.category), r.centroid
        )

    receptacles_in: dict[int, list[RawObject]] = {}  # by room: an item's supporter lies in its room
    for rec, _ in receptacles:
        receptacles_in.setdefault(rec.room, []).append(rec)
    supporter: dict[int, RawObject] = {}
    for item, _ in items:
        near = [(math.dist(item.position, rec.position), rec.id, rec) for rec in receptacles_in.get(item.room, ())]
        near = [t for t in near if t[0] <= radius]
        if near:
            supporter[item.id] = min(near, key=lambda t: (t[0], t[1]))[2]

    counter = itertools.count()
    locations: dict[tuple[str, tuple[int, int]], str] = {}

    def location(place: str, number: int, room: RawRoom, point: Point) -> str:
        cell = _cell(point, voxel)
        key = (place, cell)
        if key not in locations:
            name = (
                f"location_x{cell_name(cell[0])}_y{cell_name(cell[1])}_place{number}_room{room.id}_floor"
                f"{pddl_name(room.floor)}"
            )
            locations[key] = scene.add_location(name, place, cell)
        return locations[key]

    own_places = _own_places(raw, rooms, where)
    kept: dict[int, tuple[str, int]] = {}  # the source's place id → (place name, number)
    for r in rooms.values():
        ours = own_places.get(r.id, [])
        door = min(ours, key=lambda p: (math.dist(p.position, r.centroid), p.id)) if ours else None
        for p in ours:  # the source's places, the one nearest the centroid the door
            n = next(counter)
            role = "door" if p is door else "place"
            name = scene.add_place(
                f"place{n}_{role}{'' if p is door else p.id}_{room_name[r.id]}", room_name[r.id], role
            )
            scene.set_center(name, location(name, n, r, p.position))
            kept[p.id] = (name, n)
            if p is door:
                scene.set_door(room_name[r.id], name)
        if not ours:
            n = next(counter)
            door_name = scene.add_place(f"place{n}_door_{room_name[r.id]}", room_name[r.id], "door")
            scene.set_door(room_name[r.id], door_name)
            scene.set_center(door_name, location(door_name, n, r, r.centroid))
    item_places = {}
    for item, label in items:
        if item.id not in supporter and item.place in kept:
            item_places[item.id] = kept[item.place]
        elif item.id not in supporter:
            n = next(counter)
            place = scene.add_place(f"place{n}_item{item.id}_{label}", room_name[item.room], "item")
            scene.set_center(place, location(place, n, rooms[item.room], item.position))
            item_places[item.id] = (place, n)
    receptacle_places = {}
    for rec, label in receptacles:
        if rec.place in kept:  # in the source's own place, at its own cell there
            place, n = kept[rec.place]
            center = location(place, n, rooms[rec.room], rec.position)
        else:
            n = next(counter)
            place = scene.add_place(f"place{n}_receptacle{rec.id}_{label}", room_name[rec.room], "receptacle")
            center = location(place, n, rooms[rec.room], rec.position)
            scene.set_center(place, center)
        receptacle_places[rec.id] = (place, n)
        scene.add_receptacle(f"receptacle{rec.id}_{label}", center, label, label in kb.openable, rec.position)
    for item, label in items:
        size = kb.item_size.get(label) or item.own_kind
        holder = supporter.get(item.id)
        place, n = receptacle_places[holder.id] if holder else item_places[item.id]
        at = location(place, n, rooms[item.room], item.position)
        name = scene.add_item(f"item{item.id}_{label}_{size}item", at, label, size, item.position)
        if holder:
            scene.support(f"receptacle{holder.id}_{pddl_name(holder.cls)}", name)

    links = raw.connections if raw.connections is not None else derive_connections(list(rooms.values()))
    for a, b in links:
        for end in (a, b):
            if end not in rooms:
                raise TgcError.in_file(where, f"a connection names room {end}, which the scene does not have")
        scene.connect(room_name[a], room_name[b])
    if own:  # lifted domains name a class object per class: the scene's own classes too
        scene.graph.nodes[scene.name]["vocabulary"] = {
            "items": sorted({*kb.item_classes, *(c for c, k in own.items() if k != "receptacle")}),
            "receptacles": sorted({*kb.receptacle_classes, *(c for c, k in own.items() if k == "receptacle")}),
        }
    return scene.check()
