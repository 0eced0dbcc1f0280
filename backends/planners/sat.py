"""tgc's SAT planner: ground, encode for horizons T = T0, T0+1, … (Kautz & Selman's linear
schedule, Rintanen's algorithm S) and solve each CNF with python-sat's CaDiCaL, until one is
satisfiable; decode the model into a plan.

T0 is the h_max layer of the goal (a lower bound on the plan length), so the sequential
encoding still returns an optimal plan. The solving runs in a child process (`python -m
tgc.backends.planners.sat DOMAIN PROBLEM`) under tgc's hard limits like every other planner.
"""

from __future__ import annotations

import importlib.util
import sys

from tgc.backends.planners.child import UNSOLVABLE_EXIT, ChildPlanner, search_main

SOLVER = "cadical153"


class SatPlanner(ChildPlanner):
    engine = f"tgc's SAT encodings + python-sat ({SOLVER})"
    module = "tgc.backends.planners.sat"

    def __init__(self, name: str, encoding: str, optimal: bool):
        self.name, self.encoding, self.optimal = name, encoding, optimal
        self.arguments = (encoding,)

    def unavailable(self) -> str | None:
        return None if importlib.util.find_spec("pysat") else "python-sat is not installed (pip install python-sat)"


def goal_layer(problem) -> int | None:
    """The first layer of the relaxed planning graph where the goal holds (h_max), or None."""
    reached, layer = set(problem.init), 0
    goal = set(problem.goal)
    while not goal <= reached:
        new = {
            f
            for a in problem.actions
            if set(a.pre) <= reached
            for effect in (a, *a.conditional)
            if set(getattr(effect, "when", ())) <= reached
            for f in effect.add
        } - reached
        if not new:
            return None
        reached |= new
        layer += 1
    return layer


def solve_horizons(ground_problem, encoding: str, log=print) -> list[str] | None:
    """The plan of the first satisfiable horizon from the h_max bound up; None when the goal is
    not even relaxed-reachable."""
    from pysat.solvers import Solver

    from tgc.backends.sat import decode, encode

    start = goal_layer(ground_problem) if ground_problem.goal_reachable else None
    if start is None:
        return None
    horizon = start
    while True:
        enc = encode(ground_problem, horizon, encoding, mutexes=True)
        with Solver(name=SOLVER, bootstrap_with=enc.clauses) as solver:
            satisfiable = solver.solve()
            log(
                f"horizon {horizon}: {len(enc.names)} variables, {len(enc.clauses)} clauses, "
                f"{'satisfiable' if satisfiable else 'unsatisfiable'}",
                flush=True,
            )
            if satisfiable:
                names = {str(v): n for v, n in enumerate(enc.names, 1)}
                return decode(names, solver.get_model())
        horizon += 1


def _search(grounded, encoding: str):
    plan = solve_horizons(grounded, encoding)
    return plan, UNSOLVABLE_EXIT, "the goal is not relaxed-reachable: unsolvable"


if __name__ == "__main__":
    sys.exit(search_main(_search))
