"""A user's own domain, scene and files end to end: the official PDDL files with SCRUB and the
learned planners, relations files for any domain, and no silent failure in between."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from conftest import OFFICIAL_PDDL, ROOT, assert_bad_input, needs_official, tgc_in_process

CARRY = ROOT / "examples" / "authoring" / "carry.yaml"
CARRY_PROBLEM = ROOT / "examples" / "authoring" / "problem.pddl"
OFFICIAL_DOMAIN = OFFICIAL_PDDL / "taskographyv2tiny1scrub.pddl"
OFFICIAL_PROBLEM = OFFICIAL_PDDL / "taskographyv2tiny1scrub_test" / "problem90.pddl"


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


@needs_official
@pytest.mark.parametrize(
    "args",
    [
        ["plan", OFFICIAL_DOMAIN, OFFICIAL_PROBLEM, "--scrub", "--timeout", "60"],
        ["plan", OFFICIAL_DOMAIN, OFFICIAL_PROBLEM, "--planner", "random+seek", "--timeout", "60"],
        ["scrub", OFFICIAL_DOMAIN, OFFICIAL_PROBLEM, "--out", "{tmp}/scrubbed.pddl"],
        ["compile", OFFICIAL_DOMAIN, "--scene", OFFICIAL_PROBLEM, "--out", "{tmp}/out"],
    ],
    ids=lambda args: " ".join(str(a) for a in args[:1] + args[3:4]),
)
def test_official_domain_files_take_their_builtins_sections(tmp_path, args):
    code, _, stderr = tgc_in_process(*(str(a).replace("{tmp}", str(tmp_path)) for a in args), deadline=120)
    assert code == 0, stderr
    assert stderr.count("is the built-in domain 'rearrangement'") <= 1


def pddl_carry(tmp_path) -> tuple[Path, Path]:
    """carry.yaml compiled to PDDL: a domain that is no built-in, with no sections of its own."""
    code, _, stderr = tgc_in_process("compile", CARRY, "--problem", CARRY_PROBLEM, "--out", tmp_path)
    assert code == 0, stderr
    return tmp_path / "domain.pddl", tmp_path / "problem.pddl"


def test_a_domain_without_relations_names_both_ways_to_give_them(tmp_path):
    domain, problem = pddl_carry(tmp_path)
    code, _, stderr = tgc_in_process("scrub", domain, problem, "--out", tmp_path / "s.pddl")
    assert_bad_input(code, stderr, "does not declare the relations SCRUB follows", "--relations FILE.yaml", "spec")
    assert "is the built-in" not in stderr


def test_a_relations_file_gives_any_domain_scrub_and_scene_sections(tmp_path):
    domain, problem = pddl_carry(tmp_path)
    relations = write(
        tmp_path / "relations.yaml", "scrub:\n  keep: [robot]\n  follow: [at, lies]\n  connectivity: [door]\n"
    )
    for spec in (domain, CARRY):  # a PDDL domain, and a YAML spec that has no scrub: section
        code, stdout, stderr = tgc_in_process("plan", spec, problem, "--relations", relations, "--scrub")
        assert code == 0 and "status: solved, length 12" in stdout, stderr


@pytest.mark.parametrize(
    "text,message",
    [
        ("scrubb:\n  keep: [robot]\n", "relations.yaml:1:1: error: unknown key 'scrubb'"),
        ("scrub:\n  follow: [att]\n", "relations.yaml:2:12: error: unknown predicate 'att'"),
        ("scene:\n  objects: {room: roomz}\n", "unknown scene kind 'roomz'"),
        ("{}\n", "needs a 'scene:' or a 'scrub:' section"),
    ],
)
def test_a_bad_relations_file(tmp_path, text, message):
    domain, problem = pddl_carry(tmp_path)
    relations = write(tmp_path / "relations.yaml", text)
    code, _, stderr = tgc_in_process("plan", domain, problem, "--relations", relations)
    assert_bad_input(code, stderr, message)


# ---------------------------------------------------------------- a domain of the tests' own

FLAT = ROOT / "examples" / "scenes" / "flat.yaml"
EXAMPLE = ROOT / "examples" / "wipe"
# the shipped example domain, without its scrub: section (tests add their own), the table class a
# parameter of the tests
WIPE = (EXAMPLE / "wipe.yaml").read_text().split("\nscrub:")[0].replace("classof(t, dining_table)", "classof(t, TABLE)")


def wipe_spec(tmp_path, table: str = "dining_table", **replace: str) -> Path:
    text = WIPE.replace("TABLE", table)
    for old, new in replace.items():
        text = text.replace(old, new)
    return write(tmp_path / "wipe.yaml", text)


@pytest.mark.parametrize("spelling", ["dining_table", "diningtable"])
def test_classes_bind_in_either_spelling(tmp_path, spelling):
    goal = "clean(receptacle12_dining_table)"
    code, _, stderr = tgc_in_process(
        "compile", wipe_spec(tmp_path, spelling), "--scene", FLAT, "--goal", goal, "--out", tmp_path / "o"
    )
    assert code == 0, stderr
    problem = (tmp_path / "o" / "problem.pddl").read_text()
    assert "(table receptacle12_dining_table)" in problem and "(dirty receptacle12_dining_table)" in problem
    code, stdout, stderr = tgc_in_process(
        "plan", wipe_spec(tmp_path, spelling), tmp_path / "o" / "problem.pddl", "--planner", "fd-opt-lmcut"
    )
    assert code == 0 and "(wipe robot sponge1 receptacle12_dining_table" in stdout, stderr


def test_an_unknown_class_is_an_error_with_a_suggestion(tmp_path):
    code, _, stderr = tgc_in_process(
        "compile", wipe_spec(tmp_path, "dinning_table"), "--scene", FLAT, "--out", tmp_path
    )
    assert_bad_input(code, stderr, "wipe.yaml:52:26: error: unknown class 'dinning_table'", "did you mean diningtable")


def test_a_name_nothing_binds_is_an_error_at_its_place(tmp_path):
    spec = wipe_spec(tmp_path, **{"sink(s): classof(s, sink)": "sink(s): classof(d, sink)"})
    code, _, stderr = tgc_in_process("compile", spec, "--scene", FLAT, "--out", tmp_path / "o")
    assert_bad_input(code, stderr, "wipe.yaml:53:22: error: 'd' is bound by nothing", "scene.inputs; inputs: start")


SAMPLER = (EXAMPLE / "wipe-sampler.yaml").read_text().split("suite:")[0]  # tests set their own sizes


def test_a_sampler_typo_is_an_error_at_its_place_before_any_scene_loads(tmp_path):
    wipe_spec(tmp_path)
    sampler = write(tmp_path / "wipe-sampler.yaml", SAMPLER.replace("classof(t,", "clasof(t,"))
    code, _, stderr = tgc_in_process("sample", sampler, "--generate", "tiny", "--out", tmp_path / "o", deadline=5)
    assert_bad_input(code, stderr, "wipe-sampler.yaml:14:11: error: unknown scene relation 'clasof'", "classof")


@pytest.mark.parametrize(
    "edit,message",
    [
        (
            ("literal: clean(t)", "literal: claen(t)"),
            "wipe-sampler.yaml:10:12: error: domain 'wipe' has no predicate 'claen'",
        ),
        (("input: start", "input: begin"), "wipe-sampler.yaml:8:10: error: domain 'wipe' has no scene input 'begin'"),
        (
            ("domain: wipe.yaml", "domain: wipes.yaml"),
            "wipe-sampler.yaml:3:9: error: cannot find the domain 'wipes.yaml'",
        ),
        (("{t: receptacle}", "{t: room}"), "'t' ranges over the scene's room entities"),
    ],
)
def test_a_sampler_is_checked_against_its_domain_first(tmp_path, edit, message):
    wipe_spec(tmp_path)
    sampler = write(tmp_path / "wipe-sampler.yaml", SAMPLER.replace(*edit))
    code, _, stderr = tgc_in_process("sample", sampler, "--generate", "tiny", "--out", tmp_path / "o", deadline=5)
    assert_bad_input(code, stderr, message)


def test_a_samplers_domain_is_found_beside_it_from_any_directory(tmp_path, monkeypatch):
    (tmp_path / "specs").mkdir()
    wipe_spec(tmp_path / "specs")
    sampler = write(tmp_path / "specs" / "wipe-sampler.yaml", SAMPLER)
    monkeypatch.chdir(tmp_path)
    code, stdout, stderr = tgc_in_process(
        "sample", sampler, "--generate", "tiny", "--out", tmp_path / "o", deadline=120
    )
    assert code == 0, stderr
    problem = next((tmp_path / "o" / "test").glob("problem*.pddl")).read_text()
    assert "(:domain wipe)" in problem and "(clean receptacle" in problem
    # generated scenes without a dining table cannot give these tasks: others take their place
    manifest = json.loads((tmp_path / "o" / "manifest.json").read_text())
    skipped = manifest["skipped_scenes"]
    assert skipped and all("gives only 0 distinct goal(s)" in s["reason"] for s in skipped)
    assert f"{len(skipped)} scene(s) skipped" in stdout
    assert [p["split"] for p in manifest["problems"]].count("test") == 55
    assert not {s["scene"] for s in skipped} & {p["scene"] for p in manifest["problems"]}


def test_suite_sizes_from_the_sampler_and_the_command_line(tmp_path):
    wipe_spec(tmp_path)
    sizes = "suite:\n  train: {problems: 2, scenes: 1}\n  test: {problems: 3, scenes: 2}\n"
    sampler = write(tmp_path / "wipe-sampler.yaml", SAMPLER + sizes)
    out = tmp_path / "o"
    code, _, stderr = tgc_in_process("sample", sampler, "--generate", "tiny", "--test-problems", "4", "--out", out)
    assert code == 0, stderr
    manifest = json.loads((out / "manifest.json").read_text())
    parts = [p["split"] for p in manifest["problems"]]
    assert parts.count("train") == 2 and parts.count("test") == 4
    assert len({p["scene"] for p in manifest["problems"] if p["split"] == "test"}) == 2
    assert manifest["suite"] == "wipe"  # a sampler's suite is named by its sampler: key
    bad = write(tmp_path / "bad-sampler.yaml", SAMPLER + "suite:\n  train: {problems: 0}\n")
    code, _, stderr = tgc_in_process("sample", bad, "--generate", "tiny", "--out", out)
    assert_bad_input(code, stderr, "bad-sampler.yaml:16:21: error: suite.train.problems must be a positive number")


# ---------------------------------------------------------------- Spark-DSG, the spark_dsg way


def hydra_graph(path: Path) -> Path:
    """A scene graph built with spark_dsg's API as Hydra builds one: labelspaces in the metadata,
    integer semantic labels, node names like O(0), bounding boxes, a places layer; saved with save()."""
    dsg = pytest.importorskip("spark_dsg")
    import numpy as np

    graph = dsg.DynamicSceneGraph()
    objects = {0: "table", 1: "cup", 2: "sink", 3: "plate", 4: "cabinet"}
    graph.set_labelspace(dsg.Labelspace(objects), dsg.DsgLayers.OBJECTS)
    graph.set_labelspace(dsg.Labelspace({0: "kitchen", 1: "living room"}), dsg.DsgLayers.ROOMS)

    def add(layer, symbol, attrs, index, position, label=None, size=None):
        attrs.position = np.array(position, dtype=float)
        attrs.name = f"{symbol}({index})"
        if label is not None:
            attrs.semantic_label = label
        if size is not None:
            attrs.bounding_box = dsg.BoundingBox(np.array(size, dtype=float), np.array(position, dtype=float))
        graph.add_node(layer, dsg.NodeSymbol(symbol, index), attrs)

    for index, (label, position) in enumerate([(0, [0, 0, 0]), (1, [6, 0, 0])]):
        add(dsg.DsgLayers.ROOMS, "R", dsg.RoomNodeAttributes(), index, position, label)
        add(dsg.DsgLayers.PLACES, "p", dsg.PlaceNodeAttributes(), index, position)
        graph.insert_edge(dsg.NodeSymbol("p", index), dsg.NodeSymbol("R", index))
    graph.insert_edge(dsg.NodeSymbol("R", 0), dsg.NodeSymbol("R", 1))
    add(dsg.DsgLayers.PLACES, "p", dsg.PlaceNodeAttributes(), 2, [3.0, 2.0, 0.0])  # a second kitchen place
    graph.insert_edge(dsg.NodeSymbol("p", 2), dsg.NodeSymbol("R", 0))
    for index, (label, place, position, size) in enumerate(
        [
            (0, 0, [0.5, 0.0, 0.7], [1.2, 0.8, 0.7]),  # table: dining_table, by synonym
            (1, 0, [0.5, 0.1, 0.8], [0.1, 0.1, 0.1]),  # cup
            (2, 1, [6.2, 0.0, 0.9], [0.6, 0.5, 0.3]),  # sink
            (3, 2, [3.1, 2.0, 0.1], [0.2, 0.2, 0.02]),  # plate, on the floor: a small item of its own class
            (4, 1, [6.5, 1.0, 1.0], [1.0, 0.5, 2.0]),  # cabinet: a receptacle of its own class
        ]
    ):
        add(dsg.DsgLayers.OBJECTS, "O", dsg.ObjectNodeAttributes(), index, position, label, size)
        graph.insert_edge(dsg.NodeSymbol("O", index), dsg.NodeSymbol("p", place))
    graph.save(str(path), include_mesh=False)
    return path


def test_a_hydra_graph_reads_with_its_labelspaces(tmp_path):
    path = hydra_graph(tmp_path / "hydra.json")
    code, _, stderr = tgc_in_process("scene", "convert", path, "--out", tmp_path / "scene.yaml")
    assert code == 0, stderr
    scene = (tmp_path / "scene.yaml").read_text()
    # the graph's own places are kept (the one nearest a room's centre its door), not derived
    code, stdout, _ = tgc_in_process("scene", "info", path)
    assert code == 0 and "places       3" in stdout
    full = yaml.safe_load(scene)
    kitchen = full["floors"][0]["rooms"][0]
    assert [p["role"] for p in kitchen["places"]] == ["door", "place"]
    plate_place = next(
        p for p in kitchen["places"] for loc in p["locations"] for i in loc.get("items", []) if "plate" in i["name"]
    )
    assert plate_place["role"] == "place"
    for name in ("room0_kitchen", "room1_living_room", "receptacle0_dining_table", "item1_cup_smallitem",
                 "receptacle2_sink", "item3_plate_smallitem", "receptacle4_cabinet"):  # fmt: skip
        assert name in scene, name
    goal = "inreceptacle(item3_plate_smallitem, receptacle4_cabinet)"
    code, stdout, stderr = tgc_in_process(
        "compile", "rearrangement", "--scene", path, "--goal", goal, "--out", tmp_path
    )
    assert code == 0, stderr
    code, stdout, stderr = tgc_in_process("plan", "rearrangement", tmp_path / "problem.pddl", "--scrub")
    assert code == 0 and "status: solved" in stdout, stderr


def test_a_hydra_graph_of_own_classes_binds_a_lifted_domain(tmp_path):
    path = hydra_graph(tmp_path / "hydra.json")
    goal = "classrelation(plate, cabinet)"
    code, _, stderr = tgc_in_process(
        "compile", "lifted-rearrangement", "--scene", path, "--goal", goal, "--out", tmp_path
    )
    assert code == 0, stderr
    assert "(itemclass item3_plate_smallitem plate)" in (tmp_path / "problem.pddl").read_text()


def test_a_sampled_folder_stands_alone_for_bench(tmp_path, monkeypatch):
    """The domain extends a file of its own; the folder is benched from elsewhere after a move."""
    specs = tmp_path / "specs"
    (specs / "common").mkdir(parents=True)
    head, _, tail = WIPE.replace("TABLE", "dining_table").partition("actions:")
    write(specs / "common" / "wipe-base.yaml", head)
    write(specs / "wipe.yaml", "domain: wipe\nextends: common/wipe-base.yaml\nactions:" + tail.split("scene:")[0])
    # the scene section stays in the base: inherited through extends
    base = (
        (specs / "common" / "wipe-base.yaml").read_text()
        + "scene:"
        + WIPE.split("scene:")[1].replace("TABLE", "dining_table")
    )
    write(specs / "common" / "wipe-base.yaml", base)
    sampler = write(
        specs / "wipe-sampler.yaml",
        SAMPLER + "suite:\n  train: {problems: 1, scenes: 1}\n  test: {problems: 2, scenes: 2}\n",
    )
    monkeypatch.chdir(specs)
    code, _, stderr = tgc_in_process("sample", sampler, "--generate", "tiny", "--out", tmp_path / "suite")
    assert code == 0, stderr
    moved = tmp_path / "elsewhere" / "suite"
    moved.parent.mkdir()
    (tmp_path / "suite").rename(moved)
    (specs / "wipe.yaml").unlink()  # nothing outside the folder is needed any more
    other = tmp_path / "other"
    other.mkdir()
    monkeypatch.chdir(other)
    code, stdout, stderr = tgc_in_process(
        "bench", "--suite", moved, "--planners", "fd-lama-first", "--db", "r.sqlite", "--quiet", deadline=120
    )
    assert code == 0 and "2 run (2 solved)" in stdout, stdout + stderr


# the example's scrub: section, and one that misses the sink (no relation of the goal's table leads to it)
SCRUB = "\nscrub:" + (EXAMPLE / "wipe.yaml").read_text().split("\nscrub:")[1]
SCRUB_MISSING_THE_SINK = SCRUB.replace("keep: [robot, sponge, receptacle]", "keep: [robot, sponge]")


def test_scrub_check_finds_what_a_scrub_section_misses(tmp_path):
    """Wetting the sponge needs a sink, which no relation of the goal's table leads to."""
    spec = write(tmp_path / "wipe.yaml", WIPE.replace("TABLE", "dining_table") + SCRUB_MISSING_THE_SINK)
    sampler = write(tmp_path / "wipe-sampler.yaml", SAMPLER)
    code, stdout, stderr = tgc_in_process("scrub", "--check", spec, "--sampler", sampler, "--problems", "2")
    assert code == 1, stderr
    assert stdout.count("plan lost") == 2 and "would keep them: keep: receptacle" in stdout
    assert "0 of 2 problems keep their optimal plans" in stdout
    spec.write_text(WIPE.replace("TABLE", "dining_table") + SCRUB)
    code, stdout, stderr = tgc_in_process("scrub", "--check", spec, "--sampler", sampler, "--problems", "2")
    assert code == 0 and "2 of 2 problems keep their optimal plans" in stdout, stdout + stderr


def test_scrub_check_needs_an_optimal_planner_and_a_sampler(tmp_path):
    spec = write(tmp_path / "wipe.yaml", WIPE.replace("TABLE", "dining_table") + SCRUB_MISSING_THE_SINK)
    code, _, stderr = tgc_in_process("scrub", "--check", spec)
    assert_bad_input(code, stderr, "--sampler SAMPLER")
    code, _, stderr = tgc_in_process(
        "scrub", "--check", spec, "--sampler", "rearrangement", "--planner", "fd-lama-first"
    )
    assert_bad_input(code, stderr, "is not optimal")


def test_unknown_classes_in_a_samplers_where_and_in_a_goal(tmp_path):
    wipe_spec(tmp_path)
    sampler = write(
        tmp_path / "wipe-sampler.yaml", SAMPLER.replace("classof(t, dining_table)", "classof(t, dinning_table)")
    )
    code, _, stderr = tgc_in_process("sample", sampler, "--generate", "tiny", "--out", tmp_path / "o", deadline=60)
    assert_bad_input(code, stderr, "wipe-sampler.yaml:14:22: error: unknown class 'dinning_table'", "diningtable")
    goal = "classrelation(apple, dining_table)"
    code, _, stderr = tgc_in_process(
        "compile", "lifted-rearrangement", "--scene", FLAT, "--goal", goal, "--out", tmp_path
    )
    assert_bad_input(code, stderr, "--goal:1:22: error: unknown object or constant 'dining_table'", "diningtable")


def test_sample_shows_progress_on_a_terminal_only(tmp_path):
    import fcntl
    import os
    import pty
    import struct
    import subprocess
    import sys
    import termios

    command = [sys.executable, "-m", "tgc", "sample", EXAMPLE / "wipe-sampler.yaml", "--generate", "tiny"]
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))  # a terminal of 100 columns
    result = subprocess.run([*command, "--out", tmp_path / "a"], stdout=subprocess.PIPE, stderr=slave, timeout=120)
    os.close(slave)
    shown = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:  # the terminal's other side is closed: all is read
            break
        if not chunk:
            break
        shown += chunk
    os.close(master)
    assert result.returncode == 0 and b"sampling" in shown and b"6/6" in shown
    piped = subprocess.run([*command, "--out", tmp_path / "b"], capture_output=True, timeout=120)
    assert piped.returncode == 0 and piped.stderr == b""
