"""SCRUB as a pass: the authors' sparsification, checked on the official benchmark."""

from __future__ import annotations

from pathlib import Path

import pytest

from conftest import OFFICIAL_PDDL, needs_official, run_tgc, solve_lama_first
from tgc import ir
from tgc.backends.pddl import render_domain, render_problem
from tgc.errors import Source, read_source
from tgc.loading import load_domain, load_problem
from tgc.passes.scrub import scrub
from tgc.pddl.reader import parse_problem
from tgc.suites import sample
from tgc.validate import parse_plan, validate_plan

BUILTIN = {"2": "rearrangement", "3": "courier", "4": "lifted-rearrangement", "5": "lifted-courier"}


def scrub_folders(lifted: bool) -> list[Path]:
    if not OFFICIAL_PDDL.is_dir():
        return []
    return sorted(p for p in OFFICIAL_PDDL.glob("*scrub_test") if (p.name[12] in "45") == lifted)


def pairs(folder: Path):
    domain = load_domain(BUILTIN[folder.name[12]])
    full = OFFICIAL_PDDL / folder.name.replace("scrub_test", "_test")
    for path in sorted(folder.glob("problem*.pddl")):
        yield (domain, parse_problem(read_source(full / path.name), domain), parse_problem(read_source(path), domain))


@needs_official
@pytest.mark.parametrize("folder", scrub_folders(lifted=False), ids=lambda p: p.name)
def test_grounded_scrub_is_the_authors(folder):
    """Every grounded official test problem scrubs to exactly the authors' scrubbed problem."""
    for domain, full, official in pairs(folder):
        ours = scrub(domain, full)
        assert set(ours.objects) == set(official.objects), official.name
        assert set(ours.init) == set(official.init), official.name
        assert ours.goal == official.goal


@needs_official
@pytest.mark.parametrize("folder", scrub_folders(lifted=True), ids=lambda p: p.name)
def test_lifted_scrub_keeps_the_goal_classes(folder):
    """Lifted: every instance of a goal class stays, with the way to it; the authors' problem
    additionally keeps the other items inside receptacles of goal classes."""
    for domain, full, official in pairs(folder):
        ours = scrub(domain, full)
        kept = {o.name for o in ours.objects}
        assert kept <= {o.name for o in official.objects}, official.name
        goal_classes = {a.name for g in ir.walk(full.goal) if isinstance(g, ir.Atom) for a in g.args}
        for fact in full.init:
            if fact.predicate in ("itemclass", "receptacleclass") and fact.args[1].name in goal_classes:
                assert fact.args[0].name in kept


@needs_official
@pytest.mark.parametrize(
    "folder,number",
    [("taskographyv2tiny2_test", 41), ("taskographyv3tiny10bagslots3_test", 45), ("taskographyv4tiny5_test", 96)],
)
def test_plans_of_scrubbed_problems_solve_the_full_ones(folder, number, tmp_path):
    domain = load_domain(BUILTIN[folder[12]])
    full = load_problem(OFFICIAL_PDDL / folder / f"problem{number}.pddl", domain)
    small = scrub(domain, full)
    assert len(small.objects) < len(full.objects)
    (tmp_path / "d.pddl").write_text(render_domain(domain))
    (tmp_path / "p.pddl").write_text(render_problem(small))
    plan = parse_plan(Source("plan", solve_lama_first(tmp_path / "d.pddl", tmp_path / "p.pddl", tmp_path / "fd")))
    verdict = validate_plan(domain, full, plan)
    assert verdict, verdict.message


def test_scrub_suite_scrubs_the_test_problems(tmp_path):
    sample("taskographyv2tiny1scrub", tmp_path / "scrub", seed=4, generate="tiny")
    sample("taskographyv2tiny1", tmp_path / "full", seed=4, generate="tiny")
    for number in (0, 39):
        a = (tmp_path / "scrub" / "train" / f"problem{number}.pddl").read_text()
        b = (tmp_path / "full" / "train" / f"problem{number}.pddl").read_text()
        assert a.replace("taskographyv2tiny1scrub", "taskographyv2tiny1") == b
    domain = load_domain("rearrangement")
    for number in (40, 94):
        small = parse_problem(read_source(tmp_path / "scrub" / "test" / f"problem{number}.pddl"), domain)
        full = parse_problem(read_source(tmp_path / "full" / "test" / f"problem{number}.pddl"), domain)
        assert small.goal == full.goal and set(small.init) < set(full.init)
        assert small.init == scrub(domain, full).init


def test_compile_scrub(tmp_path):
    flat = Path(__file__).parent.parent / "examples" / "scenes" / "flat.yaml"
    goal = "inreceptacle(item20_apple_smallitem, receptacle10_refrigerator)"
    result = run_tgc("compile", "rearrangement", "--scene", flat, "--goal", goal, "--scrub", "--out", tmp_path)
    assert result.returncode == 0, result.stderr
    text = (tmp_path / "problem.pddl").read_text()
    assert "receptacle10_refrigerator - receptacle" in text and "room3_bedroom - room" in text  # every room stays
    assert "item22_book_smallitem" not in text and "receptacle13_bed" not in text


def test_scrub_needs_declared_relations(tmp_path):
    spec = tmp_path / "d.yaml"
    spec.write_text('domain: d\ntypes: [room]\npredicates:\n  at: "r: room"\nscrub:\n  follow: [at]\n')
    result = run_tgc("compile", "d.yaml", "--out", tmp_path / "o", cwd=tmp_path)
    assert result.returncode == 2 and "d.yaml:6:12: error: scrub.follow takes binary predicates" in result.stderr
    (tmp_path / "p.pddl").write_text("(define (domain d) (:predicates (p)))")
    (tmp_path / "q.pddl").write_text("(define (problem q) (:domain d) (:init (p)) (:goal (p)))")
    result = run_tgc("compile", "p.pddl", "--problem", "q.pddl", "--scrub", "--out", tmp_path / "o", cwd=tmp_path)
    assert result.returncode == 2 and "does not declare the relations SCRUB follows" in result.stderr


@needs_official
def test_scrub_command_with_stats(tmp_path):
    full = OFFICIAL_PDDL / "taskographyv2tiny1_test" / "problem90.pddl"
    result = run_tgc("scrub", "rearrangement", full, "--out", tmp_path / "small.pddl", "--stats")
    assert result.returncode == 0, result.stderr
    rows = {line[:22].strip(): line[22:].split() for line in result.stdout.splitlines()[2:]}
    assert rows["objects"] == ["165", "40"]
    assert int(rows["ground operators"][1]) < int(rows["ground operators"][0])
    assert int(rows["state variables"][1]) < int(rows["state variables"][0])
    domain = load_domain("rearrangement")
    official = parse_problem(read_source(OFFICIAL_PDDL / "taskographyv2tiny1scrub_test" / "problem90.pddl"), domain)
    written = parse_problem(read_source(tmp_path / "small.pddl"), domain)
    assert set(written.init) == set(official.init)
