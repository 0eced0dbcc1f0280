"""PDDL → IR → PDDL → IR gives the same IR, for every official domain and problem file."""

from __future__ import annotations

from pathlib import Path

import pytest

from conftest import OFFICIAL_DOMAINS, OFFICIAL_PDDL, needs_official, official_problems
from tgc.backends.pddl import render_domain, render_problem
from tgc.errors import Source, read_source
from tgc.pddl.reader import parse_domain, parse_problem


def _domain_files() -> list[Path]:
    if not OFFICIAL_PDDL.is_dir():
        return []
    return sorted(OFFICIAL_DOMAINS.glob("*.pddl")) + sorted(OFFICIAL_PDDL.glob("*.pddl"))


def _problem_folders() -> list[Path]:
    return sorted(p for p in OFFICIAL_PDDL.iterdir() if p.is_dir()) if OFFICIAL_PDDL.is_dir() else []


def _domain_of(folder: Path) -> Path:
    return OFFICIAL_PDDL / (folder.name.removesuffix("_test") + ".pddl")


@needs_official
@pytest.mark.parametrize("path", _domain_files(), ids=lambda p: p.parent.name[-7:] + "/" + p.stem)
def test_domain_round_trip(path):
    domain = parse_domain(read_source(path))
    text = render_domain(domain)
    again = parse_domain(Source("rendered", text))
    assert again == domain
    assert render_domain(again) == text


@needs_official
@pytest.mark.parametrize("folder", _problem_folders(), ids=lambda p: p.name)
def test_every_problem_round_trips(folder):
    """Every 4th problem per folder (TGC_CONFORMANCE=all: every one)."""
    domain = parse_domain(read_source(_domain_of(folder)))
    problems = official_problems(folder, 4)
    assert problems
    for path in problems:
        problem = parse_problem(read_source(path), domain)
        text = render_problem(problem)
        again = parse_problem(Source(f"rendered {path.name}", text), domain)
        assert again == problem, path
        assert render_problem(again) == text, path
