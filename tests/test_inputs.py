"""A sampler draws everything a domain's scene section declares: the locked-doors example
(examples/locks) varies which doors are locked, which key opens each and where each key lies,
per problem, recorded so a problem can be rebuilt; a scene that cannot give an input is skipped;
what fits nowhere says which condition; `--input` takes a set input's tuples."""

from __future__ import annotations

import json
import re

import pytest

from conftest import OFFICIAL_PDDL, ROOT, assert_bad_input, needs_official, run_tgc, tgc_in_process
from tgc.errors import Source
from tgc.loading import load_domain, load_problem
from tgc.planning import plan
from tgc.validate import parse_plan, validate_plan

LOCKS = ROOT / "examples" / "locks"
WIPE = ROOT / "examples" / "wipe" / "wipe.yaml"


@pytest.fixture(scope="module")
def locks_suite(tmp_path_factory):
    out = tmp_path_factory.mktemp("locks") / "suite"
    result = run_tgc("sample", LOCKS / "locks-sampler.yaml", "--generate", "tiny", "--out", out)
    assert result.returncode == 0, result.stderr
    return out, json.loads((out / "manifest.json").read_text())


def test_each_problem_draws_its_own_set_up(locks_suite):
    out, manifest = locks_suite
    problems = manifest["problems"]
    assert len(problems) == 6
    doors = {json.dumps(p["inputs"]["keydoor"]) for p in problems}
    places = {json.dumps(p["inputs"]["keyplace"]) for p in problems}
    assert len(doors) == len(places) == 6  # no two problems alike, as "the first that fits" made them
    for entry in problems:
        keydoor, keyplace = entry["inputs"]["keydoor"], entry["inputs"]["keyplace"]
        assert sorted(k for k, _, _ in keydoor) == sorted(k for k, _ in keyplace) == ["key1", "key2"]
        assert len({x for _, x, _ in keydoor}) == len({y for _, _, y in keydoor}) == 2  # distinct: [x, y]
        assert len({t for _, t in keyplace}) == 2  # distinct: [t]
        text = (out / entry["file"]).read_text()
        comment = text.splitlines()[1]
        assert comment.startswith("; inputs: start=") and "keydoor=key1:" in comment
        for k, t in keyplace:
            assert f"(lies {k} {t})" in text
        for k, x, y in keydoor:
            assert f"(locked {x} {y})" in text and f"(locked {y} {x})" in text and f"(opens {k} {x} {y})" in text


def test_sampled_problems_plan_and_validate(locks_suite):
    out, manifest = locks_suite
    domain = load_domain(str(LOCKS / "locks.yaml"))
    for entry in manifest["problems"][:3]:
        problem = load_problem(out / entry["file"], domain)
        report = plan(domain, problem, timeout=60, scrub="paths")
        assert report.status == "solved", report.message
        assert validate_plan(domain, problem, parse_plan(Source("plan", "\n".join(report.plan))))


def test_a_problem_is_rebuilt_from_its_recorded_inputs(locks_suite, tmp_path):
    """The comment's inputs, given back with --input on the same scene and goal, make the same problem."""
    from tgc.api import bind_scene
    from tgc.scenes.generator import generate
    from tgc.scenes.pddl_problem import LoadedScene

    out, manifest = locks_suite
    entry = manifest["problems"][2]
    seed = int(re.search(r"seed (\d+)", entry["scene_source"])[1])
    domain = load_domain(str(LOCKS / "locks.yaml"))
    sampled = load_problem(out / entry["file"], domain)
    inputs = dict(
        part.split("=", 1) for part in (out / entry["file"]).read_text().splitlines()[1][len("; inputs: ") :].split()
    )
    goal = " and ".join(f"{a.predicate}({', '.join(t.name for t in a.args)})" for a in [sampled.goal])
    rebuilt = bind_scene(domain, LoadedScene(generate("tiny", seed)), goal=goal, inputs=inputs)
    assert set(rebuilt.init) == set(sampled.init) and rebuilt.objects == sampled.objects


def _spec(tmp_path, text: str, name: str = "spec.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_a_scene_that_cannot_give_an_input_is_skipped(tmp_path):
    """wipe, with the sink its sponge is wetted at an input: generated buildings without a sink
    are skipped and replaced, the reason naming the condition."""
    _spec(
        tmp_path,
        WIPE.read_text().replace(
            '    start: {kind: place, where: "exists(x: room): door(start, x)"}',
            '    start: {kind: place, where: "exists(x: room): door(start, x)"}\n'
            '    sponge_sink: {kind: receptacle, where: "classof(sponge_sink, sink)"}',
        ),
        "wipe.yaml",
    )
    sampler = _spec(tmp_path, (ROOT / "examples" / "wipe" / "wipe-sampler.yaml").read_text(), "wipe-sampler.yaml")
    out = tmp_path / "suite"
    sizes = ("--train-problems", "5", "--test-problems", "5", "--train-scenes", "5", "--test-scenes", "5")
    result = run_tgc("sample", sampler, "--generate", "tiny", *sizes, "--out", out)  # generated_tiny_8 has no sink
    assert result.returncode == 0, result.stderr
    manifest = json.loads((out / "manifest.json").read_text())
    reasons = [s["reason"] for s in manifest["skipped_scenes"]]
    assert any(
        "input 'sponge_sink': the scene has no receptacle for which classof(sponge_sink, sink)" in r for r in reasons
    ), reasons
    assert len(manifest["problems"]) == 10 and all("sponge_sink" in p["inputs"] for p in manifest["problems"])


def test_set_inputs_from_the_command_line(tmp_path):
    scene = ROOT / "examples" / "scenes" / "flat.yaml"
    goal = "at(robot, place1_door_room2_living_room)"
    base = ("compile", LOCKS / "locks.yaml", "--scene", scene, "--goal", goal, "--param", "keys=1")
    fine = ("--input", "keydoor=key1:room1_kitchen:room2_living_room", "--input", "keyplace=key1:receptacle13_bed")
    code, _, err = tgc_in_process(*base, *fine, "--out", tmp_path / "ok")
    assert code == 0, err
    problem = (tmp_path / "ok" / "problem.pddl").read_text()
    assert "(locked room1_kitchen room2_living_room)" in problem and "(lies key1 receptacle13_bed)" in problem
    code, _, err = tgc_in_process(*base, "--input", "keydoor=key1:room1_kitchen:room3_bedroom", "--out", tmp_path / "o")
    assert_bad_input(
        code, err, "input keydoor: key1:room1_kitchen:room3_bedroom does not fit: connected(x, y) is false of it"
    )
    code, _, err = tgc_in_process(*base, "--input", "keydoor=key1:room1_kitchen", "--out", tmp_path / "o")
    assert_bad_input(code, err, "has 2 part(s); each tuple has 3")
    default = tgc_in_process(*base, "--out", tmp_path / "default")
    assert default[0] == 0  # without --input: the first tuple that fits, per key


def test_inputs_in_the_spec_and_the_sampler_are_checked(tmp_path):
    locks = (LOCKS / "locks.yaml").read_text()
    typo = _spec(
        tmp_path,
        locks.replace("      each: k\n      where: connected(x, y)", "      each: q\n      where: connected(x, y)"),
    )
    code, _, err = tgc_in_process("compile", typo, "--out", tmp_path / "o")
    assert_bad_input(code, err, "each: 'q' is not a parameter of input 'keydoor'")
    wrong_way = _spec(tmp_path, locks.replace("lies(k, t): keyplace(k, t)", "lies(k, t): keyplace(t, k)"))
    code, _, err = tgc_in_process("compile", wrong_way, "--out", tmp_path / "o")
    assert_bad_input(code, err, "argument 1 of scene relation 'keyplace'")
    (tmp_path / "locks.yaml").write_text(locks)
    sampler = (LOCKS / "locks-sampler.yaml").read_text()
    for old, new, message in (
        ("keydoor: {distinct: [x, y]}", "keydoor: {distinct: [z]}", "distinct 'z' is not one of its parameters"),
        ("keydoor: {distinct: [x, y]}", "keydor: {distinct: [x]}", "has no scene input 'keydor'"),
        ("keydoor: {distinct: [x, y]}", "keydoor: {count: 2}", "count applies to a set input without each"),
        ("literal: at(robot, p)", "literal: at(robott, p)", "'robott' is neither a chosen variable nor an object"),
    ):
        path = _spec(tmp_path, sampler.replace(old, new), "sampler.yaml")
        code, _, err = tgc_in_process("sample", path, "--generate", "tiny", "--out", tmp_path / "s")
        assert_bad_input(code, err, message)


def test_a_sampler_where_may_name_the_domains_inputs(tmp_path):
    """The goal's where names the start (a scalar input) and keydoor (a set input): no hint that
    sends the user to declare what is declared."""
    (tmp_path / "locks.yaml").write_text((LOCKS / "locks.yaml").read_text())
    sampler = (
        (LOCKS / "locks-sampler.yaml")
        .read_text()
        .replace(
            'where: "exists(k: key, x: room, y: room): keydoor(k, x, y) and door(p, y)"',
            'where: "exists(k: key, x: room, y: room): keydoor(k, x, y) and door(p, y) and not within(p, start)"',
        )
    )
    path = _spec(tmp_path, sampler, "sampler.yaml")
    result = run_tgc("sample", path, "--generate", "tiny", "--out", tmp_path / "s")
    assert result.returncode == 0, result.stderr


@needs_official
def test_the_official_split_is_kept_or_the_move_said(tmp_path):
    mixed = tmp_path / "scenes"
    mixed.mkdir()
    for folder, numbers in (("taskographyv2tiny1", range(0, 10)), ("taskographyv2tiny1_test", range(40, 43))):
        for n in numbers:
            (mixed / f"{folder}-{n}.pddl").write_text((OFFICIAL_PDDL / folder / f"problem{n}.pddl").read_text())
    args = ("--train-scenes", "2", "--test-scenes", "1", "--train-problems", "2", "--test-problems", "1")
    kept = run_tgc("sample", "rearrangement", "--scenes", mixed, *args, "--out", tmp_path / "kept")
    assert kept.returncode == 0 and "come from its train list" in kept.stderr, kept.stderr
    test_scene = json.loads((tmp_path / "kept" / "manifest.json").read_text())["problems"][-1]["scene"]
    assert test_scene in kept.stderr
    moved = run_tgc(
        "sample", "rearrangement", "--scenes", OFFICIAL_PDDL / "taskographyv2tiny1", *args, "--out", tmp_path / "moved"
    )
    assert moved.returncode == 0 and "takes 1 scene(s) of the official training split" in moved.stderr


@needs_official
def test_an_official_problems_goal_with_another_domain_says_give_goal(tmp_path):
    code, _, err = tgc_in_process(
        "compile", WIPE, "--scene", OFFICIAL_PDDL / "taskographyv2tiny1" / "problem0.pddl", "--out", tmp_path
    )
    assert_bad_input(code, err, "uses 'inreceptacle', which domain 'wipe' does not have", "give --goal")


def test_a_mistyped_option_names_the_nearest(tmp_path):
    code, _, err = tgc_in_process(
        "plan", "rearrangement", ROOT / "examples" / "apartment" / "problem.pddl", "--planer", "ff"
    )
    assert code == 2 and err.strip() == "tgc plan: error: unknown option --planer; did you mean --planner or --param?"
    code, _, err = tgc_in_process("bench", "--suite", "x", "--planers", "ff")
    assert code == 2 and "unknown option --planers; did you mean --planners?" in err and "usage:" not in err
    code, out, _ = tgc_in_process(
        "plan", "rearrangement", ROOT / "examples" / "apartment" / "problem.pddl", "--plann", "fd-lama-first"
    )
    assert code == 0 and "status: solved" in out  # argparse's own abbreviations still work


def test_the_api_names_its_argument_and_lists_itself():
    import tgc

    assert {"sample", "bench", "report", "plan", "load_domain", "TgcError"} <= set(dir(tgc))
    domain = tgc.load_domain("rearrangement")
    with pytest.raises(tgc.TgcError) as error:
        tgc.bind_scene(domain, tgc.load_scene(ROOT / "examples" / "scenes" / "flat.yaml"), goal="inreceptacle(a, b")
    assert error.value.render().startswith("goal:1:")
