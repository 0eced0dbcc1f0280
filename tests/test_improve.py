"""Plan improvement (tgc.improve) and `tgc plan --budget`: shorter or cheaper plans of the same
task, never worse, always valid on the full problem."""

from __future__ import annotations

import json
import time

from conftest import OFFICIAL_PDDL, ROOT, needs_bfws, needs_official, run_tgc
from tgc import ir
from tgc.errors import Source, read_source
from tgc.improve import Clock, improve
from tgc.loading import load_domain, load_problem
from tgc.passes.ground import ground
from tgc.pddl.reader import parse_domain, parse_problem
from tgc.validate import Step, parse_plan, validate_plan

COSTS = ROOT / "tests" / "data" / "costs"
CARRY = ROOT / "examples" / "authoring"


def read_pddl(domain_file, problem_file):
    domain = parse_domain(read_source(domain_file))
    return domain, parse_problem(read_source(problem_file), domain)


def roads(metric: bool):
    domain, problem = read_pddl(COSTS / "roads-domain.pddl", COSTS / "roads-problem.pddl")
    if not metric:
        problem = ir.Problem(problem.name, domain.name, problem.objects, problem.init, problem.goal)
    return domain, problem


def test_a_detour_is_cut():
    domain, problem = roads(metric=False)
    detour = [
        ("drive", ("a", "b")),
        ("drive", ("b", "c")),
        ("fly", ("c", "b")),
        ("drive", ("b", "c")),
        ("drive", ("c", "d")),
    ]
    assert validate_plan(domain, problem, [Step(*s) for s in detour])
    better = improve(ground(domain, problem), detour, time.perf_counter() + 10)
    assert better == [("fly", ("a", "d"))]  # unit costs: one flight


def test_costs_are_what_is_minimised():
    domain, problem = roads(metric=True)
    better = improve(ground(domain, problem), [("fly", ("a", "d"))], time.perf_counter() + 10)
    assert better == [("drive", ("a", "b")), ("drive", ("b", "c")), ("drive", ("c", "d"))]  # cost 6, not 10
    assert validate_plan(domain, problem, [Step(*s) for s in better]).cost == 6


def test_a_non_plan_is_left_alone():
    domain, problem = roads(metric=False)
    assert improve(ground(domain, problem), [("drive", ("b", "c"))], time.perf_counter() + 10) is None


def test_conditional_effects_and_derived_predicates():
    domain = load_domain(str(CARRY / "carry.yaml"))
    problem = load_problem(CARRY / "problem.pddl", domain)
    plan = run_tgc(
        "plan", CARRY / "carry.yaml", CARRY / "problem.pddl", "--planner", "mcts", "--json", "--timeout", "60"
    )
    steps = [
        tuple([s.strip("()").split()[0], tuple(s.strip("()").split()[1:])]) for s in json.loads(plan.stdout)["plan"]
    ]
    better = improve(ground(domain, problem), steps, time.perf_counter() + 10)
    assert len(better) <= len(steps) and validate_plan(domain, problem, [Step(*s) for s in better])


def test_budget_improves_with_restarts_and_an_anytime_planner_leaves_it_time():
    result = run_tgc("plan", CARRY / "carry.yaml", CARRY / "problem.pddl", "--budget", "5", "--json")
    report = json.loads(result.stdout)
    assert result.returncode == 0 and report["status"] == "solved" and report["planner"] == "fd-lama-first"
    assert report["first_length"] >= report["length"] == 12  # carry's optimum
    assert report["wall_seconds"] <= 5
    chosen = run_tgc(
        "plan", CARRY / "carry.yaml", CARRY / "problem.pddl", "--budget", "3", "--planner", "portfolio", "--json"
    )
    report = json.loads(chosen.stdout)
    assert report["planner"] == "portfolio" and report["length"] == 12 and report["wall_seconds"] <= 3


DELIVERY = ROOT / "tests" / "data" / "delivery"


def delivery():
    return read_pddl(DELIVERY / "domain.pddl", DELIVERY / "problem.pddl")


def steps(text: str) -> list[tuple[str, tuple[str, ...]]]:
    return [(line.split()[0], tuple(line.split()[1:])) for line in text.strip().splitlines()]


FAR_FIRST = """
move c0 c1
move c1 c2
move c2 c3
move c3 c4
move c4 c5
pick b c5
move c5 c6
drop b c6
move c6 c5
move c5 c4
move c4 c3
move c3 c2
move c2 c1
pick a c1
move c1 c2
drop a c2
"""

SHORTEST = steps(
    """
move c0 c1
pick a c1
move c1 c2
drop a c2
move c2 c3
move c3 c4
move c4 c5
pick b c5
move c5 c6
drop b c6
"""
)


def test_the_work_is_reordered_where_the_routes_cost_least():
    """The far parcel first (16 steps): the moves are one effect component, the picks and drops
    the work; delivering a first and re-planning the routes gives the shortest plan, which no
    neighbourhood of depth 1 or 2 around the first plan's states reaches."""
    domain, problem = delivery()
    first = steps(FAR_FIRST)
    assert validate_plan(domain, problem, [Step(*s) for s in first])
    grounded = ground(domain, problem)
    assert improve(grounded, first, time.perf_counter() + 10) == SHORTEST
    assert improve(grounded, SHORTEST, time.perf_counter() + 10) == SHORTEST  # never worse


def test_work_that_returns_to_a_state_it_left_is_cut():
    """Parcel a dropped on the way (c3) and picked up again: the drop and the pick undo each
    other, so both go, and the routes around them are re-planned."""
    domain, problem = delivery()
    parked = steps(
        """
move c0 c1
pick a c1
move c1 c2
move c2 c3
drop a c3
move c3 c4
move c4 c3
pick a c3
move c3 c2
drop a c2
"""
    )
    detour = parked + SHORTEST[4:]  # then b as in the shortest plan
    assert validate_plan(domain, problem, [Step(*s) for s in detour])
    assert improve(ground(domain, problem), detour, time.perf_counter() + 10, depth=0) == SHORTEST


def test_only_a_position_is_routed(tmp_path):
    """The reorder routes the plan's biggest effect component only where it is a position
    (each action makes false what it requires and true no more than that): the delivery's
    moves are; an action that makes true more than it makes false (`put` here; IPC assembly's
    `assemble` by a conditional effect) would have its route searches walk combinations of its
    fluents, so that component is not routed, and the plan is left to the other means."""
    from tgc.improve import _moving_part, _Task

    domain, problem = delivery()
    task = _Task(ground(domain, problem))
    assert _moving_part(task, [task.ops[step] for step in SHORTEST])[0]
    accumulating = {  # unconditionally, and by a conditional effect
        "(and (not (free ?p)) (in ?p ?w) (has ?w ?p))",
        "(and (not (free ?p)) (in ?p ?w) (when (free ?w) (has ?w ?p)))",
    }
    for effect in accumulating:
        (tmp_path / "domain.pddl").write_text(
            "(define (domain stack) (:requirements :conditional-effects) (:predicates (free ?p) (in ?p ?w)"
            f" (has ?w ?p)) (:action put :parameters (?p ?w) :precondition (free ?p) :effect {effect}))"
        )
        (tmp_path / "problem.pddl").write_text(
            "(define (problem p) (:domain stack) (:objects a b w) (:init (free a) (free b) (free w))"
            " (:goal (and (in a w) (in b w))))"
        )
        domain = load_domain(str(tmp_path / "domain.pddl"))
        grounded = ground(domain, load_problem(tmp_path / "problem.pddl", domain))
        task, plan = _Task(grounded), [("put", ("a", "w")), ("put", ("b", "w"))]
        assert _moving_part(task, [task.ops[step] for step in plan]) == (0, []), effect
        assert improve(grounded, plan, time.perf_counter() + 10) == plan


CHOICE = ROOT / "tests" / "data" / "choice"


def choice(name: str):
    return read_pddl(CHOICE / "domain.pddl", CHOICE / f"{name}.pddl")


FETCH_FAR = """
move c0 c1
move c1 c2
move c2 c3
move c3 c4
move c4 c5
move c5 c6
pick far c6
move c6 c5
move c5 c4
move c4 c3
move c3 c2
store far n c2
"""


def test_another_object_serves_a_goal_that_names_none():
    """The bin is to be full of any parcel, and the first plan fetches the far one: the near
    parcel swapped in for it (in every step that names it: its pick, where it lies, and its
    store) gives the shortest plan, which no reorder of the far parcel's work and no
    neighbourhood (depth 0 here) reaches."""
    domain, problem = choice("any-parcel")
    first = steps(FETCH_FAR)
    assert validate_plan(domain, problem, [Step(*s) for s in first])
    better = improve(ground(domain, problem), first, time.perf_counter() + 10, depth=0)
    assert better == steps("move c0 c1\npick a c1\nmove c1 c2\nstore a n c2")


def test_another_object_picked_up_by_another_action_serves_the_goal():
    """As above, but the near parcel lies in a box, and another action picks it up there: the
    swap makes each step an action that names the new parcel and keeps what links it to the
    others (the parcel held for the store), whatever its name."""
    domain, problem = choice("any-parcel-boxed")
    first = steps(FETCH_FAR)
    assert validate_plan(domain, problem, [Step(*s) for s in first])
    better = improve(ground(domain, problem), first, time.perf_counter() + 10, depth=0)
    assert better == steps("move c0 c1\nunbox a x c1\nmove c1 c2\nstore a n c2")


def test_another_bin_in_one_step():
    """Both parcels stored in the near bin, walking back for the second: the far bin swapped in
    for that one store alone gives the shortest plan (a swap in every step that names the bin
    would carry the first parcel to the far bin too)."""
    domain, problem = choice("any-bin")
    one_bin = steps(
        """
move c0 c1
pick a c1
move c1 c2
store a n c2
move c2 c3
move c3 c4
move c4 c5
pick c c5
move c5 c4
move c4 c3
move c3 c2
store c n c2
"""
    )
    assert validate_plan(domain, problem, [Step(*s) for s in one_bin])
    better = improve(ground(domain, problem), one_bin, time.perf_counter() + 10, depth=0)
    assert better == one_bin[:7] + steps("pick c c5\nmove c5 c6\nstore c f c6")


def test_a_kick_swaps_an_object_where_one_can_be():
    """Iterated local search's kick makes one random swap besides its block moves, whatever it
    costs, so the descent after it starts from another choice of objects: here, from the
    shortest plan, the far parcel in place of the near one."""
    import random

    from tgc.improve import _reorderer, _Task

    domain, problem = choice("any-parcel")
    task = _Task(ground(domain, problem))
    shortest = [task.ops[step] for step in steps("move c0 c1\npick a c1\nmove c1 c2\nstore a n c2")]
    reorderer = _reorderer(task, shortest, Clock(work=10_000))
    kicked = reorderer.kick(reorderer.schedule(shortest[1::2], 100), random.Random(0), moves=0)
    assert [str(op.action) for op in kicked.work] == ["(pick far c6)", "(store far n c2)"]
    assert task.is_goal(task.run(kicked.plan())[-1]) and kicked.cost == 12


def test_a_cheaper_plan_found_another_way_is_improved_instead():
    domain, problem = choice("any-parcel")
    grounded, shortest = ground(domain, problem), steps("move c0 c1\npick a c1\nmove c1 c2\nstore a n c2")
    no_work = Clock(work=1)  # nothing is improved: what is returned is where it starts
    assert improve(grounded, steps(FETCH_FAR), clock=no_work, others=(shortest,)) == shortest
    not_a_plan = shortest[:2]  # and one that is no plan is not taken
    assert improve(grounded, steps(FETCH_FAR), clock=Clock(work=1), others=(not_a_plan,)) == steps(FETCH_FAR)


def test_a_budget_searches_over_the_moves_contracted_and_the_default_does_not(monkeypatch):
    """With a budget, tgc.transport's weighted A* gets a share of it and its plan is improved
    where it is cheaper (not where the share would not pay for its SAS+ task); the default's
    fixed work (the same plan on any machine) runs no search that depends on the wall."""
    import tgc.transport
    from tgc.planning import plan

    calls = []

    def recorded(counted, deadline):
        calls.append(deadline - time.perf_counter())
        return None

    monkeypatch.setattr(tgc.transport, "anytime_plan", recorded)
    domain, problem = choice("any-parcel")
    assert plan(domain, problem, timeout=30).length == 4 and not calls
    assert plan(domain, problem, timeout=30, budget=3).length == 4
    assert len(calls) == 1 and 0 < calls[0] < 1.5
    assert plan(domain, problem, timeout=30, budget=0.3).length == 4 and len(calls) == 1  # no time for it


def test_restarts_keep_the_plan_valid_and_never_worse():
    domain, problem = delivery()
    grounded = ground(domain, problem)
    for plan in (steps(FAR_FIRST), SHORTEST):
        better = improve(grounded, plan, time.perf_counter() + 0.3, restarts=True)
        assert validate_plan(domain, problem, [Step(*s) for s in better]) and len(better) <= len(plan)


def test_a_clock_of_work_ends_by_work_and_never_by_the_wall():
    clock = Clock(work=10)
    assert not clock.over(10) and clock.over(1) and not clock.timed_out
    walled = Clock(deadline=time.perf_counter() - 1)
    assert walled.over() and walled.timed_out


def test_the_default_improvement_gives_one_plan_whatever_the_wall_clock_says(monkeypatch):
    """A work-bounded improvement reads no clock: the same plan with time frozen or racing (a
    loaded machine), and a smaller amount of work stops it earlier the same way every time."""
    domain, problem = delivery()
    grounded = ground(domain, problem)
    first = steps(FAR_FIRST)
    normal = improve(grounded, first, restarts=True, clock=Clock(work=50_000))
    ticks = iter(range(0, 10**9, 1000))
    monkeypatch.setattr("tgc.improve.time.perf_counter", lambda: float(next(ticks)))
    assert improve(grounded, first, restarts=True, clock=Clock(work=50_000)) == normal
    small = [improve(grounded, first, clock=Clock(work=40)) for _ in range(2)]
    assert small[0] == small[1] and validate_plan(domain, problem, [Step(*s) for s in small[0]])


def test_patience_ends_the_kicks_before_the_work_and_keeps_the_plan():
    """Kicks of an order already at its best find nothing: with patience they stop after that
    many, long before a large amount of work is spent, and the plan is the one the whole work
    gives."""
    domain, problem = delivery()
    grounded = ground(domain, problem)
    clocks = [Clock(work=200_000), Clock(work=200_000)]
    plans = [improve(grounded, steps(FAR_FIRST), restarts=True, clock=c, patience=p) for c, p in zip(clocks, (None, 3))]
    assert plans[0] == plans[1] == SHORTEST
    assert clocks[0].spent > 200_000 > 20 * clocks[1].spent


@needs_bfws
def test_plan_improves_by_default_and_a_chosen_planner_plans_alone():
    """Without --planner: fd-lama-first, its plan improved (`first_length` is the planner's);
    with one, its own plan unless --improve is given."""
    files = (DELIVERY / "domain.pddl", DELIVERY / "problem.pddl")
    default = json.loads(run_tgc("plan", *files, "--json").stdout)
    assert default["planner"] == "fd-lama-first" and default["length"] == 10 and default["first_length"] >= 10
    alone = json.loads(run_tgc("plan", *files, "--json", "--planner", "bfws").stdout)
    assert alone["status"] == "solved" and alone["first_length"] is None
    improved = json.loads(run_tgc("plan", *files, "--json", "--planner", "bfws", "--improve").stdout)
    assert improved["length"] == 10 and improved["first_length"] == alone["length"]
    raw = json.loads(run_tgc("plan", *files, "--json", "--no-improve").stdout)
    assert raw["first_length"] is None


def test_a_budget_clock_owes_the_floor_before_its_deadline_counts():
    """A budget's improvement does the default's work (its floor) however early the deadline,
    so a budget's plan is never worse than the default's; the cap still ends it all."""
    past = time.perf_counter() - 1
    owed = Clock(past, floor=5, cap=time.perf_counter() + 60)
    assert not any(owed.over() for _ in range(4)) and owed.over() and owed.timed_out and not owed.capped
    capped = Clock(past, floor=10**9, cap=past)
    assert capped.over() and capped.capped
    assert (
        Clock(work=3, cap=past + 100).waits_until == past + 100
        and Clock(past + 5, cap=past + 100).waits_until == past + 5
    )


@needs_official
def test_a_budget_too_short_for_the_default_gives_no_worse_a_plan():
    """A budget that ends before the first plan arrives: the plan is still improved by the
    default's work, never returned as the planner gave it, nor worse than the default's."""
    from tgc.planning import plan

    domain = load_domain(str(OFFICIAL_PDDL / "taskographyv2tiny10.pddl"))
    problem = load_problem(OFFICIAL_PDDL / "taskographyv2tiny10" / "problem1.pddl", domain)
    default = plan(domain, problem, scrub="instances")
    short = plan(domain, problem, scrub="instances", budget=0.01, started=time.perf_counter())
    assert short.status == default.status == "solved" and short.first_length > default.length
    assert short.length <= default.length


def test_an_improvement_the_validator_rejects_costs_no_plan(monkeypatch, caplog):
    """Where the improvement's ground problem is not the problem (a grounding bug once made
    a 3-step plan 0 steps, and `tgc plan` said "invalid"), the planner's valid plan is the answer,
    and tgc says what happened."""
    from tgc.planning import plan

    monkeypatch.setattr("tgc.improve.improve", lambda *_, **__: [])  # "improved" to nothing
    domain, problem = read_pddl(DELIVERY / "domain.pddl", DELIVERY / "problem.pddl")
    report = plan(domain, problem, timeout=60)
    assert report.status == "solved" and report.length == report.first_length >= 10
    assert validate_plan(domain, problem, parse_plan(Source("plan", "\n".join(report.plan))))
    assert "the planner's plan is kept" in report.message and "please report this" in caplog.text


def test_a_neighbourhood_search_that_cannot_finish_in_the_work_left_is_not_started():
    """Six tokens on six places, every place linked to every other: each state has 30
    successors, so the depth-2 search around a 6-step plan would generate ~6,300 states, more
    than a clock of 3,000 units has; it is not started (it would find nothing shorter and spend
    all of it), and the plan stays as it is. With 30,000 units it runs (and generates fewer: it
    meets states twice)."""
    import itertools

    from test_sas import TOKEN_ACTIONS, TOKENS

    places = [f"p{i}" for i in range(6)]
    links = " ".join(f"(link {p} {q})" for p, q in itertools.permutations(places, 2))
    starts = " ".join(f"(at t{i} p{i})" for i in range(6))
    goal = " ".join(f"(at t{i} p{(i + 1) % 6})" for i in range(6))
    domain = parse_domain(Source("domain.pddl", TOKENS.replace("ACTIONS", TOKEN_ACTIONS["move"])))
    problem = parse_problem(
        Source(
            "problem.pddl",
            f"(define (problem wide) (:domain tokens) (:objects t0 t1 t2 t3 t4 t5 - token "
            f"{' '.join(places)} - place) (:init {links} {starts}) (:goal (and {goal})))",
        ),
        domain,
    )
    grounded = ground(domain, problem)
    steps = [("move", (f"t{i}", f"p{i}", f"p{(i + 1) % 6}")) for i in range(6)]
    short, long = Clock(work=3_000), Clock(work=30_000)
    assert improve(grounded, steps, depth=2, clock=short) == steps
    assert short.spent < 1_000
    assert improve(grounded, steps, depth=2, clock=long) == steps
    assert long.spent > 3_000  # the depth-2 search, to its end


BAG = DELIVERY / "bag-domain.pddl", DELIVERY / "bag-problem.pddl"
ONE_AT_A_TIME = """
move c0 c1
pick a c1
move c1 c2
move c2 c3
move c3 c4
move c4 c5
move c5 c6
drop a c6
move c6 c5
move c5 c4
move c4 c3
move c3 c2
pick b c2
move c2 c3
move c3 c4
move c4 c5
drop b c5
"""


def test_a_block_of_work_is_done_while_the_item_in_hand_is_stowed():
    """Parcel a carried to the far end first, then b (17 steps, the best order one at a time):
    stowing a in the bag while b is carried, and taking it out after, gives 12 steps, which no
    reorder or neighbourhood (depth 0) reaches; the delivery without a bag has no such step."""
    from tgc.improve import _reorderer, _Task

    domain, problem = read_pddl(*BAG)
    first = steps(ONE_AT_A_TIME)
    assert validate_plan(domain, problem, [Step(*s) for s in first])
    better = improve(ground(domain, problem), first, time.perf_counter() + 10, depth=0)
    assert better == steps(
        """
move c0 c1
pick a c1
stow a
move c1 c2
pick b c2
move c2 c3
move c3 c4
move c4 c5
drop b c5
take a
move c5 c6
drop a c6
"""
    )
    task = _Task(ground(*delivery()))
    plan = [task.ops[step] for step in SHORTEST]
    assert not _reorderer(task, plan, Clock(work=1_000)).undoing  # a pick and a drop need a cell


def test_a_kick_stows_where_something_can_be_stowed():
    """Iterated local search's kick makes one random stash too (of a tried few: here 1 of the 7
    it may draw keeps the work a plan), whatever it costs: from one parcel at a time, b carried
    while a is stowed; every kick keeps it a plan."""
    import random

    from tgc.improve import _reorderer, _Task

    domain, problem = read_pddl(*BAG)
    task = _Task(ground(domain, problem))
    first = [task.ops[step] for step in steps(ONE_AT_A_TIME)]
    reorderer = _reorderer(task, first, Clock(work=100_000))
    start = reorderer.schedule([op for op in first if op.action.name != "move"], 100)
    kicked = [reorderer.kick(start, random.Random(seed), moves=0) for seed in range(5)]
    assert all(task.is_goal(task.run(k.plan())[-1]) for k in kicked)
    stowed = [k for k in kicked if [op.action.name for op in k.work].count("stow") == 1]
    assert stowed and all(str(k.work[1].action) == "(stow a)" and k.cost == 12 for k in stowed)


def test_iterated_local_search_has_work_of_its_own():
    """A default clock's `restarts` units are iterated local search's besides the rest, granted
    as it starts (the improvement before it, where no order is searched, does not wait for them);
    a clock of no work (a budget's) has no more to grant."""
    clock = Clock(work=10, restarts=20)
    assert not clock.over(10) and clock.over(1)
    clock.restarting()
    assert not clock.over(19) and clock.over(1) and clock.restarts == 0
    budget = Clock(time.perf_counter() + 60, floor=30)
    budget.restarting()
    assert budget.work is None and not budget.over(10)
    domain, problem = delivery()
    grounded, counted = ground(domain, problem), Clock(work=40, restarts=100_000)
    assert improve(grounded, steps(FAR_FIRST), restarts=True, clock=counted) == SHORTEST
    assert counted.spent > 1_000  # the restarts ran on their own units: 40 alone give no shortest plan


def test_a_budget_walks_a_bags_tour_and_the_default_does_not(monkeypatch):
    """With a budget, where a bag carries (no transport bound's shape), the grounding thread
    walks the tour bound's cheapest order (tgc.transport.tour_plan) and the cheaper plan is
    improved; the default walks none (its wall would grow by the SAS+ task and the walk)."""
    import tgc.transport
    from tgc.planning import plan

    walked, calls = tgc.transport.tour_plan, []

    def recorded(counted, deadline):
        calls.append(walked(counted, deadline))
        return calls[-1]

    monkeypatch.setattr(tgc.transport, "tour_plan", recorded)
    domain = load_domain(str(BAG[0]))
    problem = load_problem(BAG[1], domain)
    assert plan(domain, problem, timeout=30).length == 12 and not calls
    budgeted = plan(domain, problem, timeout=30, budget=3)
    assert len(calls) == 1 and len(calls[0]) == 12 and budgeted.length == 12
    assert validate_plan(domain, problem, [Step(*step) for step in calls[0]]).cost == 12


def test_the_default_imports_no_numpy():
    """The default plan's path imports nothing of the budget's searches (numpy's import alone is
    0.1-0.3 s of a plan that takes ~1 s); a budget's does."""
    import subprocess
    import sys

    script = (
        "import sys\n"
        "from tgc.loading import load_domain, load_problem\n"
        "from tgc.planning import plan\n"
        f"domain = load_domain({str(BAG[0])!r})\n"
        f"problem = load_problem({str(BAG[1])!r}, domain)\n"
        "print(plan(domain, problem, timeout=30).length, 'numpy' in sys.modules)\n"
        "print(plan(domain, problem, timeout=30, budget=2).length, 'numpy' in sys.modules)\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["12", "False", "12", "True"], done.stdout
