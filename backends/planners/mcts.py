"""tgc's MCTS planner: UCT (Kocsis & Szepesvári 2006) over tgc's ground actions, as the paper's
MCTS row. Each iteration descends the tree by UCB1 (untried actions first), then plays random
actions to a depth bound; the reward is 1 where the goal is reached and, short of it, half the share
of goal facts that hold at the end (without that shaping, random play on ~200-step Taskography plans
never sees a reward). The first playout that reaches the goal is the plan, with the circles of its
random walk cut out. Runs in a child process
(`python -m tgc.backends.planners.mcts DOMAIN PROBLEM`) under tgc's hard limits; it never proves
a problem unsolvable, so a failure is a timeout.
"""

from __future__ import annotations

import math
import random
import sys

from tgc.backends.planners.child import UNSOLVABLE_EXIT, ChildPlanner, search_main
from tgc.passes.ground import successor

EXPLORATION = math.sqrt(2)
DEPTH_SLACK = 3  # the depth bound: this many times the h_add estimate of the goal, and at least 50


class Mcts(ChildPlanner):
    engine = "tgc's UCT: random playouts to a depth bound, goal-share reward"
    module = "tgc.backends.planners.mcts"

    def __init__(self, name: str):
        self.name, self.optimal, self.arguments = name, False, ()


def search(problem, seed: int = 0) -> list[str] | None:
    """A plan from the first playout that reaches the goal (runs until killed where none does)."""
    from tgc.backends.planners.regression import h_add

    goal, goal_false = set(problem.goal), set(problem.goal_false)
    if not problem.goal_reachable:
        return None
    estimate = sum(h_add(problem)[f] for f in goal)
    depth_bound = max(50, int(DEPTH_SLACK * estimate))
    rng = random.Random(seed)
    visits: dict[frozenset[int], int] = {}
    stats: dict[tuple[frozenset[int], int], list[float]] = {}  # (state, action) → [visits, total reward]
    applicable: dict[frozenset[int], list[tuple[int, frozenset[int]]]] = {}

    def moves(state):
        if state not in applicable:
            applicable[state] = [
                (i, after) for i, a in enumerate(problem.actions) if (after := successor(a, state)) is not None
            ]
        return applicable[state]

    def reached(state) -> bool:
        return goal <= state and not goal_false & state

    def reward(state) -> float:
        return 1.0 if reached(state) else 0.5 * len(goal & state) / max(1, len(goal))

    root = frozenset(problem.init)
    if reached(root):
        return []
    while True:
        state, path, trail = root, [], []
        while len(path) < depth_bound and not reached(state):  # selection and expansion
            options = moves(state)
            if not options:
                break
            untried = [(i, s) for i, s in options if (state, i) not in stats]
            if untried:
                i, after = rng.choice(untried)
                stats[(state, i)] = [0, 0.0]
                trail.append((state, i))
                path.append(i)
                state = after
                break
            n = visits.get(state, 1)
            i, after = max(
                options,
                key=lambda m: (
                    stats[(state, m[0])][1] / stats[(state, m[0])][0]
                    + EXPLORATION * math.sqrt(math.log(n) / stats[(state, m[0])][0])
                ),
            )
            trail.append((state, i))
            path.append(i)
            state = after
        while len(path) < depth_bound and not reached(state):  # random playout
            options = moves(state)
            if not options:
                break
            i, state = rng.choice(options)
            path.append(i)
        if reached(state):
            return [str(problem.actions[i]) for i in without_loops(problem, root, path)]
        value = reward(state)
        for node, i in trail:  # back-up
            visits[node] = visits.get(node, 0) + 1
            entry = stats[(node, i)]
            entry[0] += 1
            entry[1] += value


def without_loops(problem, root: frozenset[int], path: list[int]) -> list[int]:
    """`path` with every stretch that returns to a state it visited before cut out: random play
    walks in circles, and a plan needs none of them."""
    kept, states, at = [], [root], {root: 0}
    state = root
    for i in path:
        state = successor(problem.actions[i], state)
        if state in at:  # back where the plan already was: forget the circle
            for dropped in states[at[state] + 1 :]:
                del at[dropped]
            del kept[at[state] :]
            del states[at[state] + 1 :]
        else:
            kept.append(i)
            states.append(state)
            at[state] = len(kept)
    return kept


if __name__ == "__main__":
    sys.exit(search_main(lambda grounded: (search(grounded), UNSOLVABLE_EXIT, "the goal is not relaxed-reachable")))
