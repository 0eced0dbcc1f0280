"""Incremental planning on scored objects (PLOI, Silver et al. 2021; SEEK, Taskography Sec. 6).

Goal objects and the objects of the domain's `keep` types are always kept. The threshold starts
at γ and decays geometrically (t ← γ·t) until some object not yet kept passes it; the problem
induced by the kept objects is planned with fd-lama-first in the time left and the plan
validated on the full problem; each planner call is a replanning step. With SEEK every kept
object brings its hierarchy ancestors (location, place, room: SCRUB's `follow` relations).
The hierarchical variant keeps whole rooms instead: room scores against a
threshold from 0.9 down by 0.1 a step. It stops when a plan validates or every object has been
tried.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator

from tgc import ir
from tgc.learning.graphs import goal_objects
from tgc.passes.scrub import always_needed, ancestors, restrict

GAMMA = 0.9
FLOOR = 1e-4  # below it, every object is in


def object_thresholds(scores: dict[str, float], gamma: float = GAMMA) -> Iterator[float]:
    """γ, then each γ^k at which some object first passes, then 0 (every object)."""
    threshold, passed = gamma, -1
    while threshold > FLOOR:
        now = sum(s >= threshold for s in scores.values())
        if now > passed:
            passed = now
            yield threshold
            if now == len(scores):
                return
        threshold *= gamma
    yield 0.0


def room_thresholds() -> Iterator[float]:
    """0.9, 0.8, …, 0.0."""
    for step in range(10):
        yield round(0.9 - 0.1 * step, 1)


def kept_objects(problem: ir.Problem, scores: dict[str, float], threshold: float, always: set[str]) -> set[str]:
    return always | {o.name for o in problem.objects if scores.get(o.name, 0.0) >= threshold}


def kept_rooms(problem: ir.Problem, rooms_of: dict[str, set[str]], scores, threshold, always) -> set[str]:
    """The always-kept objects, and every object inside a room that passes the threshold."""
    rooms = {r for r, s in scores.items() if s >= threshold} | {r for o in always for r in rooms_of.get(o, ())}
    return always | rooms | {o.name for o in problem.objects if rooms_of.get(o.name, set()) & rooms}


def incremental(
    domain: ir.Domain,
    problem: ir.Problem,
    choose: Callable[[float, set[str]], set[str]],
    thresholds: Iterator[float],
    seek: bool,
    solve: Callable[[ir.Problem, float | None], object],
    timeout: float | None,
):
    """Plan on the objects `choose(threshold, always)` keeps, for each threshold in turn, until
    `solve` (which validates on the full problem) succeeds. Returns (its last report, the
    replanning steps, the objects the last attempt used)."""
    always = goal_objects(problem) | always_needed(domain, problem)
    everything = {o.name for o in problem.objects}
    start, steps, report, tried = time.perf_counter(), 0, None, None
    for threshold in [*thresholds, None]:  # None: every object, whatever the schedule reached
        kept = everything if threshold is None else choose(threshold, always)
        if seek and threshold is not None:
            kept = ancestors(domain, problem, kept)
        if kept == tried:
            continue
        left = None if timeout is None else timeout - (time.perf_counter() - start)
        if left is not None and left <= 0:
            break
        tried, steps = kept, steps + 1
        report = solve(restrict(problem, kept), left)
        if report.status == "solved" or kept >= everything:
            break
    return report, steps, len(tried or ())
