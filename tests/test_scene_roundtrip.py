"""Every official problem, read as a scene and bound with our built-in domain, gives back its
own objects and initial facts exactly (as sets). The agent's start and the number of bag slots
belong to the task: they are carried through from the problem."""

from __future__ import annotations

from functools import lru_cache

import pytest

from conftest import OFFICIAL_PDDL, needs_official, official_problems
from tgc.errors import read_source
from tgc.loading import load_domain
from tgc.passes.bind import Task, bind
from tgc.scenes.pddl_problem import scene_from_problem

BUILTIN = {"2": "rearrangement", "3": "courier", "4": "lifted-rearrangement", "5": "lifted-courier"}


@lru_cache(maxsize=None)
def domain(version: str, params: tuple):
    return load_domain(BUILTIN[version], dict(params))


def folders():
    return sorted(p for p in OFFICIAL_PDDL.iterdir() if p.is_dir()) if OFFICIAL_PDDL.is_dir() else []


@needs_official
@pytest.mark.parametrize("folder", folders(), ids=lambda p: p.name)
def test_official_problems_round_trip_through_scenes(folder):
    """Every 4th problem per folder (TGC_CONFORMANCE=all: every one)."""
    problems = official_problems(folder, 4)
    assert problems
    for path in problems:
        read = scene_from_problem(read_source(path))
        bound = bind(
            domain(folder.name[len("taskographyv")], tuple(sorted(read.params.items()))),
            read.scene,
            Task({"start": read.start}, read.goal),
        )
        assert set(bound.objects) == set(read.problem.objects), path
        assert set(bound.init) == set(read.problem.init), path
        assert len(bound.init) == len(read.problem.init), f"{path}: duplicate facts"
