"""Scene source: Hydra / Spark-DSG scene graphs (the JSON that `spark_dsg` saves).

Read as plain JSON, so the `spark_dsg` package (an optional extra) is needed only to make such
files. Layers: objects (2), places (3), rooms (4), buildings (5). An object belongs to the room
it is linked to, directly or through a place; room-room edges are doors. Objects and rooms are
classified by their `name` (Hydra writes the label there, e.g. 'cup' or 'kitchen_2').
"""

from __future__ import annotations

import json
import re
from collections import defaultdict

from tgc.errors import Source, TgcError
from tgc.scenes.derive import RawObject, RawRoom, RawScene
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


def _label(name: str) -> str:
    return re.sub(r"(_\d+)+$", "", pddl_name(name or ""))


def read_spark(source: Source) -> RawScene:
    try:
        data = json.loads(source.text)
    except json.JSONDecodeError as exc:
        raise TgcError.in_file(source.name, f"not valid JSON: {exc}") from None
    if not is_spark_json(data):
        raise TgcError.in_file(source.name, "not a Spark-DSG scene graph (no nodes/edges/layers)")
    nodes = {}
    for node in data["nodes"]:
        try:
            nodes[node["id"]] = (int(node["layer"]), node.get("attributes") or {})
        except (KeyError, TypeError, ValueError):
            raise TgcError.in_file(source.name, f"a node without id or layer: {str(node)[:80]}") from None
    neighbours: dict[int, set[int]] = defaultdict(set)
    for edge in data["edges"]:
        a, b = edge.get("source"), edge.get("target")
        if a not in nodes or b not in nodes:
            raise TgcError.in_file(
                source.name, f"an edge names node {a if a not in nodes else b}, which is not in the graph"
            )
        neighbours[a].add(b)
        neighbours[b].add(a)
    buildings = [n for n, (layer, _) in nodes.items() if layer == BUILDINGS]
    if len(buildings) > 1:
        raise TgcError.in_file(source.name, f"the graph has {len(buildings)} buildings; tgc reads one building")
    building_name = nodes[buildings[0]][1].get("name") if buildings else None

    def position(attrs, what):
        p = attrs.get("position")
        if not isinstance(p, list) or len(p) < 3:
            raise TgcError.in_file(source.name, f"{what} has no position")
        return tuple(float(v) for v in p[:3])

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
    name = building_name or source.name.rsplit("/", 1)[-1].split(".")[0]
    return RawScene(name, rooms, objects, doors or None, source.name)
