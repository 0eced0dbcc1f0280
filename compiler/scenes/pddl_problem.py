"""Scene source: an official Taskography PDDL problem.

The problem's hierarchy facts (placeinroom, locationinplace, ...) and Taskography's object
names (room22_living_room, item6_cup_smallitem, location_Xneg101_Ypos21_place55_room22_floorB)
hold the whole scene; the agent's start, the bag slots and the goal belong to the task and are
returned beside it.
"""

from __future__ import annotations

import re
from collections import defaultdict
from dataclasses import dataclass, field

from tgc import ir
from tgc.errors import Source, TgcError
from tgc.pddl.reader import read_pddl
from tgc.scenes.model import SceneGraph

ROOM = re.compile(r"room([0-9]{1,18})_(.+)")  # at most 18 digits: a name is no integer bomb
CELL = re.compile(r"location_x(pos|neg)([0-9]{1,18})_y(pos|neg)([0-9]{1,18})_.*_floor(\w+)$")
PLACE_ROLE = re.compile(r"place\d+_(door|receptacle|item)")
RECEPTACLE = re.compile(r"receptacle\d+_(.+)")
ITEM = re.compile(r"item\d+_(.+)_(small|medium|large)item")
SIZES = {"smallitem": "small", "mediumitem": "medium", "largeitem": "large"}
# the init facts the scene is read from, with their arities
SCENE_FACTS = {
    "placeinroom": 2,
    "locationinplace": 2,
    "receptacleopeningtype": 1,
    "receptacleatlocation": 2,
    "itematlocation": 2,
    "roomplace": 2,
    "placelocation": 2,
    "inreceptacle": 2,
    "roomsconnected": 2,
    "inplace": 2,
    **dict.fromkeys(SIZES, 1),
}


@dataclass
class LoadedScene:
    """A scene, and what its source says of the task (only PDDL problems say anything)."""

    scene: SceneGraph
    problem: ir.Problem | None = None  # the file as read (unchecked)
    start: str | None = None  # the agent's start place
    goal: ir.Formula = ir.TRUE
    params: dict[str, str] = field(default_factory=dict)  # spec parameters the task implies (bag_slots)


def _scene_name(problem_name: str) -> str:
    head = problem_name.split("taskography")[0]
    return head or problem_name


def _cell(location: str) -> tuple[tuple[int, int], str]:
    m = CELL.match(location)
    if not m:
        return (0, 0), "a"
    x = int(m.group(2)) * (1 if m.group(1) == "pos" else -1)
    y = int(m.group(4)) * (1 if m.group(3) == "pos" else -1)
    return (x, y), m.group(5)


def scene_from_problem(source: Source) -> LoadedScene:
    problem = read_pddl(source)
    if not isinstance(problem, ir.Problem):
        raise TgcError(f"{source.name} is a PDDL domain, not a problem", hint="give a Taskography problem file")
    facts: dict[str, list[tuple[str, ...]]] = defaultdict(list)
    for atom in problem.init:
        arity = SCENE_FACTS.get(atom.predicate, len(atom.args))
        if len(atom.args) != arity:
            raise TgcError(
                f"'{atom.predicate}' takes {arity} argument{'s' * (arity != 1)}, here {len(atom.args)}",
                atom.span,
                "a Taskography problem's scene facts have the official domains' arities",
            )
        facts[atom.predicate].append(tuple(a.name for a in atom.args))
    of_type: dict[str, list[str]] = defaultdict(list)
    for o in problem.objects:
        of_type[o.type].append(o.name)
    if not of_type["room"]:
        raise TgcError.in_file(
            source.name,
            "the problem has no objects of type room",
            hint="a Taskography problem names its rooms, places and locations as objects",
        )

    name = _scene_name(problem.name)
    scene = SceneGraph(name, source.name)
    place_room = {p: r for p, r in facts["placeinroom"]}
    location_place = {loc: p for loc, p in facts["locationinplace"]}
    room_floor: dict[str, str] = {}
    for location, place in location_place.items():
        room = place_room.get(place)
        if room is not None:
            room_floor.setdefault(room, _cell(location)[1])
    for label in sorted(set(room_floor.values()) or {"a"}):
        scene.add_floor(label)
    for index, room in enumerate(of_type["room"]):
        m = ROOM.match(room)
        scene.add_room(
            room, f"floor{room_floor.get(room, 'a')}", int(m.group(1)) if m else index, m.group(2) if m else room
        )
    for place in of_type["place"]:
        if place not in place_room:
            raise TgcError.in_file(source.name, f"place '{place}' lies in no room (no placeinroom fact)")
        m = PLACE_ROLE.match(place)
        scene.add_place(place, place_room[place], m.group(1) if m else "place")
    for location in of_type["location"]:
        if location not in location_place:
            raise TgcError.in_file(source.name, f"location '{location}' lies in no place (no locationinplace fact)")
        scene.add_location(location, location_place[location], _cell(location)[0])
    openable = {r for (r,) in facts["receptacleopeningtype"]}
    receptacle_at = {r: loc for r, loc in facts["receptacleatlocation"]}
    for receptacle in of_type["receptacle"]:
        m = RECEPTACLE.match(receptacle)
        scene.add_receptacle(
            receptacle, receptacle_at.get(receptacle, ""), m.group(1) if m else receptacle, receptacle in openable
        )
    item_at = {i: loc for i, loc in facts["itematlocation"]}
    sizes = {i: SIZES[p] for p in SIZES for (i,) in facts[p]}
    for item in of_type["item"]:
        m = ITEM.match(item)
        size = sizes.get(item) or (m.group(2) if m else "small")
        scene.add_item(item, item_at.get(item, ""), m.group(1) if m else item, size)
    for place, room in facts["roomplace"]:
        scene.set_door(room, place)
    for location, place in facts["placelocation"]:
        scene.set_center(place, location)
    for item, receptacle in facts["inreceptacle"]:
        scene.support(receptacle, item)
    for a, b in facts["roomsconnected"]:
        scene.connect(a, b)
    if of_type["iclass"] or of_type["rclass"]:  # a lifted problem names the classes it plans with
        scene.graph.nodes[name]["vocabulary"] = {"items": of_type["iclass"], "receptacles": of_type["rclass"]}
    scene.check()
    start = next((p for _, p in facts["inplace"]), None)
    params = {"bag_slots": str(len(of_type["bagslot"]))} if of_type["bagslot"] else {}
    return LoadedScene(scene, problem, start, problem.goal, params)
