"""Hostile input, one regression test per finding of the hardening issue: each ends fast with
exit 2 and one located message, and nothing tgc writes can be broken by a name."""

from __future__ import annotations

import io
import json
import re
import zipfile
from collections import OrderedDict
from pathlib import Path

import numpy as np
import pytest
import yaml

from conftest import OFFICIAL_PDDL, ROOT, assert_bad_input, needs_official, pddl_grammar_words, tgc_in_process
from tgc.ir.check import PDDL_KEYWORDS
from tgc.limits import MAX_INFLATED_BYTES, MAX_NESTING
from tgc.loading import load_domain, load_problem
from tgc.resources import builtin_domains
from tgc.scenes.gibson import safe_load_npz

FLAT = ROOT / "examples" / "scenes" / "flat.yaml"
APARTMENT = ROOT / "examples" / "apartment" / "problem.pddl"
HUGE = "9" * 5000  # past Python's 4,300-digit limit on int()


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def bad(*args, expected: tuple[str, ...] = ()) -> str:
    code, _, stderr = tgc_in_process(*args)
    assert_bad_input(code, stderr, *expected)
    return stderr


def apartment_with_goal(goal: str) -> str:
    text = APARTMENT.read_text()
    start = text.index("(:goal")
    return text[:start] + f"(:goal {goal})\n)\n"


# ---------------------------------------------------------------- nesting


@pytest.mark.parametrize("depth", [1_000, 100_000])
def test_a_deep_goal_in_a_pddl_problem(tmp_path, depth):
    goal = "(not " * depth + "(inroom robot room1_kitchen)" + ")" * depth
    problem = write(tmp_path / "p.pddl", apartment_with_goal(goal))
    bad("compile", "rearrangement", "--problem", problem, "--out", tmp_path / "o", expected=("nested deeper than",))


def test_a_deep_precondition_in_a_pddl_domain(tmp_path):
    domain = (
        "(define (domain d) (:predicates (p))\n (:action a :parameters () :precondition "
        + "(not " * 1000
        + "(p)"
        + ")" * 1000
        + " :effect (p)))"
    )
    bad("compile", write(tmp_path / "d.pddl", domain), "--out", tmp_path / "o", expected=("d.pddl:2:",))


def test_nesting_at_the_limit_compiles(tmp_path):
    for depth, expected in ((MAX_NESTING - 3, 0), (MAX_NESTING - 2, 2)):  # (define, (:goal and the atom: 3 more
        goal = "(and " * depth + "(inroom robot room1_kitchen)" + ")" * depth
        problem = write(tmp_path / "p.pddl", apartment_with_goal(goal))
        code, _, stderr = tgc_in_process("compile", "rearrangement", "--problem", problem, "--out", tmp_path / "o")
        assert code == expected, stderr


@pytest.mark.parametrize("depth", [1_000, 100_000])
def test_a_deep_yaml_list_in_a_spec(tmp_path, depth):
    spec = write(tmp_path / "s.yaml", "domain: d\ntypes: " + "[" * depth + "]" * depth + "\n")
    bad("compile", spec, "--out", tmp_path / "o", expected=("s.yaml:2:", "nested deeper than"))


@pytest.mark.parametrize("expression", ["not " * 1000 + "p()", "not (" * 1000 + "p()" + ")" * 1000])
def test_deep_expressions_in_a_spec(tmp_path, expression):
    spec = (
        "domain: d\npredicates:\n  p: ''\nactions:\n  a:\n"
        f"    precondition: {json.dumps(expression)}\n    effect: p()\n"
    )
    bad("compile", write(tmp_path / "s.yaml", spec), "--out", tmp_path / "o", expected=("s.yaml:6:", "nested deeper"))


def test_redundant_parentheses_are_no_nesting(tmp_path):
    spec = "domain: d\npredicates:\n  p: ''\nactions:\n  a:\n    precondition: " + "(" * 1000 + "p()" + ")" * 1000
    code, _, stderr = tgc_in_process(
        "compile", write(tmp_path / "s.yaml", spec + "\n    effect: p()\n"), "--out", tmp_path / "o"
    )
    assert code == 0, stderr


@pytest.mark.parametrize("depth", [1_000, 100_000])
def test_deep_json_scenes(tmp_path, depth):
    scene = write(tmp_path / "s.json", '{"tgc_scene": 1, "name": ' + "[" * depth + "]" * depth + "}")
    bad("scene", "info", scene, expected=("nested deeper than",))
    spark = write(tmp_path / "g.json", '{"SPARK_DSG_header": ' + "[" * depth + "]" * depth + "}")
    bad("scene", "info", spark, expected=("nested deeper than",))


# ---------------------------------------------------------------- numbers


def test_huge_integers_everywhere(tmp_path):
    spec = write(tmp_path / "s.yaml", f"domain: d\nparameters:\n  n: {HUGE}\npredicates:\n  p: ''\n")
    bad("compile", spec, "--out", tmp_path / "o", expected=("s.yaml:3:6", "5000 digits"))
    bad("compile", "courier", "--param", f"max_item_slots={HUGE}", "--out", tmp_path / "o", expected=("5000 digits",))
    loop = f'domain: d\npredicates:\n  "p{{k}}":\n    foreach: for k in 1..{HUGE}\n'
    bad("compile", write(tmp_path / "loop.yaml", loop), "--out", tmp_path / "o", expected=("loop.yaml:4:", "digits"))
    raw = FLAT.read_text().replace("{id: 10,", f"{{id: {HUGE},")
    bad("scene", "info", write(tmp_path / "scene.yaml", raw), expected=("5000 digits",))
    spark = {"SPARK_DSG_header": "x", "nodes": [{"id": int(HUGE[:4000]), "layer": 2}], "edges": []}
    spark_text = json.dumps(spark).replace(HUGE[:4000], HUGE)
    bad("scene", "info", write(tmp_path / "g.json", spark_text), expected=("5000 digits",))
    problem = APARTMENT.read_text().replace("room1_kitchen", f"room{HUGE}_kitchen")
    code, _, stderr = tgc_in_process("scene", "info", write(tmp_path / "p.pddl", problem))
    assert code in (0, 2) and "internal error" not in stderr  # a long name is still a name


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf", "1.0e+300"])
def test_positions_must_be_finite_and_near(tmp_path, value):
    raw = FLAT.read_text().replace("position: [-1.5, 1.0, 0.9]", f"position: [{value}, 1.0, 0.9]")
    bad("scene", "info", write(tmp_path / "s.yaml", raw), expected=("object 10 lies at",))


# ---------------------------------------------------------------- scene files


def spark_graph(**damage) -> dict:
    graph = {
        "SPARK_DSG_header": "header",
        "nodes": [
            {"id": 1, "layer": 4, "attributes": {"name": "kitchen", "position": [0, 0, 0]}},
            {"id": 2, "layer": 2, "attributes": {"name": "apple", "position": [1, 0, 0]}},
        ],
        "edges": [{"source": 1, "target": 2}],
    }
    graph.update(damage)
    return graph


@pytest.mark.parametrize(
    "damage,message",
    [
        ({"edges": ["x"]}, "'edges' must be a list of objects"),
        ({"nodes": "x"}, "'nodes' must be a list of objects"),
        ({"edges": [{"source": [1], "target": 2}]}, "an edge's source has the id"),
        ({"nodes": [{"id": 1, "layer": "four"}]}, "layer has the id"),
        ({"nodes": [{"id": 1, "layer": 4, "attributes": ["x"]}]}, "attributes are not an object"),
        (
            {"nodes": [{"id": 1, "layer": 4, "attributes": {"name": "kitchen", "position": "0 0 0"}}], "edges": []},
            "no 3D position",
        ),
        ({"nodes": [{"id": 1, "layer": 4, "attributes": {"name": 5, "position": [0, 0, 0]}}], "edges": []}, ""),
    ],
)
def test_spark_dsg_with_wrong_types(tmp_path, damage, message):
    path = write(tmp_path / "g.json", json.dumps(spark_graph(**damage)))
    code, _, stderr = tgc_in_process("scene", "info", path)
    if message:
        assert_bad_input(code, stderr, message, str(path))
    else:
        assert code in (0, 2) and "internal error" not in stderr, stderr


def gibson(tmp_path, room=None, obj=None, top=None) -> Path:
    data = {
        "building": {"name": "Tinyville"},
        "room": {1: {"id": 1, "scene_category": "kitchen", "floor_number": "A", "location": np.zeros(3)}},
        "object": {10: {"id": 10, "class_": "apple", "location": np.ones(3), "parent_room": 1}},
    }
    data["room"][1].update(room or {})
    data["object"][10].update(obj or {})
    data.update(top or {})
    path = tmp_path / "g.npz"
    np.savez_compressed(path, output=data)
    return path


@pytest.mark.parametrize(
    "damage,message",
    [
        ({"room": {"id": "one"}}, "room 1 has the id 'one'"),
        ({"room": {"location": "here"}}, "room 1 has no 3D position"),
        ({"room": {"floor_number": 1.5}}, "room 1's floor has the id '1.5'"),
        ({"obj": {"parent_room": None}}, "parent room has the id 'None'"),
        ({"obj": {"location": np.array([np.nan, 0, 0])}}, "object 10 lies at (nan"),
        ({"top": {"room": "x"}}, "'room' is not a dict of room dicts"),
        ({"top": {"object": [1, 2]}}, "'object' is not a dict of object dicts"),
    ],
)
def test_gibson_with_wrong_types(tmp_path, damage, message):
    bad("scene", "info", gibson(tmp_path, **damage), expected=(message,))


def test_a_pickle_bomb_is_refused_fast(tmp_path):
    """list(range(3e9)) and bytes(3e9) from allowed-looking globals, in a few hundred bytes."""
    for body, message in (
        (b"cbuiltins\nlist\n(cbuiltins\nrange\n(L3000000000\ntRtR.", "builtins.range"),
        (b"cbuiltins\nbytes\n(L3000000000\ntR.", "asked to build 3,000,000,000 elements"),
    ):
        header = io.BytesIO()
        np.lib.format.write_array_header_1_0(header, {"descr": "|O", "fortran_order": False, "shape": ()})
        path = tmp_path / "bomb.npz"
        with zipfile.ZipFile(path, "w") as archive:
            archive.writestr("output.npy", header.getvalue() + body)
        assert path.stat().st_size < 1000
        bad("scene", "info", path, expected=("refused to load", message))


def test_an_inflation_bomb_is_refused_before_inflating(tmp_path):
    path = tmp_path / "bomb.npz"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        with archive.open("output.npy", "w", force_zip64=True) as member:
            chunk = bytes(16 * 1024 * 1024)
            for _ in range(MAX_INFLATED_BYTES // len(chunk) + 1):
                member.write(chunk)
    assert path.stat().st_size < 2 * 1024 * 1024
    bad("scene", "info", path, expected=("inflates to", f"{MAX_INFLATED_BYTES:,}"))


def test_a_real_pickle_still_loads(tmp_path):
    """The budgeted unpickler still builds what real archives hold: sets, tuples, ordered
    dicts, byte strings and numpy arrays (object and numeric)."""
    data = {
        "building": {"name": "T"},
        "set": {1, 2},
        "t": (1, 2),
        "ordered": OrderedDict(a=1),
        "bytes": b"xyz",
        "array": np.arange(6.0).reshape(2, 3),
        "objects": np.array([None, "a"], dtype=object),
    }
    np.savez(tmp_path / "d.npz", output=np.array(data, dtype=object), allow_pickle=True)
    loaded = safe_load_npz(tmp_path / "d.npz")
    assert {k: v for k, v in loaded.items() if k not in ("array", "objects")} == {
        k: v for k, v in data.items() if k not in ("array", "objects")
    }
    assert (loaded["array"] == data["array"]).all() and list(loaded["objects"]) == [None, "a"]
    path = gibson(tmp_path)
    code, stdout, stderr = tgc_in_process("scene", "info", path)
    assert code == 0 and "scene 'tinyville'" in stdout, stderr


@needs_official
@pytest.mark.parametrize(
    "edit,message",
    [
        ((r"\(placeinroom ", "(placeinroom robot "), "'placeinroom' takes 2 arguments, here 3"),
        ((r"\(roomsconnected \S+", "(roomsconnected robot"), "a connection names 'robot', which is not in the scene"),
    ],
)
def test_a_pddl_scene_with_wrong_facts(tmp_path, edit, message):
    text = re.sub(*edit, (OFFICIAL_PDDL / "taskographyv2tiny1scrub_test" / "problem90.pddl").read_text(), count=1)
    bad("scene", "info", write(tmp_path / "p.pddl", text), expected=(message,))


# ---------------------------------------------------------------- specs


def test_parameter_bounds_must_be_integers(tmp_path):
    spec = write(tmp_path / "s.yaml", "domain: d\nparameters:\n  n: {default: 2, min: a}\npredicates:\n  p: ''\n")
    bad("compile", spec, "--out", tmp_path / "o", expected=("min must be an integer",))


def test_extends_a_name_no_file_system_takes(tmp_path):
    spec = write(tmp_path / "s.yaml", f"domain: d\nextends: {'x' * 300}\n")
    bad("compile", spec, "--out", tmp_path / "o", expected=("cannot find the spec",))


def test_syntax_errors_on_long_lines_are_clipped(tmp_path):
    problem = APARTMENT.read_text().replace("(:init", "(:init " + "(inroom robot room1_kitchen) " * 4000 + "(((")
    stderr = bad("compile", "rearrangement", "--problem", write(tmp_path / "p.pddl", problem), "--out", tmp_path / "o")
    assert max(len(line) for line in stderr.splitlines()) < 300


# ---------------------------------------------------------------- names


@pytest.mark.parametrize("word", sorted(PDDL_KEYWORDS))
def test_pddl_keywords_are_no_names(tmp_path, word):
    spec = f"domain: d\ntypes:\n  {word}:\npredicates:\n  p: 'x: {word}'\n"
    bad("compile", write(tmp_path / "s.yaml", spec), "--out", tmp_path / "o", expected=("s.yaml:3:3",))
    action = f"domain: d\npredicates:\n  p: ''\nactions:\n  {word}:\n    effect: p()\n"
    bad("compile", write(tmp_path / "a.yaml", action), "--out", tmp_path / "o", expected=("a.yaml:5:3",))


def test_the_domain_name_domain(tmp_path):
    bad("compile", write(tmp_path / "s.yaml", "domain: domain\npredicates:\n  p: ''\n"), "--out", tmp_path / "o")


def test_every_builtin_compiles_to_pddl_tgc_reads_back(tmp_path):
    for name in builtin_domains():
        code, _, stderr = tgc_in_process("compile", name, "--out", tmp_path / name)
        assert code == 0, stderr
        load_domain(str(tmp_path / name / "domain.pddl"))


def test_scene_names_with_newlines(tmp_path):
    raw = yaml.safe_load(FLAT.read_text())
    raw["name"] = "small_flat\n"  # a raw scene's labels are made legal names
    code, stdout, stderr = tgc_in_process("scene", "info", write(tmp_path / "raw.json", json.dumps(raw)))
    assert code == 0 and stdout.startswith("scene 'small_flat' from"), stderr
    code, _, stderr = tgc_in_process("scene", "convert", FLAT, "--out", tmp_path / "full.yaml")
    assert code == 0, stderr
    full = yaml.safe_load((tmp_path / "full.yaml").read_text())
    full["floors"][0]["rooms"][0]["name"] = "room1\nkitchen"
    full_path = write(tmp_path / "full.yaml", yaml.safe_dump(full))
    code, _, stderr = tgc_in_process(
        "compile", "rearrangement", "--scene", full_path, "--input", "start=x", "--out", tmp_path / "o"
    )
    assert_bad_input(code, stderr)


def test_a_sampler_file_name_cannot_inject_pddl(tmp_path):
    sampler = tmp_path / "x)(:init (evil)) ;.yaml"
    text = (ROOT / "specs" / "samplers" / "rearrangement.yaml").read_text()
    sampler.write_text(text.replace("sampler: rearrangement", "sampler: 'x)(:init (evil)) ;'"))
    out = tmp_path / "out"
    code, _, stderr = tgc_in_process("sample", sampler, "--generate", "tiny", "--out", out, deadline=120)
    assert code == 0, stderr
    problems = sorted(out.glob("*/problem*.pddl"))
    assert problems
    domain = load_domain("rearrangement")
    for path in problems:
        assert path.read_text().count("(:init") == 1
        name = load_problem(path, domain).name
        assert "_x_init_evil_problem" in name and "(" not in name


def test_the_keyword_list_is_the_grammars():
    assert PDDL_KEYWORDS == set(pddl_grammar_words())


# ---------------------------------------------------------------- options


@pytest.mark.parametrize(
    "args",
    [
        ["scene", "info", FLAT, "--voxel", "nan"],
        ["compile", "rearrangement", "--scene", FLAT, "--voxel", "inf", "--out", "o"],
        ["plan", "rearrangement", APARTMENT, "--timeout", "nan"],
        ["plan", "rearrangement", APARTMENT, "--timeout", "1e400"],
        ["plan", "rearrangement", APARTMENT, "--memory", "-5"],
        ["compile", "rearrangement", "--problem", APARTMENT, "--to", "sat", "--horizon", "99999999999", "--out", "o"],
        ["bench", "--suite", "x", "--planners", "fd-lama-first", "--workers", "0"],
        ["bench", "--suite", "x", "--planners", "fd-lama-first", "--limit", "-1"],
        ["sample", "rearrangement", "--generate", "tiny", "--seed", HUGE, "--out", "o"],
    ],
    ids=lambda args: " ".join(map(str, args[:1] + args[-2:])),
)
def test_numeric_options_are_checked(args):
    code, _, stderr = tgc_in_process(*args)
    assert_bad_input(code, stderr)
    assert not (Path.cwd() / "o").exists()


def test_a_raw_scene_voxel_must_be_a_length(tmp_path):
    raw = FLAT.read_text() + "voxel: .nan\n"
    bad("scene", "info", write(tmp_path / "s.yaml", raw), expected=("the voxel (grid cell side) must be from",))
