"""Task samplers and suites: the official generator's rules, splits, determinism, solvability."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from conftest import OFFICIAL_PDDL, ROOT, needs_more_items_than_exist, needs_official, run_tgc, solve_lama_first
from tgc import ir
from tgc.errors import Source, TgcError, read_source
from tgc.loading import load_domain
from tgc.pddl.reader import parse_domain, parse_problem
from tgc.scenes.generator import generate
from tgc.suites import sample, split_plan, suites
from tgc.validate import parse_plan, validate_plan


def problems(out: Path):
    """(manifest entry, problem IR) of a sampled folder."""
    domain = parse_domain(read_source(out / "domain.pddl"))
    manifest = json.loads((out / "manifest.json").read_text())
    return domain, [(p, parse_problem(read_source(out / p["file"]), domain)) for p in manifest["problems"]]


def facts(problem: ir.Problem, predicate: str) -> list[tuple[str, ...]]:
    return [tuple(a.name for a in f.args) for f in problem.init if f.predicate == predicate]


def goal_atoms(problem: ir.Problem) -> list[ir.Atom]:
    return list(problem.goal.operands) if isinstance(problem.goal, ir.And) else [problem.goal]


@pytest.fixture(scope="module")
def rearrangement(tmp_path_factory):
    outs = {}
    for k in (1, 2, 10):
        out = tmp_path_factory.mktemp(f"k{k}")
        sample(f"taskographyv2tiny{k}", out, seed=3, generate="tiny")
        outs[k] = out
    return outs


def test_grounded_rules(rearrangement):
    _, sampled = problems(rearrangement[2])
    assert sum(p["split"] == "train" for p, _ in sampled) == 40
    assert sum(p["split"] == "test" for p, _ in sampled) == 55
    train = {p["scene"] for p, _ in sampled if p["split"] == "train"}
    test = {p["scene"] for p, _ in sampled if p["split"] == "test"}
    assert len(train) == 20 and len(test) == 11 and not train & test
    for entry, problem in sampled:
        room_of_place = dict(facts(problem, "placeinroom"))
        doors = {p for p, _ in facts(problem, "roomplace")}
        (start,) = [p for _, p in facts(problem, "inplace")]
        assert start in doors and start == entry["start"]
        place_of = dict(facts(problem, "locationinplace"))
        room = {x: room_of_place[place_of[loc]] for x, loc in facts(problem, "itematlocation")}
        room.update({x: room_of_place[place_of[loc]] for x, loc in facts(problem, "receptacleatlocation")})
        goals = [tuple(a.name for a in g.args) for g in goal_atoms(problem)]
        assert len(goals) == 2 and len(set(goals)) == 2
        assert len({item for item, _ in goals}) == 2  # items drawn without replacement
        for item, receptacle in goals:
            assert room[item] != room[receptacle]


def test_goals_nest_as_prefixes(rearrangement):
    _, one = problems(rearrangement[1])
    _, two = problems(rearrangement[2])
    _, ten = problems(rearrangement[10])
    for (_, p1), (_, p2), (_, p10) in zip(one, two, ten):
        assert goal_atoms(p1) == goal_atoms(p2)[:1] and goal_atoms(p2) == goal_atoms(p10)[:2]
        assert facts(p1, "inplace") == facts(p10, "inplace")
        assert len(goal_atoms(p10)) == 10


def test_lifted_rules_and_courier_bag(tmp_path):
    sample("taskographyv5tiny5bagslots5", tmp_path, seed=1, generate="tiny")
    _, sampled = problems(tmp_path)
    assert sum(p["split"] == "train" for p, _ in sampled) == 40
    assert sum(p["split"] == "test" for p, _ in sampled) == 70
    for _, problem in sampled:
        assert [o.name for o in problem.objects if o.type == "bagslot"] == [f"bagslot{i}" for i in range(1, 6)]
        related = set(facts(problem, "classrelation"))
        goals = [tuple(a.name for a in g.args) for g in goal_atoms(problem)]
        assert len(goals) == 5 == len(set(goals))
        item_class = dict(facts(problem, "itemclass"))
        receptacle_class = dict(facts(problem, "receptacleclass"))
        for ic, rc in goals:
            assert (ic, rc) not in related
            # weight o_count + r_count - 2 > 0: never a pair with one item and one receptacle
            weight = list(item_class.values()).count(ic) + list(receptacle_class.values()).count(rc) - 2
            assert weight > 0 and ic in item_class.values() and rc in receptacle_class.values()
        # unlike the official sampler's: no class in more goals than it has items, so a plan exists
        assert not needs_more_items_than_exist(problem)


def test_same_inputs_same_bytes(tmp_path):
    for out in (tmp_path / "a", tmp_path / "b"):
        result = run_tgc("sample", "taskographyv4tiny5", "--generate", "tiny", "--seed", "5", "--out", out)
        assert result.returncode == 0, result.stderr
    files = sorted(p.relative_to(tmp_path / "a") for p in (tmp_path / "a").rglob("*") if p.is_file())
    assert len(files) == 2 + 40 + 70
    for f in files:
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes(), f
    other = tmp_path / "c"
    sample("taskographyv4tiny5", other, seed=6, generate="tiny")
    assert (other / "test" / "problem40.pddl").read_text() != (tmp_path / "a" / "test" / "problem40.pddl").read_text()


def _official_scene_folder(tmp_path: Path, folders: list[str]) -> Path:
    """One problem file per official scene (the scenes of these folders)."""
    out = tmp_path / "scenes"
    out.mkdir()
    seen = set()
    for folder in folders:
        for path in sorted((OFFICIAL_PDDL / folder).glob("problem*.pddl")):
            scene = path.read_text()[:200].split("(problem ")[1].split("Taskography")[0].lower()
            if scene not in seen:
                seen.add(scene)
                shutil.copy(path, out / f"{scene}.pddl")
    return out


@needs_official
def test_official_scenes_follow_the_official_split(tmp_path):
    scenes = _official_scene_folder(tmp_path, ["taskographyv4tiny5", "taskographyv4tiny5_test"])
    out = tmp_path / "lifted"
    manifest = sample("taskographyv4tiny5", out, seed=0, scenes_dir=scenes)
    lists = split_plan("tiny", "lifted")["lists"]
    for part in ("train", "test"):
        assert sorted({p["scene"] for p in manifest["problems"] if p["split"] == part}) == sorted(lists[part]["scenes"])
    # the grounded lists need Cosmos and McDade for training, which the lifted test folders hold
    grounded = sample("taskographyv2tiny1", tmp_path / "grounded", seed=0, scenes_dir=scenes)
    assert "cosmos" in {p["scene"] for p in grounded["problems"] if p["split"] == "train"}


@needs_official
def test_sampled_official_scene_keeps_the_scene(tmp_path):
    scenes = _official_scene_folder(tmp_path, ["taskographyv2tiny1", "taskographyv2tiny1_test"])
    manifest = sample("taskographyv2tiny1", tmp_path / "out", seed=0, scenes_dir=scenes)
    domain = load_domain("rearrangement")
    first = manifest["problems"][0]
    official = parse_problem(read_source(scenes / f"{first['scene']}.pddl"), domain)
    ours = parse_problem(read_source(tmp_path / "out" / first["file"]), domain)
    scene_facts = {f for f in official.init if f.args[0].name != "robot"}
    assert scene_facts == {f for f in ours.init if f.args[0].name != "robot"}


def test_sampled_problems_are_solvable(tmp_path):
    out = tmp_path / "suite"
    sample("taskographyv2tiny1", out, seed=0, generate="tiny")
    domain, sampled = problems(out)
    smallest = sorted(sampled, key=lambda e: e[0]["objects"])[:3]
    for entry, problem in smallest:
        plan = solve_lama_first(out / "domain.pddl", out / entry["file"], tmp_path / entry["file"].replace("/", "_"))
        verdict = validate_plan(domain, problem, parse_plan(Source("plan", plan)))
        assert verdict, verdict.message


def test_too_many_goals_for_a_scene(tmp_path):
    scenes = tmp_path / "scenes"
    scenes.mkdir()
    for seed in range(31):
        (scenes / f"s{seed}.yaml").write_text(
            (ROOT / "examples" / "scenes" / "flat.yaml").read_text().replace("small_flat", f"flat_{seed}")
        )
    result = run_tgc("sample", "rearrangement", "--scenes", scenes, "--param", "k=5", "--out", tmp_path / "o")
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert "scene 'flat_0' gives only 4 distinct goal(s) for sampler rearrangement, which asks for 5" in result.stderr
    assert "where exists(a, b: room): within(i, a) and within(r, b) and a != b" in result.stderr
    assert "distinct: i" in result.stderr
    assert not (tmp_path / "o").exists()


@needs_official
def test_missing_split_scenes_are_named(tmp_path):
    scenes = _official_scene_folder(tmp_path, ["taskographyv2tiny1"])
    with pytest.raises(TgcError, match="lacks scenes of the official test split: benevolence"):
        sample("taskographyv2tiny1", tmp_path / "o", seed=0, scenes_dir=scenes)


def test_suites_are_the_official_ones():
    names = set(suites())
    official = {f"taskographyv2{s}{k}" for s in ("tiny", "medium") for k in (1, 2, 5, 10)}
    official |= {f"taskographyv3{s}5bagslots5" for s in ("tiny", "medium")}
    official |= {f"taskographyv3{s}10bagslots{n}" for s in ("tiny", "medium") for n in (3, 5, 7, 10)}
    official |= {f"taskographyv4{s}5" for s in ("tiny", "medium")} | {
        f"taskographyv5{s}5bagslots5" for s in ("tiny", "medium")
    }
    assert len(official) == 22 and official <= names
    assert {n + "scrub" for n in official} <= names
    assert {"taskographyv1tiny1", "taskographyv1medium1"} <= names
    listing = run_tgc("suites")
    assert listing.returncode == 0 and "taskographyv3medium10bagslots7" in listing.stdout


@needs_official
def test_suite_folders_match_the_official_names():
    """Every official benchmark folder in ../shared is a suite tgc can name."""
    names = set(suites())
    for path in OFFICIAL_PDDL.glob("*.pddl"):
        assert path.stem in names, path.stem


def test_medium_generated_split_sizes(tmp_path):
    plan = split_plan("medium", "grounded")
    assert (
        plan["lists"]["test"]["problems"] == 172 and split_plan("medium", "lifted")["lists"]["test"]["problems"] == 182
    )
    assert generate("medium", 0).counts()["room"] >= 8
