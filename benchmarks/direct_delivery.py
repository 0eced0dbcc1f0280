"""How far is tgc's default plan from the best plan that carries every item once, straight from
where it starts to its goal? Per problem of plan_quality.py's splits: the default's length
(`tgc plan --scrub`) beside that optimum, found by an exact search here.

Why: the best direct plan is an upper bound on the optimum (every such plan is a plan) and the
optimum itself wherever putting an item down on the way never pays: a default plan as long as
it is close to optimal. It settled, before `tgc plan --bound` found rearrangement's optima (the
transport search, tgc.transport), that the plans were close and the bounds far; beside those
optima it says whether putting down ever pays (on the official rearrangement(10) problems 0-7,
never).

How: on the SCRUBbed problem (the domain's `scrub: optimal:` mode, which keeps the optimum), tgc's
SAS+ task is cut into its moving part (tgc.transport's: the variables only the moves change,
where the moves read and change nothing else: the agent's position) and its work (every other
operator). A work step from any position costs the cheapest route (tgc.transport.Roads: Dijkstra
over the moves) to a position where it applies, plus its own cost, so the search runs over
positions where work happens and the other variables only. It is restricted to direct plans: a
goal variable leaves its start value once and then takes only its goal value, which it keeps.
A* with an admissible count of the goal variables' changes left finds the cheapest direct plan,
or reports that its states ran out.

Usage: python benchmarks/direct_delivery.py [--split tuned|untuned|both] [--count N] [--seed S]
[--states N] [SUITE ...] (by default rearrangement(10) medium). Out of its reach: lifted
rearrangement, whose goals name classes, not items (a direct plan may still move any item), and
courier, whose bag's slots multiply the states past millions.
"""

from __future__ import annotations

import argparse
import heapq
import itertools
import statistics
import time

from plan_quality import problem_sets, split_arguments, tgc_arm

from tgc.bounds import counted_task
from tgc.loading import load_problem
from tgc.passes.scrub import optimal_mode, scrub
from tgc.transport import Roads, moving_part

SUITES = ("taskographyv2medium10",)


def direct_optimum(task, costs: list[int], states: int) -> tuple[int | None, int]:
    """The cheapest direct plan's cost (None: no moving part, no direct plan, or more than
    `states` expanded) and the states expanded."""
    operators = task.operators
    position = moving_part(operators)
    if position is None or any(condition for op in operators for condition, _, _ in op.effects):
        return None, 0
    roads = Roads(task, costs, position)
    order, start_at, route = roads.order, roads.start, roads.route
    moving = set(roads.moves)
    work = [i for i in range(len(operators)) if i not in moving]
    sites = {i: roads.sites(i) for i in work}

    rest = [var for var in range(len(task.state)) if var not in position]
    slot = {var: k for k, var in enumerate(rest)}
    goal = {slot[var]: value for var, value in task.goal if var in slot}
    goal_at = {var: value for var, value in task.goal if var in position}
    start = tuple(task.state[var] for var in rest)
    pre = {i: [(slot[v], x) for v, x in operators[i].pre.items() if v in slot] for i in work}
    post = {i: [(slot[v], x) for _, v, x in operators[i].effects] for i in work}
    # goal variables one step takes from their start value to their goal value
    direct = {
        k for i in work for k, x in post[i] if k in goal and x == goal[k] and dict(pre[i]).get(k, start[k]) == start[k]
    }
    widest = max((sum(k in goal for k, _ in post[i]) for i in work), default=1) or 1
    cheapest = min((costs[i] for i in work), default=0)

    def estimate(values: tuple) -> int:
        """Changes the goal variables still need (two where one must first leave its start),
        each step making at most `widest` of them, each costing at least `cheapest`."""
        changes = sum(
            0 if values[k] == value else 2 if values[k] == start[k] and k not in direct else 1
            for k, value in goal.items()
        )
        return -(-changes // widest) * cheapest

    def allowed(i: int, values: tuple) -> bool:
        for k, value in post[i]:
            if k in goal and (values[k] == goal[k] or (value != goal[k] and values[k] != start[k])):
                return False
        return True

    best = {(start_at, start): 0}
    tie = itertools.count()
    heap = [(estimate(start), next(tie), 0, start_at, start)]
    expanded = 0
    while heap:
        _, _, g, at, values = heapq.heappop(heap)
        if values is None:  # at the end of the last route, where the goal asks a position
            return g, expanded
        if g > best[(at, values)]:
            continue
        if all(values[k] == value for k, value in goal.items()):
            if not goal_at:
                return g, expanded
            for end, d in route(at).items():
                if all(end[order.index(var)] == value for var, value in goal_at.items()):
                    heapq.heappush(heap, (g + d, next(tie), g + d, end, None))
            continue
        expanded += 1
        if expanded > states:
            return None, expanded
        for i in work:
            if any(values[k] != x for k, x in pre[i]) or not allowed(i, values):
                continue
            reached = list(values)
            for k, x in post[i]:
                reached[k] = x
            reached = tuple(reached)
            distance = route(at)
            for site in sites[i]:
                if site in distance:
                    cost = g + distance[site] + costs[i]
                    if cost < best.get((site, reached), cost + 1):
                        best[(site, reached)] = cost
                        heapq.heappush(heap, (cost + estimate(reached), next(tie), cost, site, reached))
    return None, expanded


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    split_arguments(parser, SUITES, 8)
    parser.add_argument("--states", type=int, default=3_000_000, help="states each search may expand")
    parser.add_argument("--limit", type=float, default=30.0, help="seconds for tgc's plan")
    args = parser.parse_args()
    default = tgc_arm(["--timeout", str(args.limit)])
    for title, domain_file, domain, problems, work in problem_sets(args):
        mode = optimal_mode(domain)
        rows = []
        for problem, _ in problems:
            _, status, length = default(domain_file, problem, work, args.limit, 0)
            full = load_problem(problem, domain)
            counted = counted_task(domain, scrub(domain, full, mode) if mode else full)
            began = time.perf_counter()
            best, expanded = direct_optimum(*counted, args.states) if counted else (None, 0)
            rows.append((problem.stem, length if status == "solved" else None, best))
            print(
                f"  {title}, {problem.stem}: default {length}, best direct plan {best} "
                f"({expanded} states, {time.perf_counter() - began:.1f} s)",
                flush=True,
            )
        report(title, rows)


def report(title: str, rows: list) -> None:
    both = [(plan, best) for _, plan, best in rows if plan is not None and best is not None]
    gaps = [(plan - best) / best for plan, best in both]
    print(
        f"{title}: {len(rows)} problems, {len(both)} with both; default shorter on "
        f"{sum(p < b for p, b in both)}, as long on {sum(p == b for p, b in both)}, longer on "
        f"{sum(p > b for p, b in both)}; mean (default - best direct) / best direct "
        f"{100 * statistics.mean(gaps) if gaps else float('nan'):.2f} %, largest "
        f"{100 * max(gaps) if gaps else float('nan'):.2f} %"
    )


if __name__ == "__main__":
    main()
