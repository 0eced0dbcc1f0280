"""Scene source: tgc's own scene files (YAML or JSON, schema in specs/scene.schema.json).

Two forms, told apart by their keys:

- full (`floors:`): the whole hierarchy as tgc holds it, floors → rooms → places → locations →
  receptacles and items, with doors, centres, support and connections. `tgc scene convert`
  writes this form, so any source converts without loss.
- raw (`rooms:` and `objects:`): rooms with centroids and objects with classes and positions,
  as a person writes or a converter emits; tgc derives places, locations, support and (if
  `connections` is absent) connectivity, as for Gibson scenes.
"""

from __future__ import annotations

import json
from functools import lru_cache
from typing import Any

import yaml

from tgc.dsl.yaml_source import Located, compose
from tgc.errors import Source, TgcError
from tgc.limits import read_json
from tgc.resources import specs_dir
from tgc.scenes.derive import RawObject, RawRoom, RawScene, build_scene, point
from tgc.scenes.knowledge import knowledge
from tgc.scenes.model import SceneGraph, natural_key

FORMAT_VERSION = 1


@lru_cache(maxsize=1)
def schema() -> dict:
    return json.loads((specs_dir() / "scene.schema.json").read_text())


def _node_at(root: Located, path) -> Located:
    node = root
    for step in path:
        if node.kind == "mapping":
            match = next((v for k, v in node.mapping("a mapping") if k.node.value == step), None)
        elif node.kind == "list" and isinstance(step, int) and step < len(node.node.value):
            match = Located(node.source, node.node.value[step])
        else:
            match = None
        if match is None:
            break
        node = match
    return node


def _validate(source: Source, root: Located, data: Any) -> None:
    import jsonschema

    form = "full" if isinstance(data, dict) and "floors" in data else "raw"
    validator = jsonschema.Draft202012Validator({**schema(), "$ref": f"#/$defs/{form}"})
    errors = sorted(validator.iter_errors(data), key=lambda e: (len(e.absolute_path), list(map(str, e.path))))
    if errors:
        error = jsonschema.exceptions.best_match(errors)
        if root is None:  # JSON: its marks only now, where they are needed
            try:
                root = Located(source, compose(source))
            except TgcError:  # too large to compose: the error is said without its line
                root = None
        node = _node_at(root, error.absolute_path) if root is not None else None
        where = "/".join(map(str, error.absolute_path)) or "the top level"
        raise TgcError(
            f"scene file ({form} form), at {where}: {error.message}",
            node.span if node is not None else None,
            "see specs/scene.schema.json and docs/scenes.md, 'Scene files'",
            source.name,
        )


def read_scene_file(source: Source) -> SceneGraph | RawScene:
    """A full-form file as a SceneGraph, a raw one as the RawScene to derive it from. JSON is
    read with a JSON parser (at JSON speed: a 20,000-object scene in a fraction of a second),
    YAML composed with its marks; a JSON file is composed as YAML only to locate an error."""
    if source.text.lstrip().startswith("{"):
        data, root = read_json(source), None
    else:
        root = Located(source, compose(source))
        data = root.value()
    _validate(source, root, data)
    if "floors" in data:
        return _full(data, source.name)
    return RawScene(
        name=data["name"],
        rooms=[
            RawRoom(
                r["id"], r["category"], str(r.get("floor", "a")), point(r["centroid"], f"room {r['id']}", source.name)
            )
            for r in data["rooms"]
        ],
        objects=[
            RawObject(o["id"], o["class"], point(o["position"], f"object {o['id']}", source.name), o["room"])
            for o in data.get("objects", [])
        ],
        connections=[tuple(c) for c in data["connections"]] if "connections" in data else None,
        source=source.name,
        voxel=data.get("voxel"),
        support_radius=data.get("support_radius"),
    )


def load_scene_file(source: Source) -> SceneGraph:
    read = read_scene_file(source)
    return read if isinstance(read, SceneGraph) else build_scene(read)


def _full(data: dict, where: str) -> SceneGraph:
    kb = knowledge()
    scene = SceneGraph(data["name"], where)
    supports = []
    for floor in data["floors"]:
        floor_node = scene.add_floor(floor["label"])
        for room in floor.get("rooms", []):
            name = scene.add_room(
                room["name"],
                floor_node,
                room["id"],
                room["category"],
                _position(room, "centroid", where),
            )
            for place in room.get("places", []):
                place_name = scene.add_place(place["name"], name, place.get("role", "place"))
                for loc in place.get("locations", []):
                    loc_name = scene.add_location(loc["name"], place_name, tuple(loc["cell"]))
                    for r in loc.get("receptacles", []):
                        _known(kb, r["class"], r["name"], where)
                        scene.add_receptacle(
                            r["name"],
                            loc_name,
                            r["class"],
                            r.get("openable", r["class"] in kb.openable),
                            _position(r, "position", where),
                        )
                    for i in loc.get("items", []):
                        _known(kb, i["class"], i["name"], where)
                        scene.add_item(i["name"], loc_name, i["class"], i["size"], _position(i, "position", where))
                        if i.get("in"):
                            supports.append((i["in"], i["name"]))
                scene.set_center(place_name, place["center"])
            scene.set_door(name, room["door"])
    for receptacle, item in supports:
        if receptacle not in scene.graph:
            raise TgcError.in_file(where, f"item '{item}' lies in '{receptacle}', which the scene does not have")
        scene.support(receptacle, item)
    for a, b in data.get("connections", []):
        for end in (a, b):
            if end not in scene.graph or scene.attrs(end)["kind"] != "room":
                raise TgcError.in_file(where, f"a connection names '{end}', which is not a room of the scene")
        scene.connect(a, b)
    if data.get("vocabulary"):
        scene.graph.nodes[scene.name]["vocabulary"] = data["vocabulary"]
    return scene.check()


def _known(kb, cls: str, name: str, where: str) -> None:
    if cls not in kb.vocabulary:
        raise TgcError.in_file(
            where, f"'{name}' has the unknown class '{cls}'", "classes are listed in specs/knowledge.yaml"
        )


def _position(entity: dict, key: str, where: str):
    return point(entity[key], f"'{entity['name']}'", where) if entity.get(key) else None


# ---------------------------------------------------------------- writing


def _vector(value):
    return [round(float(v), 4) for v in value] if value is not None else None


def scene_to_data(scene: SceneGraph) -> dict:
    """The full form of a scene, in a fixed order (same scene, same bytes)."""
    floors = []
    for floor in scene.children(scene.name):
        rooms = []
        for room in scene.children(floor):
            attrs = scene.attrs(room)
            places = []
            for place in scene.children(room):
                locations = []
                for loc in scene.children(place):
                    entry: dict[str, Any] = {"name": loc, "cell": list(scene.attrs(loc)["cell"])}
                    contents = scene.children(loc)
                    receptacles = [_entity(scene, c) for c in contents if scene.attrs(c)["kind"] == "receptacle"]
                    items = [_entity(scene, c) for c in contents if scene.attrs(c)["kind"] == "item"]
                    if receptacles:
                        entry["receptacles"] = receptacles
                    if items:
                        entry["items"] = items
                    locations.append(entry)
                places.append(
                    {
                        "name": place,
                        "role": scene.attrs(place)["role"],
                        "center": scene.attrs(place)["center"],
                        "locations": locations,
                    }
                )
            room_entry = {"name": room, "id": attrs["id"], "category": attrs["category"], "door": attrs["door"]}
            if attrs.get("centroid") is not None:
                room_entry["centroid"] = _vector(attrs["centroid"])
            room_entry["places"] = places
            rooms.append(room_entry)
        floors.append({"label": scene.attrs(floor)["label"], "rooms": rooms})
    data: dict[str, Any] = {
        "tgc_scene": FORMAT_VERSION,
        "name": scene.name,
        "floors": floors,
        "connections": [[a, b] for a, b in scene.edges("connects") if natural_key(a) < natural_key(b)],
    }
    vocabulary = scene.graph.nodes[scene.name].get("vocabulary")
    if vocabulary:
        data["vocabulary"] = {k: list(v) for k, v in vocabulary.items()}
    return data


def _entity(scene: SceneGraph, name: str) -> dict:
    attrs = scene.attrs(name)
    entry: dict[str, Any] = {"name": name, "class": attrs["cls"]}
    if attrs["kind"] == "receptacle":
        entry["openable"] = bool(attrs["openable"])
    else:
        entry["size"] = attrs["size"]
        holder = scene.supporter(name)
        if holder:
            entry["in"] = holder
    if attrs.get("position") is not None:
        entry["position"] = _vector(attrs["position"])
    return entry


def dump_scene(scene: SceneGraph, fmt: str) -> str:
    data = scene_to_data(scene)
    if fmt == "json":
        return json.dumps(data, indent=1) + "\n"
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
