"""Benchmark suites (specs/benchmark.yaml) and `tgc sample`: scenes → a folder of problems.

A suite is a sampler with parameters on a split (tiny or medium). Sampling one writes
DIR/domain.pddl, DIR/train/problem*.pddl, DIR/test/problem*.pddl and DIR/manifest.json;
the same scenes, suite and seed give byte-identical files.
"""

from __future__ import annotations

import json
import logging
import math
import os
from dataclasses import dataclass, replace
from functools import lru_cache, partial
from pathlib import Path
from typing import Any

from tgc.dsl.sampler import Sampler, builtin_samplers, check_sampler, load_sampler
from tgc.dsl.yaml_source import Located, compose
from tgc.errors import TgcError, did_you_mean, read_source
from tgc.files import write_folder
from tgc.progress import progress_bar
from tgc.resources import specs_dir
from tgc.scenes.model import SceneGraph
from tgc.scenes.vocabulary import pddl_name

log = logging.getLogger(__name__)
SPLITS = ("train", "test")


@dataclass(frozen=True)
class Suite:
    name: str
    sampler: str
    params: dict[str, Any]
    split: str  # tiny | medium
    scrub: bool = False


@lru_cache(maxsize=1)
def _benchmark() -> dict:
    source = read_source(specs_dir() / "benchmark.yaml")
    return Located(source, compose(source)).value()


def suites() -> dict[str, Suite]:
    """Every suite, each followed by its scrub variant (whose test problems are SCRUBbed, as the
    official `...scrub_test` folders are; its training problems are the full ones)."""
    out: dict[str, Suite] = {}
    for name, entry in _benchmark()["suites"].items():
        for scrub in (False, True):
            full = name + ("scrub" if scrub else "")
            out[full] = Suite(full, entry["sampler"], dict(entry.get("params") or {}), entry["split"], scrub)
    return out


def split_plan(split: str, kind: str, sizes: dict[str, dict[str, int]] | None = None) -> dict:
    """How many problems each part (train, test) of a split has, and on which scenes. `sizes`
    ({part: {problems: N, scenes: M}}) overrides the split's own; a number of scenes splits
    any source by count (the official scene lists then do not apply)."""
    splits = _benchmark()["splits"]
    if split not in splits:
        raise TgcError(f"unknown split '{split}'", hint=did_you_mean(split, splits) or ", ".join(splits))
    lists = {part: dict(splits[split][kind][part]) for part in SPLITS}
    official = {part: lists[part]["scenes"] for part in SPLITS}  # kept where a source has these scenes
    generated = dict(splits[split]["generated"][kind])
    by_count = any("scenes" in (sizes or {}).get(part, {}) for part in SPLITS)
    for part in SPLITS:
        given = (sizes or {}).get(part, {})
        lists[part]["problems"] = given.get("problems", lists[part]["problems"])
        if by_count:
            lists[part]["scenes"] = None
            generated[part] = given.get("scenes", generated[part])
    return {"lists": lists, "generated": generated, "official": official}


def resolve(ref: str, split: str | None, overrides: dict[str, str]) -> tuple[Suite, Sampler]:
    """A suite by name, or a sampler (built-in name or YAML path) on `split`."""
    known = suites()
    if ref in known:
        suite = known[ref]
        params = {**{k: str(v) for k, v in suite.params.items()}, **overrides}
        if split and split != suite.split:
            raise TgcError(f"suite {ref} is on the {suite.split} split", hint="drop --split, or sample its sampler")
    else:
        if ref not in builtin_samplers() and not Path(ref).is_file():
            raise TgcError(
                f"'{ref}' is neither a suite, a built-in sampler nor a file",
                hint=did_you_mean(ref, [*known, *builtin_samplers()]) or "see `tgc suites`",
            )
        sampler = load_sampler(ref, overrides)
        # a sampler's suite is named by its `sampler:` key, made a legal name (it names problems)
        return Suite(pddl_name(sampler.name), ref, {}, split or "tiny"), sampler
    return suite, load_sampler(suite.sampler, params)


def _assign(scenes: dict[str, SceneGraph], plan: dict, where: str) -> tuple[dict[str, list[str]], list[str]]:
    """Scene names per split: the official lists where the source has those scenes, else by
    count; and the scenes left over, in reserve (none beside official lists)."""
    lists = plan["lists"]
    names = sorted(scenes)
    listed = {s: (lists[s]["scenes"] if isinstance(lists[s]["scenes"], list) else []) for s in SPLITS}
    if set(listed["train"]) & set(names):
        out = {}
        for split in SPLITS:
            if lists[split]["scenes"] == "rest":
                out[split] = [n for n in names if n not in listed["train"]]
            else:
                missing = [n for n in listed[split] if n not in scenes]
                if missing:
                    raise TgcError(
                        f"{where} lacks scenes of the official {split} split: {', '.join(missing[:6])}"
                        + (f" and {len(missing) - 6} more" if len(missing) > 6 else ""),
                        hint="point --scenes at a folder with all of them (e.g. the whole benchmark)",
                    )
                out[split] = list(listed[split])
            if not out[split]:
                raise TgcError(f"{where} has no scenes left for the {split} split")
        return out, []
    need = plan["generated"]
    official = plan.get("official", {})
    if isinstance(official.get("train"), list) and set(official["train"]) & set(names):
        kept = _by_count_on_the_official_split(names, official, need, where)
        if kept is not None:
            return kept, []
    if len(names) < need["train"] + need["test"]:
        raise TgcError(
            f"{where} has {len(names)} scene(s); this split needs {need['train']} for training and "
            f"{need['test']} for testing",
            hint="add scenes, or use --generate",
        )
    used = need["train"] + need["test"]
    assignment = {"train": names[: need["train"]], "test": names[need["train"] : used]}
    moved = [n for n in assignment["test"] if n in (official.get("train") or [])]
    if moved:  # too few of the official test scenes here: say which training scenes are tested on
        log.warning(
            "%s: the test split takes %d scene(s) of the official training split: %s",
            where,
            len(moved),
            ", ".join(moved),
        )
    return assignment, names[used:]


def _by_count_on_the_official_split(names: list[str], official: dict, need: dict, where: str) -> dict | None:
    """Scenes by count from a source that has the official split's scenes: each part's from its
    own official list where it has enough (the test part: the official test list, or the scenes
    not in training), said on stderr, so no training scene of the benchmark is tested on; else
    None, and the caller splits by count."""
    train = [n for n in official["train"] if n in names]
    test_list = official["test"] if isinstance(official["test"], list) else [n for n in names if n not in train]
    test = [n for n in test_list if n in names]
    if len(train) < need["train"] or len(test) < need["test"]:
        return None
    log.warning(
        "%s holds the official split's scenes: the %d train scene(s) come from its train list and the %d test "
        "scene(s) from its test list (%s)",
        where,
        need["train"],
        need["test"],
        ", ".join(test[: need["test"]]),
    )
    return {"train": train[: need["train"]], "test": test[: need["test"]]}


def collect_scenes(folder: Path) -> dict[str, tuple[SceneGraph, str]]:
    """The scenes of every scene file under `folder` (one per scene name, the first in path order)."""
    from tgc.scenes.load import detect, load_scene

    if not folder.is_dir():
        raise TgcError.in_file(folder, "not a folder of scene files")
    scenes: dict[str, tuple[SceneGraph, str]] = {}
    for path in sorted(
        p for p in folder.rglob("*") if p.is_file() and p.suffix.lower() in (".npz", ".json", ".yaml", ".yml", ".pddl")
    ):
        if detect(path) == "pddl" and "(:domain" not in path.read_text(errors="replace")[:2000].lower():
            continue  # a domain file beside the problems
        scene = load_scene(path).scene
        scenes.setdefault(scene.name, (scene, str(path)))
    if not scenes:
        raise TgcError.in_file(folder, "holds no scene files", hint="tgc reads .npz, .json, .yaml and .pddl scenes")
    return scenes


def generated_scenes(preset: str, seed: int, plan: dict) -> dict[str, tuple[SceneGraph, str]]:
    count = plan["generated"]["train"] + plan["generated"]["test"]
    return {name: (scene, origin) for name, scene, origin in map(partial(_generated, preset, seed), range(count))}


def _generated(preset: str, seed: int, index: int) -> tuple[str, SceneGraph, str]:
    """The `index`-th generated scene of a seed: its name, the scene, where it came from."""
    from tgc.scenes.generator import generate

    scene = generate(preset, seed * 1000 + index)
    return scene.name, scene, f"generator preset {preset} seed {seed * 1000 + index}"


RESERVE_FACTOR = 4  # generated scenes tried per scene a split needs, before giving up on a sampler


class _SceneSupply:
    """The scenes of each split, in order: the assigned ones, then reserves for those that
    cannot give a sampler's tasks (the folder's unassigned scenes, or more generated ones;
    none beyond an official split's own list)."""

    def __init__(self, scenes_dir: Path | None, generate: str | None, seed: int, plan: dict):
        self.generate, self.seed = generate, seed
        self.pool = collect_scenes(scenes_dir) if scenes_dir else generated_scenes(generate, seed, plan)
        self.where = str(scenes_dir) if scenes_dir else f"the {generate} generator"
        self.assignment, self.reserves = _assign({n: s for n, (s, _) in self.pool.items()}, plan, self.where)
        self.generated = len(self.pool)
        self.cap = RESERVE_FACTOR * self.generated

    def scenes(self, part: str):
        """(name, scene, origin) for `part`, as long as the caller asks and there are any."""
        for name in self.assignment[part]:
            yield (name, *self.pool[name])
        while self.reserves:
            name = self.reserves.pop(0)
            yield (name, *self.pool[name])
        while self.generate and self.generated < self.cap:
            self.generated += 1
            yield _generated(self.generate, self.seed, self.generated - 1)


def _domain_copy(ref: str, files: dict[str, str]) -> dict[str, str]:
    """How the sampled folder names its domain so that it stands alone (`tgc bench` from any
    directory, after a move): a built-in by name; a spec or PDDL file copied under spec/, with
    the files it extends at the same relative places."""
    from tgc.dsl.spec import spec_files
    from tgc.resources import builtin_domains

    if ref in builtin_domains():
        return {"domain_ref": ref}
    top = Path(ref).resolve()
    chain = spec_files(top) if top.suffix.lower() in (".yaml", ".yml") else [top]
    root = Path(os.path.commonpath([p.parent for p in chain]))
    for path in chain:
        files[f"spec/{path.relative_to(root).as_posix()}"] = read_source(path).text
    return {"domain_ref": f"spec/{top.relative_to(root).as_posix()}"}


def _sizes(*layers: dict[str, dict[str, int]]) -> dict[str, dict[str, int]]:
    """The suite sizes of the sampler's `suite:` key with the command line's on top."""
    out: dict[str, dict[str, int]] = {part: {} for part in SPLITS}
    for layer in layers:
        for part, given in layer.items():
            out[part].update(given)
    return out


def sample(
    ref: str,
    out: Path,
    seed: int,
    scenes_dir: Path | None = None,
    generate: str | None = None,
    split: str | None = None,
    overrides: dict[str, str] | None = None,
    quiet: bool = False,
    sizes: dict[str, dict[str, int]] | None = None,
) -> dict:
    """Sample a suite into `out` (a progress bar on a terminal, but `quiet`); returns the manifest."""
    from tgc.backends.pddl import render_domain, render_problem
    from tgc.loading import load_domain
    from tgc.passes.bind import bind
    from tgc.passes.sample import SceneCannotServe, TaskSampler
    from tgc.passes.scrub import scrub

    suite, sampler = resolve(ref, split or generate, overrides or {})
    plan = split_plan(suite.split, sampler.split, _sizes(sampler.sizes, sizes or {}))
    if (scenes_dir is None) == (generate is None):
        raise TgcError("give --scenes DIR or --generate tiny|medium (one of them)")
    domain = load_domain(sampler.domain, sampler.domain_params)
    check_sampler(sampler, domain)  # before the scenes load: its errors come at once
    supply = _SceneSupply(scenes_dir, generate, seed, plan)
    files = {"domain.pddl": render_domain(domain)}
    manifest: dict[str, Any] = {
        "suite": suite.name,
        "sampler": sampler.name,
        "params": sampler.params,
        "split": suite.split,
        "seed": seed,
        "domain": domain.name,
        **_domain_copy(sampler.domain, files),
        "domain_params": sampler.domain_params,
        "source": supply.where,
        "problems": [],
        "skipped_scenes": [],
    }
    number = 0
    with progress_bar(sum(plan["lists"][p]["problems"] for p in SPLITS), "problem", quiet, desc="sampling") as bar:
        for part in SPLITS:
            total = plan["lists"][part]["problems"]
            if total == 0:
                continue
            if not supply.assignment[part]:
                raise TgcError(
                    f"the {part} split asks for {total} problem(s) on no scenes", hint="give it a scene or more"
                )
            per_scene = math.ceil(total / len(supply.assignment[part]))
            first = number
            for scene_name, scene, origin in supply.scenes(part):
                if number - first >= total:
                    break
                try:
                    tasks = TaskSampler(sampler, domain, scene)
                    drawn = [tasks.task(seed, index) for index in range(min(per_scene, total - (number - first)))]
                except SceneCannotServe as why:
                    reason = why.message + (f" ({why.hint})" if why.hint else "")
                    manifest["skipped_scenes"].append({"scene": scene_name, "split": part, "reason": reason})
                    continue
                for task in drawn:
                    made = f"tgc sample {suite.name}, seed {seed}: scene {scene_name}\n{task.comment}"
                    name = f"{scene_name}_{suite.name}_problem{number}"
                    problem = bind(domain, scene, replace(task, name=name, comment=made.strip()))
                    entry = {
                        "file": f"{part}/problem{number}.pddl",
                        "split": part,
                        "scene": scene_name,
                        "scene_source": origin,
                        "start": task.inputs[sampler.start_input],
                        "inputs": {
                            k: [list(t) for t in v] if isinstance(v, tuple) else v for k, v in task.inputs.items()
                        },
                        "objects": len(problem.objects),
                        "facts": len(problem.init),
                        "goal_size": sampler.count,
                    }
                    if suite.scrub and part == "test":  # as officially: the authors' SCRUB sparsifies the test problems
                        full = problem
                        problem = scrub(domain, problem, "authors")
                        entry.update(
                            objects=len(problem.objects),
                            facts=len(problem.init),
                            objects_total=len(full.objects),
                            facts_total=len(full.init),
                        )
                    files[entry["file"]] = render_problem(problem)
                    manifest["problems"].append(entry)
                    number += 1
                    bar.update()
            if number - first < total:
                skipped = [s for s in manifest["skipped_scenes"] if s["split"] == part]
                raise TgcError(
                    f"sampler {sampler.name}: {supply.where} gave {number - first} of the {total} {part} problems; "
                    f"{len(skipped)} scene(s) could not give its tasks",
                    hint=(f"the first: {skipped[0]['scene']}: {skipped[0]['reason']}" if skipped else "add scenes"),
                )
    files["manifest.json"] = json.dumps(manifest, indent=1) + "\n"
    write_folder(out, files)
    return manifest
