"""Scene source: Hydra / Spark-DSG scene graphs (the JSON that `spark_dsg` saves).

Read as plain JSON, so the `spark_dsg` package (an optional extra) is needed only to make such
files. Layers: objects (2), places (3), rooms (4), buildings (5). An object belongs to the room
it is linked to, directly or through a place; room-room edges are doors; the graph's places in
rooms are kept as places (the one nearest a room's centre its door). Objects and rooms are
classified by their labels as spark_dsg stores them (_label).
"""

from __future__ import annotations

import re
from collections import defaultdict
from pathlib import Path

from tgc.errors import Source, TgcError
from tgc.limits import read_json
from tgc.scenes.derive import RawObject, RawPlace, RawRoom, RawScene, entity_id, point
from tgc.scenes.model import pddl_name

OBJECTS, PLACES, ROOMS, BUILDINGS = 2, 3, 4, 5
INDEX_BITS = (1 << 56) - 1  # a node id is a symbol: its character in the top byte, its index below


def is_spark_json(data) -> bool:
    return (
        isinstance(data, dict)
        and "nodes" in data
        and "edges" in data
        and ("SPARK_DSG_header" in data or "layer_names" in data or "layer_keys" in data)
    )


SYMBOL_NAME = re.compile(r"[A-Za-z]\(\d+\)")  # spark_dsg's default node name, O(0): no label


def _labelspaces(data: dict) -> dict[tuple[int, int], dict[int, str]]:
    """(layer, partition) → semantic label → name, from the graph's metadata (spark_dsg's
    set_labelspace), keyed by layer name ('OBJECTS') or by _l<layer>p<partition>."""
    spaces = (data.get("metadata") or {}).get("labelspaces") if isinstance(data.get("metadata"), dict) else None
    if not isinstance(spaces, dict):
        return {}
    keys = {}
    for name, key in (data.get("layer_names") or {}).items() if isinstance(data.get("layer_names"), dict) else ():
        if isinstance(key, dict) and isinstance(key.get("layer"), int):
            keys[name] = (key["layer"], key.get("partition") or 0)
    out = {}
    for name, pairs in spaces.items():
        match = re.fullmatch(r"_l(\d+)p(\d+)", str(name))
        key = keys.get(name) or ((int(match.group(1)), int(match.group(2))) if match else None)
        if key is None or not isinstance(pairs, list):
            continue
        out[key] = {p[0]: str(p[1]) for p in pairs if isinstance(p, list) and len(p) == 2 and isinstance(p[0], int)}
    return out


def _label(node: dict, attrs: dict, spaces: dict[tuple[int, int], dict[int, str]]) -> str:
    """A node's label as spark_dsg stores it: its semantic label's name in its layer's
    labelspace, else its name where that is a label (older Hydra graphs write 'cup' or
    'kitchen_2' there) rather than a node symbol; '' where it has neither."""
    semantic = attrs.get("semantic_label")
    space = spaces.get((node.get("layer"), node.get("partition") or 0), {})
    if isinstance(semantic, int) and not isinstance(semantic, bool) and semantic in space:
        return pddl_name(space[semantic])
    name = attrs.get("name")
    if isinstance(name, str) and name and not SYMBOL_NAME.fullmatch(name):
        return re.sub(r"(_\d+)+$", "", pddl_name(name))
    return ""


# the largest side of a Hydra object's bounding box (m) up to which a label of its own is an
# item of that size; anything larger holds items (a receptacle)
OWN_ITEM_SIZES = ((0.25, "small"), (0.5, "medium"), (0.8, "large"))


def _own_kind(attrs: dict) -> str:
    """What an object of a label the knowledge base lacks is, by the size of its bounding box."""
    box = attrs.get("bounding_box")
    sides = box.get("dimensions") if isinstance(box, dict) and box.get("type") != "INVALID" else None
    if not isinstance(sides, list) or not all(isinstance(v, (int, float)) for v in sides) or not any(sides):
        return "small"
    largest = max(abs(float(v)) for v in sides)
    return next((size for limit, size in OWN_ITEM_SIZES if largest <= limit), "receptacle")


def _records(data: dict, key: str, source: Source) -> list[dict]:
    records = data[key]
    if not isinstance(records, list) or not all(isinstance(r, dict) for r in records):
        raise TgcError.in_file(source.name, f"'{key}' must be a list of objects", hint="is this file from spark_dsg?")
    return records


def read_spark(source: Source) -> RawScene:
    from tgc.scenes.knowledge import knowledge

    kb = knowledge()
    data = read_json(source)
    if not is_spark_json(data):
        raise TgcError.in_file(source.name, "not a Spark-DSG scene graph (no nodes/edges/layers)")
    nodes: dict[int, tuple[int, dict]] = {}
    labels: dict[int, str] = {}
    spaces = _labelspaces(data)
    for node in _records(data, "nodes", source):
        what = f"node {str(node.get('id'))[:40]}"
        attributes = node.get("attributes") or {}
        if not isinstance(attributes, dict):
            raise TgcError.in_file(source.name, f"{what}'s attributes are not an object")
        key = entity_id(node.get("id"), "a node", source.name)
        nodes[key] = (entity_id(node.get("layer"), f"{what}'s layer", source.name), attributes)
        labels[key] = _label(node, attributes, spaces)
    neighbours: dict[int, set[int]] = defaultdict(set)
    for edge in _records(data, "edges", source):
        a, b = (entity_id(edge.get(end), f"an edge's {end}", source.name) for end in ("source", "target"))
        if a not in nodes or b not in nodes:
            raise TgcError.in_file(
                source.name, f"an edge names node {str(a if a not in nodes else b)[:40]}, which is not in the graph"
            )
        neighbours[a].add(b)
        neighbours[b].add(a)
    buildings = [n for n, (layer, _) in nodes.items() if layer == BUILDINGS]
    if len(buildings) > 1:
        raise TgcError.in_file(source.name, f"the graph has {len(buildings)} buildings; tgc reads one building")
    building_name = nodes[buildings[0]][1].get("name") if buildings else None

    def position(attrs, what):
        return point(attrs.get("position"), what, source.name)

    rooms = []
    for n, (layer, attrs) in sorted(nodes.items()):
        if layer == ROOMS:
            rooms.append(RawRoom(n & INDEX_BITS, labels[n] or "room", "a", position(attrs, f"room {n & INDEX_BITS}")))
    room_ids = {n for n, (layer, _) in nodes.items() if layer == ROOMS}

    def room_of(n: int) -> int | None:
        direct = sorted(m for m in neighbours[n] if m in room_ids)
        if direct:
            return direct[0]
        via = sorted(r for p in neighbours[n] if nodes[p][0] == PLACES for r in neighbours[p] if r in room_ids)
        return via[0] if via else None

    places = []  # the graph's own places layer: kept, each in the room it links to
    for n, (layer, attrs) in sorted(nodes.items()):
        room = min((m for m in neighbours[n] if m in room_ids), default=None) if layer == PLACES else None
        if room is not None:
            places.append(RawPlace(n & INDEX_BITS, room & INDEX_BITS, position(attrs, f"place {n & INDEX_BITS}")))
    kept_places = {p.id for p in places}

    def place_of(n: int) -> int | None:
        linked = sorted(m & INDEX_BITS for m in neighbours[n] if nodes[m][0] == PLACES)
        return next((p for p in linked if p in kept_places), None)

    objects = []
    for n, (layer, attrs) in sorted(nodes.items()):
        if layer != OBJECTS or attrs.get("type") == "AgentNodeAttributes":
            continue
        index = n & INDEX_BITS
        room = room_of(n)
        if room is None:
            raise TgcError.in_file(
                source.name,
                f"object {index} ({attrs.get('name')!r}) is linked to no room",
                hint="link each object to its room, directly or through a place",
            )
        label = labels[n]
        if not label:
            raise TgcError.in_file(
                source.name,
                f"object {index} ({attrs.get('name')!r}) has no label: semantic label "
                f"{attrs.get('semantic_label')!r} is in no labelspace of its layer, and its name is none",
                hint="set the graph's labelspace for the objects layer (spark_dsg: set_labelspace)",
            )
        cls = kb.class_of(label)
        own = None if cls else _own_kind(attrs)  # a label of its own: kept as a class, never refused
        objects.append(
            RawObject(index, cls or label, position(attrs, f"object {index}"), room & INDEX_BITS, own, place_of(n))
        )
    doors = sorted(
        {tuple(sorted((a & INDEX_BITS, b & INDEX_BITS))) for a in room_ids for b in neighbours[a] if b in room_ids}
    )
    name = building_name if isinstance(building_name, str) and building_name else Path(source.name).stem
    return RawScene(name, rooms, objects, doors or None, source.name, places=places or None)
