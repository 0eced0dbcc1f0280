"""tgc.transport's transport bound: never above the optimum Fast Downward's own translator and
blind A* prove, on generated carrying problems of every shape it takes (one-way roads, costs,
an object in the hand at the start, a goal on the agent's position, putting down on the way),
and none where its argument does not hold (two hands, a bag, a chute); and the moving part it
stands on."""

from __future__ import annotations

import random
import time

import pytest
from test_bounds import fd_optimum

from conftest import OFFICIAL_PDDL, needs_official
from tgc import transport as transport_module
from tgc.backends.sas import Operator
from tgc.bounds import counted_task, lower_bound
from tgc.errors import Source
from tgc.loading import load_domain, load_problem
from tgc.passes.scrub import scrub
from tgc.planning import plan
from tgc.transport import (
    anytime_plan,
    cheapest_plan,
    moving_part,
    tour_bound,
    tour_plan,
    transport,
    transport_bound,
)
from tgc.validate import Step, parse_plan, validate_plan


def carrying(
    seed: int,
    hands: int = 1,
    bag: bool = False,
    chute: bool = False,
    stow: bool = False,
    kinds: bool = False,
    both: bool = False,
    lids: bool = False,
    undo: bool = False,
    one_slot: bool = False,
) -> tuple[str, str]:
    """A random carrying problem: a road graph (a ring, some roads one way, some shortcuts), an
    agent with `hands` hands (or, with `bag`, a bag that holds any number), objects to carry to
    their goals; with `chute`, one more way to put an object down: into a chute at the first
    node, which takes it to the last; with `stow`, a sack besides the hand, where the hand
    stows what it holds and takes it back anywhere (with `one_slot`, one object at a time);
    with `kinds`, goals that ask for an object of a kind put down at a node, any object of it
    (lifted rearrangement's goals), and with `both` as well as a goal per object, so that one
    put may make two goals true, and with `undo` picking an object up makes its kind's goal
    false where it lay (lifted rearrangement's picks: then one object serves one goal only);
    with `lids`, nodes under a lid, opened there before anything is picked up or put down there."""
    rng = random.Random(seed)
    costs = rng.random() < 0.5
    nodes = [f"n{k}" for k in range(rng.randint(4, 7))]
    roads = {(a, b) for a, b in zip(nodes, nodes[1:] + nodes[:1])}
    roads |= {(b, a) for a, b in sorted(roads) if rng.random() < 0.7}
    roads |= {tuple(rng.sample(nodes, 2)) for _ in range(rng.randint(0, 3))}
    items = [f"i{k}" for k in range(rng.randint(1, 3))]
    held = items[0] if rng.random() < 0.25 else None
    hand_names = [f"h{k}" for k in range(hands)]
    init = [f"(at {rng.choice(nodes)})", *(f"(road {a} {b})" for a, b in sorted(roads))]
    init += [f"(chute {nodes[0]} {nodes[-1]})"] if chute else []
    init += [] if bag else [f"(free {h})" for h in hand_names[1 if held else 0 :]]
    init += [f"(holding {hand_names[0]} {held})"] if held else []
    init += [f"(item-at {i} {rng.choice(nodes)})" for i in items if i != held]
    init += [f"(= (road-cost {a} {b}) {rng.randint(1, 3)})" for a, b in sorted(roads)] if costs else []
    init += ["(= (total-cost) 0)"] if costs else []
    kind_of = {i: rng.choice(["k0", "k1"]) for i in items}
    kinds = kinds or both or undo
    init += [f"(kind {i} {k})" for i, k in kind_of.items()] if kinds else []
    init += [f"(closed {n})" for n in nodes if lids and rng.random() < 0.5]
    init += ["(sack-empty)"] if one_slot else []
    goal = [] if kinds and not both else [f"(item-at {i} {rng.choice(nodes)})" for i in items]
    if both:
        goal += sorted({f"(served {kind_of[i]} {place[8:-1].split()[1]})" for i, place in zip(items, goal)})
    elif undo:  # a goal per object of its kind, any of which may serve it (more make it unsolvable)
        goal = sorted({f"(served {kind_of[i]} {rng.choice(nodes)})" for i in items})
    elif kinds:
        goal = sorted({f"(served {rng.choice(list(kind_of.values()))} {rng.choice(nodes)})" for _ in items})
    goal += [f"(at {rng.choice(nodes)})"] if rng.random() < 0.3 else []
    pay = (lambda amount: f"(increase (total-cost) {amount})") if costs else (lambda amount: "")
    free, taken, given = ("", "", "") if bag else ("(free ?h)", "(not (free ?h))", "(free ?h)")
    room, filled, emptied = ("(sack-empty)", "(not (sack-empty))", "(sack-empty)") if one_slot else ("", "", "")
    stow_actions = f"""(:action stow :parameters (?h - hand ?i - item) :precondition (and (holding ?h ?i) {room})
    :effect (and (in-sack ?i) (not (holding ?h ?i)) {given} {filled} {pay(1)}))
  (:action take :parameters (?h - hand ?i - item) :precondition (and (in-sack ?i) {free})
    :effect (and (holding ?h ?i) (not (in-sack ?i)) {taken} {emptied} {pay(1)}))"""
    chute_action = f"""(:action chute :parameters (?h - hand ?i - item ?a ?b - node)
    :precondition (and (at ?a) (holding ?h ?i) (chute ?a ?b))
    :effect (and (item-at ?i ?b) (not (holding ?h ?i)) {given} {pay(1)}))"""
    unlidded = "(not (closed ?n))" if lids else ""
    open_action = f"""(:action open :parameters (?n - node) :precondition (and (at ?n) (closed ?n))
    :effect (and (not (closed ?n)) {pay(1)}))"""
    domain = f"""(define (domain carrying)
  (:requirements :strips :typing :negative-preconditions{" :action-costs" if costs else ""})
  (:types node item hand kind)
  (:predicates (at ?n - node) (road ?a ?b - node) (item-at ?i - item ?n - node)
               (holding ?h - hand ?i - item) (free ?h - hand) (chute ?a ?b - node) (in-sack ?i - item)
               (kind ?i - item ?k - kind) (served ?k - kind ?n - node) (closed ?n - node) (sack-empty))
  {"(:functions (road-cost ?a ?b - node) (total-cost))" if costs else ""}
  (:action move :parameters (?a ?b - node) :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b) {pay("(road-cost ?a ?b)")}))
  (:action pick :parameters (?h - hand ?i - item ?n - node {"?k - kind" if undo else ""})
    :precondition (and (at ?n) (item-at ?i ?n) {free} {unlidded} {"(kind ?i ?k)" if undo else ""})
    :effect (and (holding ?h ?i) (not (item-at ?i ?n)) {taken} {"(not (served ?k ?n))" if undo else ""} {pay(1)}))
  (:action drop :parameters (?h - hand ?i - item ?n - node {"?k - kind" if kinds else ""})
    :precondition (and (at ?n) (holding ?h ?i) {"(kind ?i ?k)" if kinds else ""} {unlidded})
    :effect (and (item-at ?i ?n) (not (holding ?h ?i)) {given} {"(served ?k ?n)" if kinds else ""} {pay(1)}))
  {chute_action if chute else ""}
  {stow_actions if stow else ""}
  {open_action if lids else ""})
"""
    problem = f"""(define (problem carry-{seed}) (:domain carrying)
  (:objects {" ".join(nodes)} - node {" ".join(items)} - item {" ".join(hand_names)} - hand k0 k1 - kind)
  (:init {" ".join(init)})
  (:goal (and {" ".join(goal)}))
  {"(:metric minimize (total-cost))" if costs else ""})
"""
    return domain, problem


def generated(seed: int, tmp_path, **shape):
    """A generated problem (of `carrying`'s `shape`): its files, domain, problem, SAS+ task
    and costs."""
    tmp_path.mkdir(parents=True, exist_ok=True)
    files = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    for path, text in zip(files, carrying(seed, **shape)):
        path.write_text(text)
    domain = load_domain(str(files[0]))
    problem = load_problem(files[1], domain)
    return files, domain, problem, *counted_task(domain, problem)


def bounds(seed: int, tmp_path, **shape) -> tuple[int | None, int | str]:
    """The transport bound of a generated problem and Fast Downward's optimum of it."""
    files, domain, problem, task, costs = generated(seed, tmp_path, **shape)
    found = transport_bound(task, costs) if task.verdict is None else None
    return found, fd_optimum(*files, domain, problem, tmp_path / "fd")


# a goal per object; goals any object of a kind serves; both, one put making two goals true; and
# with lids to open, which the bound pays for (without: 3 of 20 and 4 of 24 bounds the optimum)
GOALS = {
    "objects": {},
    "kinds": {"kinds": True},
    "both": {"both": True},
    "objects, lids": {"lids": True},
    "kinds, lids": {"kinds": True, "lids": True},
    "kinds, undone": {"undo": True},
}
TOURS = {
    "one hand": {},
    "a sack": {"stow": True},
    "a bag": {"bag": True},
    "a chute": {"chute": True},
    "kinds, a sack": {"kinds": True, "stow": True},
    "both, a sack": {"both": True, "stow": True},
    "lids, a sack": {"lids": True, "stow": True},
    "lids, a bag": {"lids": True, "bag": True},
    "a one-slot sack": {"stow": True, "one_slot": True},
    "lids, a one-slot sack": {"lids": True, "stow": True, "one_slot": True},
}


@pytest.mark.parametrize("goals", GOALS)
def test_the_bound_and_the_search_against_fast_downwards_optimum(goals, tmp_path):
    """On each generated problem the transport bound is at most Fast Downward's optimum (its
    own translator, blind A*) and mostly equal; cheapest_plan with it finds that optimum, by a
    plan the problem accepts at that cost, and stopped early, an f-layer no greater; weighted
    (w = 2), a plan at most twice as dear and no bound; anytime_plan, the optimum."""
    pairs, expanded = [], []
    for seed in range(24):
        files, domain, problem, task, costs = generated(seed, tmp_path / str(seed), **GOALS[goals])
        shaped = transport(task, costs) if task.verdict is None else None
        if shaped is None:
            continue
        optimum = fd_optimum(*files, domain, problem, tmp_path / str(seed) / "fd")
        pairs.append((shaped.bound(task.state), optimum))
        found = cheapest_plan(task, shaped, time.perf_counter() + 30)
        assert found.finished and found.cost == optimum, seed
        steps = parse_plan(Source("search", "\n".join(f"({task.operators[i].name})" for i in found.plan)))
        assert validate_plan(domain, problem, steps).cost == optimum
        stopped = cheapest_plan(task, shaped, time.perf_counter() + 30, states=1)
        assert not stopped.finished and stopped.plan is None and 0 < stopped.reached <= optimum
        weighted = cheapest_plan(task, shaped, time.perf_counter() + 30, weight=2)
        assert optimum <= weighted.cost <= 2 * optimum and weighted.reached == 0, seed  # no bound
        expanded.append((found.expanded, weighted.expanded))
        anytime = anytime_plan((task, costs), time.perf_counter() + 30)  # A* last: the optimum
        assert validate_plan(domain, problem, [Step(*step) for step in anytime]).cost == optimum, seed
    assert len(pairs) >= 20 and all(0 < found <= optimum for found, optimum in pairs), pairs
    a_star, weighted = (sum(counts) for counts in zip(*expanded))
    assert weighted < a_star, (a_star, weighted)  # weighting makes for fewer expansions (~110 against 140-270)
    # a kind's goal may take any of its objects: the bound takes the nearest for each at once
    assert sum(found == optimum for found, optimum in pairs) >= len(pairs) // (3 if "kinds" in goals else 2), pairs


def test_prerequisites_past_their_combinations_are_still_a_bound(monkeypatch, tmp_path):
    """Where the goals' ways to choose what to open are more than Prerequisites.cheapest tries,
    it takes the dearest goal's cheapest way alone: a weaker bound, still at most the optimum."""
    exact = [bounds(seed, tmp_path / str(seed), kinds=True, lids=True) for seed in range(16)]
    monkeypatch.setattr(transport_module, "UNION_CHOICES", 1)
    few = [bounds(seed, tmp_path / f"few-{seed}", kinds=True, lids=True)[0] for seed in range(16)]
    pairs = [(weak, found, optimum) for weak, (found, optimum) in zip(few, exact) if found is not None]
    assert len(pairs) >= 12 and all(weak <= found <= optimum for weak, found, optimum in pairs), pairs
    assert any(weak < found for weak, found, _ in pairs), pairs  # the fallback ran, and is weaker


def test_no_goal_takes_its_object_from_a_goal_that_picking_it_up_undoes(monkeypatch, tmp_path):
    """Where picking an object up makes its kind's goal there false (lifted rearrangement), the
    put that serves a goal last is its object's last: no other goal's object comes on from that
    put, which makes the bound tighter (than with those ways) on some problems, never above the
    optimum; where the goal stays (`kinds`), it is no such rule (see the GOALS test)."""
    tight = [bounds(seed, tmp_path / str(seed), undo=True, lids=seed % 2 == 1) for seed in range(24)]
    monkeypatch.setattr(transport_module, "_undone_when_picked", lambda *_: False)
    loose = [bounds(seed, tmp_path / f"loose-{seed}", undo=True, lids=seed % 2 == 1)[0] for seed in range(24)]
    triples = [(weak, found, optimum) for weak, (found, optimum) in zip(loose, tight) if found is not None]
    assert len(triples) >= 20 and all(weak <= found <= optimum for weak, found, optimum in triples), triples
    assert sum(weak < found for weak, found, _ in triples) >= 3, triples


@pytest.mark.parametrize("shape", TOURS)
def test_the_tour_bound_never_exceeds_the_optimum_and_its_walk_is_a_plan(shape, tmp_path):
    """The tour bound (the cheapest order of first picks and goal puts, and letting go of the
    hand's object between them, and the lids opened that picks and puts need) holds with a sack
    or a bag besides the hand, and is mostly the optimum there; tour_plan's walk of that order
    is a plan the problem accepts, mostly the optimum, and with a sack that holds one object,
    where the order carries two at once, the walk of an order that keeps them apart."""
    pairs, walks = [], []
    for seed in range(20):
        files, domain, problem, task, costs = generated(seed, tmp_path / str(seed), **TOURS[shape])
        if task.verdict is None:
            optimum = fd_optimum(*files, domain, problem, tmp_path / str(seed) / "fd")
            pairs.append((tour_bound(task, costs), optimum))
            walked = tour_plan((task, costs), time.perf_counter() + 30)
            if walked is not None and optimum != 0:
                verdict = validate_plan(domain, problem, [Step(*step) for step in walked])
                assert verdict and verdict.cost >= optimum, (seed, walked)
                walks.append((verdict.cost, optimum))
    pairs = [(found, optimum) for found, optimum in pairs if optimum != 0]  # the goal holds: nothing to bound
    found = [(bound, optimum) for bound, optimum in pairs if bound is not None]  # a kind's goal has no position
    assert len(found) >= 10 and all(0 < bound <= optimum for bound, optimum in found), pairs
    assert sum(bound == optimum for bound, optimum in found) >= len(found) // 2, pairs
    assert len(walks) >= len(found) // 3 and sum(cost == optimum for cost, optimum in walks) >= len(walks) * 9 // 10
    if "one-slot" in shape:  # (without keeping apart: 18 of 20, 15 of 16)
        assert len(walks) == len(pairs), walks


SHAPES = {"two hands": {"hands": 2}, "a bag": {"bag": True}, "a chute": {"chute": True}}


@pytest.mark.parametrize("shape", SHAPES)
def test_no_bound_where_its_argument_does_not_hold(shape, tmp_path):
    # with two hands, or a bag, the walks with each object held are not apart, and with a
    # chute they do not join: a one-hand bound exceeds the optimum (seed 9: 22 with one hand,
    # 16 with two, 15 with a bag)
    pairs = [bounds(seed, tmp_path / str(seed), **SHAPES[shape]) for seed in range(20)]
    assert all(found is None or found <= optimum for found, optimum in pairs), pairs
    assert sum(found is None for found, _ in pairs) >= 10


@needs_official
@pytest.mark.parametrize("suite", ["taskographyv2tiny2", "taskographyv2medium2"])
def test_official_rearrangement_bounds_and_optima_are_fast_downwards(suite):
    """On the SCRUBbed problems (the domain's optimum-keeping mode), the transport bound is at
    most Fast Downward's A* with LM-cut's optimum and at most 3 below it, and the transport
    search finds that optimum; `tgc plan --bound` reports it as found by that search."""
    domain = load_domain(str(OFFICIAL_PDDL / f"{suite}.pddl"))
    for number in range(3):
        problem = load_problem(OFFICIAL_PDDL / suite / f"problem{number}.pddl", domain)
        scrubbed = scrub(domain, problem, "paths")
        optimal = plan(domain, scrubbed, "fd-opt-lmcut", timeout=30)
        task, costs = counted_task(domain, scrubbed)
        assert optimal.cost - 3 <= transport_bound(task, costs) <= optimal.cost
        assert cheapest_plan(task, transport(task, costs), time.perf_counter() + 30).cost == optimal.cost
        bound = lower_bound(domain, problem, 30)
        assert bound.optimum and bound.value == optimal.cost and "transport bound solved" in bound.source


def test_no_moving_part_where_every_step_reads_what_another_changes():
    # a light that a switch turns on: the switch reads the position a walk changes, and the walk
    # reads the light: neither component reads only itself
    walk = Operator("walk", {0: 0, 1: 1}, [([], 0, 1)])
    back = Operator("back", {0: 1, 1: 1}, [([], 0, 0)])
    switch = Operator("switch", {0: 1, 1: 0}, [([], 1, 1)])
    assert moving_part([walk, back, switch]) is None
    assert moving_part([Operator("walk", {0: 0}, [([], 0, 1)]), Operator("back", {0: 1}, [([], 0, 0)]), switch]) == {0}


def test_a_tour_bound_its_walk_meets_is_the_optimum(tmp_path):
    """Where a sack carries besides the hand (no transport search), lower_bound gives the tour
    bound as the optimum where tour_plan's walk of its order is a plan of that cost: Fast
    Downward's optimum on each."""
    met = []
    for seed in range(8):
        files, domain, problem, task, costs = generated(seed, tmp_path / str(seed), stow=True)
        if task.verdict is None and transport(task, costs) is None:
            bound = lower_bound(domain, problem, 10)
            if bound.optimum and "met by a walk" in bound.source:
                met.append((bound.value, fd_optimum(*files, domain, problem, tmp_path / str(seed) / "fd")))
    assert len(met) >= 5 and all(value == optimum for value, optimum in met), met
