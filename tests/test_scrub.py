"""SCRUB as a pass: the authors' sparsification, checked on the official benchmark."""

from __future__ import annotations

import dataclasses
import itertools
from collections import defaultdict
from pathlib import Path

import networkx as nx
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import OFFICIAL_PDDL, needs_more_items_than_exist, needs_official, official_problems, run_tgc
from tgc import ir
from tgc.backends.planners import PLANNERS
from tgc.backends.planners.base import Result
from tgc.backends.planners.fast_downward import FastDownward
from tgc.dsl.sampler import load_sampler
from tgc.errors import Source, read_source
from tgc.loading import load_domain, load_problem
from tgc.passes.bind import bind
from tgc.passes.sample import TaskSampler
from tgc.passes.scrub import rooms_between, scrub, steiner_rooms
from tgc.pddl.reader import parse_problem
from tgc.planning import plan
from tgc.scenes.generator import generate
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
        ours = scrub(domain, full, "authors")
        assert set(ours.objects) == set(official.objects), official.name
        assert set(ours.init) == set(official.init), official.name
        assert ours.goal == official.goal


@needs_official
@pytest.mark.parametrize("folder", scrub_folders(lifted=True), ids=lambda p: p.name)
def test_lifted_scrub_keeps_the_goal_classes(folder):
    """Lifted: every instance of a goal class stays, with the way to it; the authors' problem
    additionally keeps the other items inside receptacles of goal classes."""
    for domain, full, official in pairs(folder):
        ours = scrub(domain, full, "authors")
        kept = {o.name for o in ours.objects}
        assert kept <= {o.name for o in official.objects}, official.name
        goal_classes = {a.name for g in ir.walk(full.goal) if isinstance(g, ir.Atom) for a in g.args}
        for fact in full.init:
            if fact.predicate in ("itemclass", "receptacleclass") and fact.args[1].name in goal_classes:
                assert fact.args[0].name in kept


def conformance_folders() -> list[Path]:
    """The issue's conformance set: every shared tiny train and test folder, and the medium
    training folders, of v2-v5 (full problems)."""
    if not OFFICIAL_PDDL.is_dir():
        return []
    return sorted(p for p in OFFICIAL_PDDL.iterdir() if p.is_dir() and "scrub" not in p.name)


def authors_folder(folder: Path) -> Path:
    """taskographyv2tiny1_test → taskographyv2tiny1scrub_test, taskographyv2tiny1 → …scrub."""
    base, _, split = folder.name.partition("_")
    return OFFICIAL_PDDL / (base + "scrub" + ("_" + split if split else ""))


def names(problem: ir.Problem) -> set[str]:
    return {o.name for o in problem.objects}


@needs_official
@pytest.mark.parametrize("folder", conformance_folders(), ids=lambda p: p.name)
def test_ours_keep_no_more_than_the_authors(folder):
    """paths ⊆ the authors' scrubbed problem (or, where ../shared has none, our authors mode,
    which equals theirs on the grounded folders), and instances ⊆ paths: every 4th problem per
    folder (TGC_CONFORMANCE=all: every one)."""
    domain = load_domain(BUILTIN[folder.name[12]])
    theirs = authors_folder(folder)
    for path in official_problems(folder, 4):
        full = parse_problem(read_source(path), domain)
        official = parse_problem(read_source(theirs / path.name), domain) if theirs.is_dir() else None
        authors = names(official) if official else names(scrub(domain, full, "authors"))
        paths, instances = scrub(domain, full, "paths"), scrub(domain, full, "instances")
        assert names(instances) <= names(paths) <= authors, path
        assert set(paths.init) <= set(full.init) and paths.goal == full.goal


@needs_official
@pytest.mark.parametrize("folder", conformance_folders(), ids=lambda p: p.name)
def test_lama_first_solves_our_scrubbed_problems(folder):
    """`tgc plan --scrub` (instances, falling back to paths) solves within 30 s and the plan
    validates on the full problem, wherever a plan exists. Every 20th problem per folder here;
    TGC_CONFORMANCE=all plans them all."""
    domain = load_domain(BUILTIN[folder.name[12]])
    for path in official_problems(folder, 20):
        full = load_problem(path, domain)
        if needs_more_items_than_exist(full):
            continue  # no plan exists (56 official lifted problems); a planner only times out on them
        report = plan(domain, full, "fd-lama-first", timeout=30, scrub="instances")
        assert report.status == "solved", (path, report.status, report.message)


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
        assert small.init == scrub(domain, full, "authors").init


def test_compile_scrub(tmp_path):
    """The default (paths) drops the bedroom, on no path between the agent and the goal;
    the authors' mode keeps every room."""
    flat = Path(__file__).parent.parent / "examples" / "scenes" / "flat.yaml"
    goal = "inreceptacle(item20_apple_smallitem, receptacle10_refrigerator)"
    texts = {}
    for mode in ([], ["authors"]):
        out = tmp_path / (mode[0] if mode else "paths")
        result = run_tgc("compile", "rearrangement", "--scene", flat, "--goal", goal, "--scrub", *mode, "--out", out)
        assert result.returncode == 0, result.stderr
        texts[out.name] = (out / "problem.pddl").read_text()
    for text in texts.values():
        assert "receptacle10_refrigerator - receptacle" in text and "room2_living_room - room" in text
        assert "item22_book_smallitem" not in text and "receptacle13_bed" not in text
    assert "room3_bedroom - room" in texts["authors"] and "room3_bedroom" not in texts["paths"]


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 8), st.floats(0.1, 0.5), st.data())
def test_rooms_between_are_the_rooms_on_simple_paths(size, density, data):
    """Against a brute force over every simple path between two terminals."""
    graph = nx.gnp_random_graph(size, density, seed=data.draw(st.integers(0, 10**6)))
    terminals = set(data.draw(st.lists(st.sampled_from(range(size)), min_size=1, unique=True)))
    expected = set(terminals)
    for a, b in itertools.combinations(sorted(terminals), 2):
        for path in nx.all_simple_paths(graph, a, b):
            expected |= set(path)
    rooms = {str(v): {str(u) for u in graph[v]} for v in graph}
    assert rooms_between(rooms, {str(t) for t in terminals}) == {str(v) for v in expected}


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 12), st.floats(0.05, 0.6), st.data())
def test_steiner_rooms_join_the_terminals_within_the_rooms_on_simple_paths(size, density, data):
    """The routes mode's rooms: connected within each component, every terminal, no room off
    every simple path between terminals, the same rooms for the same graph, and on a tree
    exactly the rooms on paths."""
    graph = nx.gnp_random_graph(size, density, seed=data.draw(st.integers(0, 10**6)))
    if data.draw(st.booleans()):
        graph = nx.minimum_spanning_tree(graph)
    terminals = {str(t) for t in data.draw(st.lists(st.sampled_from(range(size)), min_size=1, unique=True))}
    start = {t for t in terminals if data.draw(st.booleans())}
    rooms = {str(v): {str(u) for u in graph[v]} for v in graph}
    kept = steiner_rooms(rooms, terminals, start)
    assert terminals <= kept <= rooms_between(rooms, terminals)
    assert kept == steiner_rooms(rooms, terminals, start)
    joined = nx.relabel_nodes(graph, str).subgraph(kept)
    for component in nx.connected_components(nx.relabel_nodes(graph, str)):
        if component & terminals:
            assert nx.is_connected(joined.subgraph(component & kept))
    if nx.is_forest(graph):
        assert kept == rooms_between(rooms, terminals)


def test_routes_keep_one_route_across_a_grid_of_rooms():
    """Opposite corners of a 6×6 grid: paths keeps all 36 rooms, routes one shortest route."""
    grid = nx.grid_2d_graph(6, 6)
    rooms = {f"{a}_{b}": {f"{c}_{d}" for c, d in grid[(a, b)]} for a, b in grid}
    assert len(rooms_between(rooms, {"0_0", "5_5"})) == 36
    route = steiner_rooms(rooms, {"0_0", "5_5"}, {"0_0"})
    assert len(route) == 11 and nx.is_connected(grid.subgraph(tuple(map(int, r.split("_"))) for r in route))


def generated_problem(sampler_name: str, params: dict[str, str], seed: int):
    sampler = load_sampler(sampler_name, params)
    domain = load_domain(sampler.domain, sampler.domain_params)
    scene = generate("tiny", seed)
    return domain, bind(domain, scene, TaskSampler(sampler, domain, scene).task(seed, 0))


GENERATED = [("rearrangement", {"k": "3"}), ("courier", {}), ("lifted-rearrangement", {})]


@settings(max_examples=6, deadline=None)
@given(st.sampled_from(GENERATED), st.integers(0, 1000))
def test_scrubbed_plans_of_generated_tasks_solve_the_full_problem(case, seed):
    """Generated scene → sampled task → each SCRUB mode → fd-lama-first → valid on the full
    problem, and instances ⊆ routes ⊆ paths ⊆ authors."""
    domain, full = generated_problem(*case, seed)
    kept = {mode: names(scrub(domain, full, mode)) for mode in ("authors", "paths", "routes", "instances")}
    assert kept["instances"] <= kept["routes"] <= kept["paths"] <= kept["authors"]
    lifted = domain.relations.instances
    for mode in (
        ("instances",) if lifted else ("authors", "paths", "routes")
    ):  # FD needs minutes on lifted authors' ones
        small = scrub(domain, full, mode)
        report = plan(domain, small, "fd-lama-first", timeout=60)
        assert report.status == "solved", (mode, report.message)
        verdict = validate_plan(domain, full, parse_plan(Source("plan", "\n".join(report.plan))))
        assert verdict, (mode, verdict.message)


def test_a_failed_instance_plan_falls_back_to_the_complete_scrub(monkeypatch):
    """The instance mode's problem is refused once; the routes mode's plan is then reported."""
    calls = []
    real = PLANNERS["fd-lama-first"]

    class RefusesFirst(FastDownward):
        def solve_ir(self, domain, problem, workdir, timeout, memory_mb):
            calls.append(len(problem.objects))
            result = real.solve_ir(domain, problem, workdir, timeout, memory_mb)
            return result if len(calls) > 1 else Result("unsolvable", None, result.wall)

    monkeypatch.setitem(PLANNERS, "refuses-first", RefusesFirst("refuses-first", real.options, optimal=False))
    domain, full = generated_problem("lifted-rearrangement", {}, 3)
    report = plan(domain, full, "refuses-first", timeout=60, scrub="instances")
    assert len(calls) == 2 and calls[0] < calls[1]  # the instance problem is the smaller one
    assert report.status == "solved" and report.scrub == "routes" and report.scrub_fallback
    assert report.objects_kept == len(scrub(domain, full, "routes").objects)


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
    result = run_tgc("scrub", "rearrangement", full, "--out", tmp_path / "small.pddl", "--stats", "--mode", "authors")
    assert result.returncode == 0, result.stderr
    rows = {line[:22].strip(): line[22:].split() for line in result.stdout.splitlines()[2:]}
    assert rows["objects"] == ["165", "40"]
    assert int(rows["ground operators"][1]) < int(rows["ground operators"][0])
    assert int(rows["state variables"][1]) < int(rows["state variables"][0])
    domain = load_domain("rearrangement")
    official = parse_problem(read_source(OFFICIAL_PDDL / "taskographyv2tiny1scrub_test" / "problem90.pddl"), domain)
    written = parse_problem(read_source(tmp_path / "small.pddl"), domain)
    assert set(written.init) == set(official.init)


def test_instances_follow_a_tour_from_the_agent():
    """The instance mode keeps, per goal literal, the item nearest to where the tour is and then
    the receptacle nearest to that item, not the one nearest to the agent (a sink beside the
    agent, and one beside the cup): rooms r0 - r1 - r2, the agent in r0, cups in r1 and r2."""
    from tgc.passes.scrub import _Links, _nearest_instances

    facts = [("in", "s0", "r0"), ("in", "s1", "r1"), ("in", "c1", "r1"), ("in", "c2", "r2")]
    facts += [("conn", "r0", "r1"), ("conn", "r1", "r2")]
    facts += [("isa", "c1", "cup"), ("isa", "c2", "cup"), ("isa", "s0", "sink"), ("isa", "s1", "sink")]
    init = tuple(ir.Atom(p, (ir.Constant(a), ir.Constant(b))) for p, a, b in facts)
    relations = ir.ScrubRelations(follow=("in",), connectivity=("conn",), instances=("isa",))
    links = _Links(ir.Problem("p", "d", init=init), relations, "instances")
    assert _nearest_instances(links, [["cup", "sink"]], {"r0"}) == {"c1", "s1"}
    # two cups asked for: a different cup (and sink) per literal, the second from where the first ended
    assert _nearest_instances(links, [["cup", "sink"], ["cup", "sink"]], {"r0"}) == {"c1", "s1", "c2", "s0"}
    # a second tour (choices for the plan's improvement) takes the instances the first did not
    assert _nearest_instances(links, [["cup", "sink"]], {"r0"}, tours=2) == {"c1", "s1", "c2", "s0"}
    assert _nearest_instances(links, [["cup", "sink"]], {"r0"}, tours=3) == {"c1", "s1", "c2", "s0"}


@needs_official
def test_the_improvement_chooses_among_more_instances_than_the_planner():
    """In instances mode the plan is improved on the SCRUBbed problem with IMPROVE_CHOICES
    instances per goal literal, which holds every object the planner's problem does (so its
    plan is a plan there) and more instances of each goal class."""
    from tgc.planning import IMPROVE_CHOICES, improvement_target

    domain = load_domain("lifted-rearrangement")
    full = load_problem(OFFICIAL_PDDL / "taskographyv4tiny5_test" / "problem96.pddl", domain)
    target = scrub(domain, full, "instances")
    wider = improvement_target(domain, full, "instances", target)
    assert names(target) < names(wider) <= names(scrub(domain, full, "routes"))
    classes = {a.name for f in ir.walk(full.goal) if isinstance(f, ir.Atom) for a in f.args}
    of_class = defaultdict(set)
    for fact in full.init:
        if fact.predicate in domain.relations.instances and fact.args[1].name in classes:
            of_class[fact.args[1].name].add(fact.args[0].name)
    for kept in (names(target), names(wider)):
        assert all(kept & instances for instances in of_class.values())
    assert any(len(names(wider) & i) > len(names(target) & i) for i in of_class.values())
    assert all(len(names(wider) & i) <= IMPROVE_CHOICES * len(full.goal.operands) for i in of_class.values())
    assert improvement_target(domain, full, "routes", target) is target


LOCKS = Path(__file__).parent / "data" / "locks"


def _locks(problem: str):
    domain = load_domain(str(LOCKS / "locks.yaml"))
    return domain, load_problem(LOCKS / problem, domain)


def test_no_plan_after_a_lossy_scrub_is_not_unsolvable():
    """The locks domain's section follows nothing to the keys: SCRUB drops the key, and its
    problem has no plan. The full problem has one, so `plan --scrub` returns it, says why."""
    domain, problem = _locks("problem.pddl")
    report = plan(domain, problem, "fd-lama-first", timeout=30, scrub="paths")
    assert report.status == "solved" and report.scrub is None and report.scrub_fallback
    assert validate_plan(domain, problem, parse_plan(Source("plan", "\n".join(report.plan))))
    assert "drops objects plans need" in report.message and "scrub --check" in report.message
    result = run_tgc("plan", LOCKS / "locks.yaml", LOCKS / "problem.pddl", "--scrub", "--json")
    assert result.returncode == 0 and '"status": "solved"' in result.stdout


def test_unsolvable_after_scrub_only_with_a_proof(monkeypatch):
    """No key at all: the full problem is proved unsolvable, so the answer is. Where the full
    problem is not decided, the status is no-plan-after-scrub, never unsolvable; and a domain
    that declares the mode complete takes SCRUB's proof without planning the full problem."""
    domain, problem = _locks("nokey.pddl")
    assert plan(domain, problem, "fd-lama-first", timeout=30, scrub="paths").status == "unsolvable"
    import tgc.planning

    real = tgc.planning.attempt
    planned = []

    def full_times_out(report, engine, domain_, problem_, target, *rest, **options):
        planned.append(len(target.objects))
        real(report, engine, domain_, problem_, target, *rest, **options)
        if target is problem_:
            report.status = "timeout"

    monkeypatch.setattr(tgc.planning, "attempt", full_times_out)
    lossy, locked = _locks("problem.pddl")
    report = plan(lossy, locked, "fd-lama-first", timeout=30, scrub="paths")
    assert report.status == "no-plan-after-scrub" and "scrub --check" in report.message
    planned.clear()
    complete = dataclasses.replace(lossy, relations=dataclasses.replace(lossy.relations, complete=("paths",)))
    assert plan(complete, locked, "fd-lama-first", timeout=30, scrub="paths").status == "unsolvable"
    assert planned == [5]  # the scrubbed problem only: its proof stands


def test_builtin_sections_declare_their_complete_modes():
    for name in ("flat-rearrangement", "rearrangement", "courier", "lifted-rearrangement", "lifted-courier"):
        assert load_domain(name).relations.complete == ("authors", "paths", "routes")


def test_scrub_check_counts_kept_lost_and_undecided_on_given_problems():
    result = run_tgc("scrub", LOCKS / "locks.yaml", "--check", "--problems", LOCKS, "--timeout", "20")
    assert result.returncode == 1, result.stderr
    assert "nokey.pddl" in result.stdout and "ok (no plan either way)" in result.stdout
    assert "plan lost" in result.stdout and "longer optimum: 4 steps, not 3" in result.stdout
    assert "dropped but used by the full optimum: key1, shelf" in result.stdout
    assert "1 of 3 problems keep their optimal plans, 2 lose them, 0 undecided" in result.stdout
    kept = run_tgc("scrub", LOCKS / "locks.yaml", "--check", "--problems", LOCKS / "nokey.pddl")
    assert kept.returncode == 0 and "1 of 1 problems keep" in kept.stdout


def test_scrub_check_is_no_pass_where_nothing_was_decided():
    """Full problems that time out are undecided: not passes; all undecided is exit 1, said so."""
    from tgc.scrub_check import LOST, UNDECIDED, CheckedProblem

    undecided = CheckedProblem("p", "timeout", None, "solved", 5, 3, 9)
    assert undecided.outcome == UNDECIDED and undecided.verdict == "undecided: the full problem is timeout"
    assert CheckedProblem("p", "solved", 5, "timeout", None, 3, 9).outcome == UNDECIDED
    assert CheckedProblem("p", "solved", 5, "unsolvable", None, 3, 9).outcome == LOST
    result = run_tgc(
        "scrub", LOCKS / "locks.yaml", "--check", "--problems", LOCKS / "problem.pddl", "--timeout", "0.001"
    )
    assert result.returncode == 1 and "0 undecided" not in result.stdout
    assert "no problem was decided" in result.stderr
