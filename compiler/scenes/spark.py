"""Scene source: Hydra / Spark-DSG scene graphs (the JSON that `spark_dsg` saves).

Read as plain JSON, so the `spark_dsg` package (an optional extra) is needed only to make such
files. Layers: objects (2), places (3), rooms (4), buildings (5). An object belongs to the room
it is linked to, directly or through a place; room-room edges are doors. Objects and rooms are
classified by their `name` (Hydra writes the label there, e.g. 'cup' or 'kitchen_2').
"""

from __future__ import annotations

import re
from collections import defaultdict
from pathlib import Path

from tgc.errors import Source, TgcError
from tgc.limits import read_json
from tgc.scenes.derive import RawObject, RawRoom, RawScene, entity_id, point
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


def _label(name) -> str:
    return re.sub(r"(_\d+)+$", "", pddl_name(name)) if isinstance(name, str) and name else ""


def _records(data: dict, key: str, source: Source) -> list[dict]:
    records = data[key]
    if not isinstance(records, list) or not all(isinstance(r, dict) for r in records):
        raise TgcError.in_file(source.name, f"'{key}' must be a list of objects", hint="is this file from spark_dsg?")
    return records


def read_spark(source: Source) -> RawScene:
    data = read_json(source)
    if not is_spark_json(data):
        raise TgcError.in_file(source.name, "not a Spark-DSG scene graph (no nodes/edges/layers)")
    nodes: dict[int, tuple[int, dict]] = {}
    for node in _records(data, "nodes", source):
        what = f"node {str(node.get('id'))[:40]}"
        attributes = node.get("attributes") or {}
        if not isinstance(attributes, dict):
            raise TgcError.in_file(source.name, f"{what}'s attributes are not an object")
        nodes[entity_id(node.get("id"), "a node", source.name)] = (
            entity_id(node.get("layer"), f"{what}'s layer", source.name),
            attributes,
        )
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
            rooms.append(
                RawRoom(
                    n & INDEX_BITS, _label(attrs.get("name")) or "room", "a", position(attrs, f"room {n & INDEX_BITS}")
                )
            )
    room_ids = {n for n, (layer, _) in nodes.items() if layer == ROOMS}

    def room_of(n: int) -> int | None:
        direct = sorted(m for m in neighbours[n] if m in room_ids)
        if direct:
            return direct[0]
        via = sorted(r for p in neighbours[n] if nodes[p][0] == PLACES for r in neighbours[p] if r in room_ids)
        return via[0] if via else None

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
        cls = _label(attrs.get("name")) or f"label {attrs.get('semantic_label')}"
        objects.append(RawObject(index, cls, position(attrs, f"object {index}"), room & INDEX_BITS))
    doors = sorted(
        {tuple(sorted((a & INDEX_BITS, b & INDEX_BITS))) for a in room_ids for b in neighbours[a] if b in room_ids}
    )
    name = building_name if isinstance(building_name, str) and building_name else Path(source.name).stem
    return RawScene(name, rooms, objects, doors or None, source.name)
