"""A relational policy's view of a problem: each state as a graph (the problem's graph with the
state's facts in place of the initial ones), its applicable ground actions as options (schema,
argument nodes), the choices a teacher's plan makes, and greedy execution: the best-scored
action whose successor was visited least, until the goal or the step bound. `python -m
tgc.learning.policy DOMAIN PROBLEM MODEL` is the relational-policy planner's child process."""

from __future__ import annotations

import dataclasses
import sys
from collections import Counter
from dataclasses import dataclass

from tgc import ir
from tgc.learning.graphs import Graph, Vocabulary, problem_graph
from tgc.passes.ground import GroundAction, GroundProblem, successor

STEP_SLACK, MIN_STEPS = 4, 100  # the step bound: 4× the goal's h_add estimate, at least 100
FAILED_EXIT = 1  # the child's exit where the policy reached no goal (it proves nothing)


@dataclass
class Choice:
    """A state of a teacher's plan: the state's graph, the applicable actions as (schema,
    argument node indexes), and which of them the teacher took."""

    graph: Graph
    options: list[tuple[int, list[int]]]
    taken: int


class StateView:
    def __init__(self, domain: ir.Domain, problem: ir.Problem, grounded: GroundProblem, vocabulary: Vocabulary):
        self.domain, self.problem, self.grounded, self.vocabulary = domain, problem, grounded, vocabulary
        fluents = set(grounded.fluents)
        self.static = tuple(a for a in problem.init if (a.predicate, *(t.name for t in a.args)) not in fluents)
        self.atoms = [ir.Atom(f[0], tuple(ir.Constant(x) for x in f[1:])) for f in grounded.fluents]
        self.node = {name: i for i, name in enumerate(sorted(o.name for o in problem.objects))}
        self.schema = {name: i for i, name in enumerate(vocabulary.actions)}

    def graph(self, state: frozenset[int]) -> Graph:
        init = self.static + tuple(self.atoms[f] for f in sorted(state))
        return problem_graph(self.domain, dataclasses.replace(self.problem, init=init), self.vocabulary)

    def option(self, action: GroundAction) -> tuple[int, list[int]]:
        """The action as the policy reads it: its schema and its arguments' nodes (-1: a
        constant of the domain, which has none)."""
        return self.schema[action.name], [self.node.get(a, -1) for a in action.args]

    def options(self, state: frozenset[int]) -> list[tuple[GroundAction, frozenset[int]]]:
        return [(a, after) for a in self.grounded.actions if (after := successor(a, state)) is not None]

    def reached(self, state: frozenset[int]) -> bool:
        return state.issuperset(self.grounded.goal) and not state.intersection(self.grounded.goal_false)


def choices(view: StateView, steps: list[tuple[str, tuple[str, ...]]]) -> list[Choice]:
    """The teacher's choice in each state of its plan; a step
    that changes nothing (no ground action) is passed over, and the choices end where a step
    does not apply."""
    state, found = frozenset(view.grounded.init), []
    for name, args in steps:
        options = view.options(state)
        taken = next((i for i, (a, _) in enumerate(options) if a.name == name and a.args == args), None)
        if taken is None:
            if any(a.name == name and a.args == args for a in view.grounded.actions):
                break  # not applicable here: not a plan of this ground task
            continue
        found.append(Choice(view.graph(state), [view.option(a) for a, _ in options], taken))
        state = options[taken][1]
    return found


def run(view: StateView, score) -> tuple[list[str] | None, str]:
    """Greedy execution: `score(graph, options)` gives the options' logits, and the best-scored
    action whose successor was visited least is taken (a state already visited only where every
    successor was), until the goal or the step bound; the plan is the walk with its cycles cut
    out. The plan, or None and why."""
    from tgc.backends.planners.regression import h_add

    if not view.grounded.goal_reachable:
        return None, "the goal is not even relaxed-reachable"
    estimate = h_add(view.grounded)
    bound = max(MIN_STEPS, STEP_SLACK * int(sum(estimate[f] for f in view.grounded.goal)))
    state = frozenset(view.grounded.init)
    visits, walk = Counter([state]), [(state, None)]
    while not view.reached(state):
        if len(walk) > bound:
            return None, f"the policy reached no goal state within its bound of {bound} steps"
        options = view.options(state)
        if not options:
            return None, f"no action applies after {len(walk) - 1} steps"
        logits = score(view.graph(state), [view.option(a) for a, _ in options])
        action, state = options[max(range(len(options)), key=lambda i: (-visits[options[i][1]], logits[i]))]
        visits[state] += 1
        walk.append((state, action))
    return [f"({' '.join((a.name, *a.args))})" for a in _without_cycles(walk)], ""


def _without_cycles(walk: list) -> list[GroundAction]:
    """The actions of a walk of (state, action that led there), each return to a state cutting
    out what happened since it was there."""
    states, actions, position = [], [], {}
    for state, action in walk:
        if state in position:
            cut = position[state]
            for later in states[cut + 1 :]:
                del position[later]
            del states[cut + 1 :], actions[cut:]
            continue
        position[state] = len(states)
        states.append(state)
        if action is not None:
            actions.append(action)
    return actions


def search(grounded, domain, problem, model_path: str):
    """The child's search (tgc.backends.planners.policy): the model's policy, run greedily."""
    from tgc.learning.model import Model

    model = Model.load(model_path)
    plan, why = run(StateView(domain, problem, grounded, model.vocabulary), model.action_scores)
    return plan, FAILED_EXIT, why


if __name__ == "__main__":
    from tgc.backends.planners.child import search_main

    sys.exit(search_main(search, with_ir=True))
