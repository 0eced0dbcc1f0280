"""Scene graphs: every source into one model, derivations, binding, CLI and errors."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from conftest import OFFICIAL_PDDL, ROOT, needs_official, run_tgc, solve_lama_first
from tgc import ir
from tgc.backends.pddl import render_domain, render_problem
from tgc.errors import Source, TgcError
from tgc.loading import load_domain, load_problem, parse_goal
from tgc.passes.bind import Task, bind
from tgc.scenes.generator import PRESETS, generate
from tgc.scenes.load import load_scene
from tgc.scenes.scenefile import dump_scene, load_scene_file
from tgc.validate import parse_plan, validate_plan

FLAT = ROOT / "examples" / "scenes" / "flat.yaml"


def gibson_dict() -> dict:
    """A scene graph in the Gibson 3DSG format (Armeni et al.): building, room and object dicts."""

    def room(i, category, floor, location):
        return {
            "id": i,
            "scene_category": category,
            "floor_number": floor,
            "location": np.array(location),
            "size": np.array([4.0, 4.0, 2.5]),
            "volume": 40.0,
            "parent_building": 7,
        }

    def obj(i, cls, location, parent):
        return {
            "id": i,
            "class_": cls,
            "location": np.array(location),
            "size": np.array([0.5, 0.5, 0.5]),
            "volume": 0.125,
            "parent_room": parent,
            "action_affordance": ["pick", "place"],
            "material": [None, None],
            "tactile_texture": None,
            "visual_texture": None,
        }

    return {
        "building": {
            "id": 7,
            "name": "Tinyville",
            "floor_area": 80.0,
            "num_floors": 2,
            "num_rooms": 3,
            "num_objects": 6,
            "reference_point": np.zeros(3),
        },
        "room": {
            1: room(1, "kitchen", "A", [0.0, 0.0, 1.0]),
            2: room(2, "living_room", "A", [5.0, 0.0, 1.0]),
            3: room(3, "bedroom", "B", [5.0, 1.0, 4.0]),
        },
        "object": {
            10: obj(10, "refrigerator", [1.0, 1.0, 1.0], 1),
            11: obj(11, "apple", [1.5, 1.2, 1.4], 1),
            12: obj(12, "couch", [5.5, 0.5, 0.5], 2),
            13: obj(13, "book", [4.0, -1.5, 0.1], 2),
            14: obj(14, "person", [5.0, 0.0, 1.0], 2),
            15: obj(15, "bed", [5.0, 2.0, 3.5], 3),
        },
        "camera": {},
        "panorama": {},
    }


@pytest.fixture
def gibson_file(tmp_path) -> Path:
    path = tmp_path / "3DSceneGraph_Tinyville.npz"
    np.savez_compressed(path, output=gibson_dict())
    return path


def test_gibson_npz(gibson_file):
    scene = load_scene(gibson_file).scene
    assert scene.name == "tinyville"
    # places: three doors, the lone book, three receptacles; locations: their centres and the apple's
    assert scene.counts() == {"floor": 2, "room": 3, "place": 7, "location": 8, "receptacle": 3, "item": 2}
    assert scene.of_kind("room") == ["room1_kitchen", "room2_living_room", "room3_bedroom"]
    # the apple is 0.6 m from the refrigerator: supported; the book is 2.1 m from the couch: not
    assert list(scene.edges("supports")) == [("receptacle10_refrigerator", "item11_apple_smallitem")]
    assert "place3_item13_book" in scene.of_kind("place")
    assert scene.attrs("room1_kitchen")["door"] == "place0_door_room1_kitchen"
    assert scene.attrs("receptacle10_refrigerator")["openable"] and not scene.attrs("receptacle12_couch")["openable"]
    # a spanning tree on floor a, one link up to floor b
    assert sorted(scene.edges("connects")) == sorted(
        [
            ("room1_kitchen", "room2_living_room"),
            ("room2_living_room", "room1_kitchen"),
            ("room2_living_room", "room3_bedroom"),
            ("room3_bedroom", "room2_living_room"),
        ]
    )
    assert "location_xpos15_ypos12_place4_room1_floora" in scene.of_kind("location")  # the apple's cell, 0.1 m grid
    coarse = load_scene(gibson_file, voxel=0.5).scene
    assert "location_xpos3_ypos2_place4_room1_floora" in coarse.of_kind("location")


def test_hostile_pickle_is_refused_and_not_run(tmp_path):
    marker = tmp_path / "pwned"

    class Evil:
        def __reduce__(self):
            return (os.system, (f"touch {marker}",))

    path = tmp_path / "evil.npz"
    np.savez(path, output=np.array({"room": Evil()}, dtype=object), allow_pickle=True)
    result = run_tgc("scene", "info", path)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert result.stderr.startswith(f"{path}: error: refused to load")
    assert not marker.exists()


@pytest.mark.parametrize(
    "damage,message",
    [
        ("truncate", "not a readable .npz archive"),
        ("no output", "the archive has no 'output' array"),
        ("missing key", "the scene graph has no 'object'"),
        ("dangling parent", "object 13 (book) names room 9, which the scene does not have"),
        ("unknown class", "object 13 has the unknown class 'bookk'"),
    ],
)
def test_broken_gibson_files(tmp_path, gibson_file, damage, message):
    data = gibson_dict()
    path = tmp_path / "broken.npz"
    if damage == "truncate":
        path.write_bytes(gibson_file.read_bytes()[:300])
    elif damage == "no output":
        np.savez(path, something=np.zeros(3))
    else:
        if damage == "missing key":
            del data["object"]
        elif damage == "dangling parent":
            data["object"][13]["parent_room"] = 9
        else:
            data["object"][13]["class_"] = "bookk"
        np.savez_compressed(path, output=data)
    result = run_tgc("scene", "info", path)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert message in result.stderr and str(path) in result.stderr


def test_spark_dsg_scene(tmp_path):
    dsg = pytest.importorskip("spark_dsg")
    graph = dsg.DynamicSceneGraph()
    symbol = dsg.NodeSymbol

    def add(layer, key, index, name, position, attributes):
        attrs = attributes()
        attrs.position = np.array(position, dtype=float)
        attrs.name = name
        graph.add_node(layer, symbol(key, index), attrs)

    add(dsg.DsgLayers.BUILDINGS, "B", 0, "office", [0, 0, 0], dsg.SemanticNodeAttributes)
    add(dsg.DsgLayers.ROOMS, "R", 1, "kitchen", [0, 0, 0], dsg.RoomNodeAttributes)
    add(dsg.DsgLayers.ROOMS, "R", 2, "living_room", [6, 0, 0], dsg.RoomNodeAttributes)
    add(dsg.DsgLayers.PLACES, "p", 1, "", [1, 1, 0], dsg.PlaceNodeAttributes)
    add(dsg.DsgLayers.OBJECTS, "O", 1, "refrigerator", [1, 1, 1], dsg.ObjectNodeAttributes)
    add(dsg.DsgLayers.OBJECTS, "O", 2, "apple_3", [1.2, 1.1, 1.4], dsg.ObjectNodeAttributes)
    add(dsg.DsgLayers.OBJECTS, "O", 3, "couch", [6, 1, 0.5], dsg.ObjectNodeAttributes)
    for a, b in [
        (("B", 0), ("R", 1)),
        (("B", 0), ("R", 2)),
        (("R", 1), ("R", 2)),
        (("R", 1), ("p", 1)),
        (("p", 1), ("O", 1)),
        (("p", 1), ("O", 2)),
        (("R", 2), ("O", 3)),
    ]:
        assert graph.insert_edge(symbol(*a), symbol(*b))
    path = tmp_path / "hydra.json"
    graph.save(str(path), include_mesh=False)
    scene = load_scene(path).scene
    assert scene.name == "office"
    assert scene.counts()["room"] == 2 and scene.counts()["receptacle"] == 2 and scene.counts()["item"] == 1
    assert list(scene.edges("supports")) == [("receptacle1_refrigerator", "item2_apple_smallitem")]
    assert ("room1_kitchen", "room2_living_room") in set(scene.edges("connects"))


def test_raw_scene_file_and_a_plan_on_it(tmp_path):
    scene = load_scene(FLAT).scene
    assert set(scene.edges("supports")) == {
        ("receptacle12_dining_table", "item20_apple_smallitem"),
        ("receptacle11_sink", "item21_cup_smallitem"),
        ("receptacle13_bed", "item23_teddy_bear_mediumitem"),
    }
    domain = load_domain("rearrangement")
    goal = parse_goal("inreceptacle(item20_apple_smallitem, receptacle10_refrigerator)", domain)
    problem = bind(domain, scene, Task({}, goal))
    assert (
        ir.Atom("inreceptacle", (ir.Constant("item20_apple_smallitem"), ir.Constant("receptacle12_dining_table")))
        in problem.init
    )
    (tmp_path / "d.pddl").write_text(render_domain(domain))
    (tmp_path / "p.pddl").write_text(render_problem(problem))
    plan = parse_plan(Source("plan", solve_lama_first(tmp_path / "d.pddl", tmp_path / "p.pddl", tmp_path / "fd")))
    assert validate_plan(domain, problem, plan)
    assert any(step.action == "openreceptacle" for step in plan)  # the refrigerator opens first


def test_scene_file_schema_errors_point_into_the_file(tmp_path):
    text = FLAT.read_text().replace("centroid: [6.0, 0.0, 0.0]", "centroid: [6.0, 0.0]")
    with pytest.raises(TgcError) as err:
        load_scene_file(Source("flat.yaml", text))
    assert "rooms/1/centroid" in err.value.message and "is too short" in err.value.message
    assert str(err.value.span) == "flat.yaml:8:56"


def test_disconnected_rooms(tmp_path):
    text = FLAT.read_text().replace("objects:", "connections: [[1, 2]]\nobjects:")
    with pytest.raises(TgcError, match="the rooms are not connected: room3_bedroom cannot be reached"):
        load_scene_file(Source("flat.yaml", text))


@needs_official
def test_convert_is_lossless(tmp_path):
    path = OFFICIAL_PDDL / "taskographyv5tiny5bagslots5scrub" / "problem3.pddl"
    loaded = load_scene(path)
    for fmt in ("yaml", "json"):
        out = tmp_path / f"scene.{fmt}"
        assert run_tgc("scene", "convert", path, "--to", fmt, "--out", out).returncode == 0
        again = load_scene(out).scene
        assert dump_scene(again, "yaml") == dump_scene(loaded.scene, "yaml")
        domain = load_domain("lifted-courier", loaded.params)
        task = Task({"start": loaded.start}, loaded.goal)
        assert set(bind(domain, again, task).init) == set(loaded.problem.init)
    assert json.loads((tmp_path / "scene.json").read_text())["tgc_scene"] == 1


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_generator_is_deterministic(preset, tmp_path):
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    for out in (a, b):
        assert run_tgc("scene", "generate", "--preset", preset, "--seed", "7", "--out", out).returncode == 0
    assert a.read_bytes() == b.read_bytes()
    assert dump_scene(generate(preset, 8), "yaml") != a.read_text()


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_generator_statistics_follow_the_preset(preset):
    p = PRESETS[preset]
    scenes = [generate(preset, seed) for seed in range(100)]
    rooms = [s.counts()["room"] for s in scenes]
    receptacles = [s.counts()["receptacle"] for s in scenes]
    items = [s.counts()["item"] for s in scenes]
    for values, count in ((rooms, p.rooms), (receptacles, p.receptacles), (items, p.items)):
        assert count.low <= min(values) and max(values) <= count.high
        assert abs(sum(values) / len(values) - count.mean) <= 0.15 * count.mean
    assert {s.counts()["floor"] for s in scenes} == set(p.floors)


def test_scene_cli(tmp_path, gibson_file):
    info = run_tgc("scene", "info", gibson_file)
    assert info.returncode == 0 and "rooms        3" in info.stdout and "(gibson)" in info.stdout
    png = tmp_path / "scene.png"
    assert run_tgc("scene", "draw", FLAT, "--out", png).returncode == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    out = tmp_path / "out"
    compiled = run_tgc(
        "compile",
        "courier",
        "--scene",
        gibson_file,
        "--param",
        "bag_slots=2",
        "--input",
        "start=place1_door_room2_living_room",
        "--goal",
        "inreceptacle(item13_book_smallitem, receptacle15_bed)",
        "--out",
        out,
    )
    assert compiled.returncode == 0, compiled.stderr
    problem = (out / "problem.pddl").read_text()
    assert "(inplace robot place1_door_room2_living_room)" in problem and "bagslot2 - bagslot" in problem
    assert "(smallitem item13_book_smallitem)" in problem
    assert "(:goal (inreceptacle item13_book_smallitem receptacle15_bed))" in problem


def test_bad_scene_inputs(tmp_path):
    result = run_tgc(
        "compile", "rearrangement", "--scene", FLAT, "--input", "start=place5_item22_book", "--out", tmp_path
    )
    assert result.returncode == 2 and "input start=place5_item22_book is not a place of the scene" in result.stderr
    result = run_tgc(
        "compile", "rearrangement", "--scene", FLAT, "--input", "start=place3_item22_book", "--out", tmp_path
    )
    assert "does not fit: exists(r: room): door(start, r) is false of it" in result.stderr  # the condition it fails
    result = run_tgc("scene", "info", tmp_path / "nothing.yaml")
    assert result.returncode == 2 and "no such file" in result.stderr
    (tmp_path / "odd.txt").write_text("hello")
    result = run_tgc("scene", "info", tmp_path / "odd.txt")
    assert result.returncode == 2 and "cannot tell what kind of scene file" in result.stderr


VISIT = """\
domain: visit
types: [robot, room]
predicates:
  at: "r: robot, x: room"
  door: "x, y: room"
  seen: "x: room"
actions:
  go:
    parameters: "r: robot, x, y: room"
    precondition: at(r, x) and door(x, y)
    effect: at(r, y) and not at(r, x) and seen(y)
scene:
  objects:
    robot: [rover]
    room: room
  facts:
    door(x, y): connected(x, y)
    at(r, x): "x == {first}"
"""


def test_a_new_domain_binds_scenes_without_python(tmp_path):
    spec = tmp_path / "visit.yaml"
    spec.write_text(VISIT.replace("{first}", "room1_kitchen"))
    out = tmp_path / "out"
    result = run_tgc("compile", spec, "--scene", FLAT, "--goal", "seen(room3_bedroom)", "--out", out)
    assert result.returncode == 0, result.stderr
    text = (out / "problem.pddl").read_text()
    assert "(at rover room1_kitchen)" in text and "(door room2_living_room room3_bedroom)" in text


def test_binding_errors_in_a_spec(tmp_path):
    spec = tmp_path / "visit.yaml"
    spec.write_text(VISIT.replace("{first}", "room1_kitchen").replace("connected(x, y)", "conected(x, y)"))
    result = run_tgc("compile", "visit.yaml", "--scene", FLAT, "--out", tmp_path / "o", cwd=tmp_path)
    assert result.returncode == 2
    assert "visit.yaml:17:17: error: unknown scene relation 'conected'" in result.stderr
    assert "did you mean connected?" in result.stderr
    spec.write_text(VISIT.replace("{first}", "room1_kitchen").replace("room: room\n", "room: rooms\n"))
    result = run_tgc("compile", spec, "--scene", FLAT, "--out", tmp_path / "o")
    assert result.returncode == 2 and "unknown scene kind 'rooms'" in result.stderr


def test_pddl_domain_cannot_bind_a_scene(tmp_path):
    (tmp_path / "d.pddl").write_text("(define (domain d) (:predicates (p)))")
    result = run_tgc("compile", tmp_path / "d.pddl", "--scene", FLAT, "--out", tmp_path / "o")
    assert result.returncode == 2 and "does not say how to bind a scene" in result.stderr


def test_source_detection_reads_content_not_names(tmp_path, gibson_file):
    disguised = tmp_path / "scene.yaml"
    disguised.write_bytes(gibson_file.read_bytes())
    assert load_scene(disguised).scene.name == "tinyville"


def test_plan_straight_from_a_scene_plans_the_problem_compile_writes(tmp_path):
    """`tgc plan DOMAIN --scene S --goal G` plans the problem `tgc compile --scene` writes: the
    same plan, valid on it; a problem and a scene together, or neither, is one clear error."""
    goal = "inreceptacle(item20_apple_smallitem, receptacle10_refrigerator)"
    direct = run_tgc("plan", "rearrangement", "--scene", FLAT, "--goal", goal, "--scrub", "--json")
    assert direct.returncode == 0, direct.stderr
    compiled = run_tgc("compile", "rearrangement", "--scene", FLAT, "--goal", goal, "--out", tmp_path)
    assert compiled.returncode == 0, compiled.stderr
    again = run_tgc("plan", "rearrangement", tmp_path / "problem.pddl", "--scrub", "--json")
    assert json.loads(direct.stdout)["plan"] == json.loads(again.stdout)["plan"]
    domain = load_domain("rearrangement")
    problem = load_problem(tmp_path / "problem.pddl", domain)
    assert validate_plan(domain, problem, parse_plan(Source("plan", "\n".join(json.loads(direct.stdout)["plan"]))))
    both = run_tgc("plan", "rearrangement", tmp_path / "problem.pddl", "--scene", FLAT)
    neither = run_tgc("plan", "rearrangement")
    stray = run_tgc("plan", "rearrangement", tmp_path / "problem.pddl", "--goal", goal)
    for result, message in ((both, "not both"), (neither, "give a PROBLEM file, or --scene"), (stray, "--goal")):
        assert result.returncode == 2 and message in result.stderr and "Traceback" not in result.stderr


def test_a_scene_graphs_cached_views_follow_its_changes():
    """of_kind and relations are computed once and dropped on a change; of_kind's list is the
    caller's own."""
    scene = load_scene(FLAT).scene
    rooms = scene.of_kind("room")
    rooms.append("not-a-room")
    assert "not-a-room" not in scene.of_kind("room")
    before = len(scene.relations()["parent"])
    floor = scene.parent(scene.of_kind("room")[0])
    scene.add_room("room99_attic", floor, 99, "attic")
    assert "room99_attic" in scene.of_kind("room") and len(scene.relations()["parent"]) == before + 1
    assert ("room99_attic", floor) in scene.relations()["within"]


def test_json_strings_full_of_brackets_are_not_nesting(tmp_path):
    scene = json.loads(json.dumps({"tgc_scene": 1, "name": "[" * 300, "rooms": [], "objects": []}))
    path = tmp_path / "s.json"
    path.write_text(json.dumps(scene))
    result = run_tgc("scene", "info", path)
    assert "nested deeper" not in result.stderr and "Traceback" not in result.stderr


@pytest.mark.parametrize("escaped", [False, True], ids=["no escapes", "escapes"])
def test_json_nesting_is_measured_outside_strings_with_and_without_escapes(escaped):
    """read_json's nesting check cuts a text without backslashes to its quotes and brackets
    first; one with them goes through the escape-aware pattern: the same verdicts either way."""
    from tgc.errors import Source, TgcError
    from tgc.limits import MAX_NESTING, read_json

    label = ('a\\"' if escaped else "a") + "]" * 300 + "[" * 300  # brackets in a string, unbalanced
    shallow = '{"name": "%s", "list": %s}' % (label, "[" * (MAX_NESTING - 2) + "]" * (MAX_NESTING - 2))
    assert read_json(Source("s.json", shallow))["name"].endswith("[")
    deep = '{"name": "%s", "list": %s}' % (label, "[" * (MAX_NESTING + 1) + "]" * (MAX_NESTING + 1))
    with pytest.raises(TgcError, match="nested deeper"):
        read_json(Source("s.json", deep))
