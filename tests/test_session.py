"""tgc.Session: a scene bound once and updated in place plans what a fresh bind of the same
scene would (the same problem, facts for facts), and its plans validate on that problem."""

from __future__ import annotations

import dataclasses
import os
import random
import subprocess
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import ROOT
from tgc import Session, ir, plan
from tgc.errors import Source, TgcError
from tgc.passes.bind import Task, bind
from tgc.scenes.generator import generate
from tgc.validate import parse_plan, validate_plan

FLAT = ROOT / "examples" / "scenes" / "flat.yaml"
FUZZED = Session("rearrangement", FLAT)  # one session the fuzzer's updates accumulate on


def _random_update(session: Session, rng: random.Random) -> dict:
    scene = session.scene
    items, receptacles = scene.of_kind("item"), scene.of_kind("receptacle")
    locations = scene.of_kind("location")
    choice = rng.randrange(5)
    if choice == 4:  # the agent elsewhere: another room's door
        doors = sorted(place for place, _ in scene.relations()["door"])
        return {"inputs": {"start": rng.choice(doors)}}
    if choice == 0 and items:
        item, target = rng.choice(items), rng.choice(receptacles)
        location = scene.parent(target)
        return {"move": [{"name": item, "location": location, "on": target}]}
    if choice == 1 and items:
        return {"move": [{"name": rng.choice(items), "location": rng.choice(locations)}]}
    if choice == 2:
        target = rng.choice(receptacles)
        number = rng.randrange(10**6)
        return {
            "add": [
                {
                    "kind": "item",
                    "name": f"item{number}_cup_smallitem",
                    "class": "cup",
                    "location": scene.parent(target),
                    "on": target,
                }
            ]
        }
    if items:
        return {"remove": [rng.choice(items)]}
    return {}


def _copy(session: Session):
    """A copy of the session's scene as it is now, through its JSON form."""
    from tgc.scenes.scenefile import dump_scene, load_scene_file

    return load_scene_file(Source("copy.json", dump_scene(session.scene, "json")))


def _fresh(session: Session) -> ir.Problem:
    """The problem a fresh bind makes of a copy of the session's scene as it is now."""
    return bind(session.domain, _copy(session), Task(dict(session.inputs)))


@pytest.mark.parametrize("domain", ["rearrangement", "courier", "lifted-rearrangement"])
@pytest.mark.parametrize("seed", [0, 1])
def test_updates_give_the_problem_a_fresh_bind_gives(domain, seed):
    rng = random.Random(seed)
    session = Session(domain, generate("tiny", seed), params={"bag_slots": "2"} if "courier" in domain else None)
    for _ in range(25):
        session.update(**_random_update(session, rng))
        ours, fresh = session.problem(), _fresh(session)
        assert set(ours.init) == set(fresh.init)
        # the facts kept in order between updates: the order a new session sorts them into at once
        assert ours.init == Session(session.domain, _copy(session), dict(session.inputs)).problem().init
        assert {o.name: o.type for o in ours.objects} == {o.name: o.type for o in fresh.objects}


def test_a_session_plans_valid_plans_and_replans_after_a_move():
    session = Session("rearrangement", FLAT)
    goal = "inreceptacle(item20_apple_smallitem, receptacle10_refrigerator)"
    first = session.plan(goal, timeout=60)
    assert first.status == "solved"
    assert validate_plan(session.domain, session.problem(goal), parse_plan(Source("plan", "\n".join(first.plan))))
    table = "receptacle12_dining_table"
    session.update(
        move=[
            {
                "name": "item20_apple_smallitem",
                "location": session.scene.parent("receptacle10_refrigerator"),
                "on": "receptacle10_refrigerator",
            }
        ]
    )
    assert session.plan(goal, timeout=60).length == 0  # the map now says it is done
    session.update(move=[{"name": "item20_apple_smallitem", "location": session.scene.parent(table), "on": table}])
    again = session.plan(goal, timeout=60)
    fresh = dataclasses.replace(_fresh(session), goal=session.problem(goal).goal)
    assert again.status == "solved" and again.plan == plan(session.domain, fresh, timeout=60, scrub="instances").plan
    assert validate_plan(session.domain, fresh, parse_plan(Source("plan", "\n".join(again.plan))))


def test_feedback_sets_the_robots_own_state():
    session = Session("rearrangement", FLAT)
    session.update(
        true=["holds(robot, item20_apple_smallitem)", "holdsany(robot)"],
        false=["inreceptacle(item20_apple_smallitem, receptacle12_dining_table)"],
    )
    problem = session.problem()
    assert ir.Atom("holds", (ir.Constant("robot"), ir.Constant("item20_apple_smallitem"))) in problem.init
    session.update(clear_feedback=True)
    assert ir.Atom("holds", (ir.Constant("robot"), ir.Constant("item20_apple_smallitem"))) not in session.problem().init
    # the robot's state about an object taken out goes with it, in the same update or a later
    # one: the problem stays one of the objects there are (found by the fuzzer below)
    for updates in (
        [{"true": ["holds(robot, item20_apple_smallitem)"], "remove": ["item20_apple_smallitem"]}],
        [{"true": ["holds(robot, item21_cup_smallitem)", "holdsany(robot)"]}, {"remove": ["item21_cup_smallitem"]}],
    ):
        for update in updates:
            session.update(**update)
        assert set(session.problem().init) == set(_fresh(session).init) | {a for a, v in session.feedback.items() if v}
    assert session.feedback == {ir.Atom("holdsany", (ir.Constant("robot"),)): True}


@pytest.mark.parametrize(
    "update, message",
    [
        ({"remove": ["room1_kitchen"]}, "only receptacles and items"),
        ({"inputs": {"start": "room1_kitchen"}}, "start"),
        (
            {"remove": ["item20_apple_smallitem"], "move": [{"name": "item20_apple_smallitem", "location": "x"}]},
            "not in the scene",
        ),
        ({"move": [{"name": "nothing", "location": "x"}]}, "not in the scene"),
        ({"add": [{"kind": "item", "name": "item9_cup_smallitem", "class": "cup"}]}, "needs 'location'"),
        ({"true": ["holds(robot)"]}, "holds"),
    ],
)
def test_bad_updates_are_clear_errors_and_change_nothing(update, message):
    session = Session("rearrangement", FLAT)
    before = set(session.problem().init)
    with pytest.raises(TgcError, match=message):
        session.update(**update)
    assert set(session.problem().init) == before


def run_tgc_python(script):
    return subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)


def test_the_robot_example_replans_as_its_map_changes():
    result = run_tgc_python(ROOT / "examples" / "robot" / "replan.py")
    assert result.returncode == 0, result.stderr
    first, moved, removed = result.stdout.splitlines()
    assert int(first.split()[2]) > int(moved.split()[4]) > 0 and "unknown object" in removed


JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers() | st.text(max_size=30),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=10), inner, max_size=4),
    max_leaves=12,
)
NAMES = st.sampled_from(["item20_apple_smallitem", "receptacle10_refrigerator", "room1_kitchen", "nothing", ""])
ENTRY = st.dictionaries(
    st.sampled_from(["kind", "name", "class", "location", "on", "size", "openable"]), NAMES | JSON_VALUES
)


@settings(max_examples=int(os.environ.get("TGC_FUZZ_UPDATES", 150)), deadline=None)
@given(
    st.fixed_dictionaries(
        {},
        optional={
            "add": st.lists(ENTRY, max_size=2),
            "remove": st.lists(NAMES | JSON_VALUES, max_size=2),
            "move": st.lists(ENTRY, max_size=2),
            "inputs": st.dictionaries(st.sampled_from(["start", "other"]), NAMES | JSON_VALUES, max_size=2),
            "true": st.lists(st.text(max_size=40) | st.just("holds(robot, item20_apple_smallitem)"), max_size=2),
        },
    )
)
def test_any_update_is_applied_or_one_clear_error_that_changes_nothing(update):
    """What a client sends (tgc serve passes these on): either it applies, or a TgcError and
    the session's problem is as it was; never another exception."""
    session = FUZZED
    before = set(session.problem().init)
    try:
        session.update(**update)
    except TgcError:
        assert set(session.problem().init) == before
    else:  # applied: still the problem a fresh bind gives
        assert set(session.problem().init) == set(_fresh(session).init) | {a for a, v in session.feedback.items() if v}
        session.update(clear_feedback=True)


def test_a_replan_the_update_did_not_touch_reuses_the_plan_a_fresh_one_equals(monkeypatch):
    """A move outside the SCRUBbed problem leaves it as it was: the session's replan is the last
    plan, validated on the current problem, and the plan tgc plan gives on a fresh bind; a move
    of the goal's item changes it, and it is planned again."""
    session = Session("rearrangement", FLAT)
    goal = "inreceptacle(item20_apple_smallitem, receptacle10_refrigerator)"
    first = session.plan(goal, timeout=60)
    bed = "receptacle13_bed"
    session.update(move=[{"name": "item23_teddy_bear_mediumitem", "location": session.scene.parent(bed), "on": bed}])
    again = session.plan(goal, timeout=60)
    fresh = dataclasses.replace(_fresh(session), goal=session.problem(goal).goal)
    assert "planned last" in again.message and again.planner_seconds == 0
    assert again.plan == first.plan == plan(session.domain, fresh, timeout=60, scrub="instances").plan
    # another such move changes no fact that validation read: its verdict stands, unvalidated
    sink = "receptacle11_sink"
    session.update(move=[{"name": "item23_teddy_bear_mediumitem", "location": session.scene.parent(sink), "on": sink}])
    validations = []
    monkeypatch.setattr("tgc.validate.validate_plan", lambda *args: validations.append(args))
    third = session.plan(goal, timeout=60)
    monkeypatch.undo()
    assert "planned last" in third.message and third.plan == first.plan and not validations
    fresh = dataclasses.replace(_fresh(session), goal=session.problem(goal).goal)
    assert validate_plan(session.domain, fresh, parse_plan(Source("plan", "\n".join(third.plan))))
    table = "receptacle12_dining_table"
    session.update(move=[{"name": "item20_apple_smallitem", "location": session.scene.parent(table), "on": table}])
    moved = session.plan(goal, timeout=60)
    assert "planned last" not in moved.message and moved.status == "solved" and moved.plan != first.plan
    budgeted = session.plan(goal, budget=1)  # a budget's plan depends on the wall: planned every time
    assert "planned last" not in budgeted.message
