"""Fast Downward's SAS+ input (translator format, version 3) from tgc's ground problem.

Fast Downward's own translator is a second Python process that parses the PDDL tgc has just
written and grounds it again; on a scrubbed problem that is most of a run. tgc grounds in the
process that already holds the IR and hands the search this text instead.

Variables: each chosen mutex group (largest first, as Fast Downward's translator chooses them)
becomes one finite-domain variable whose values are its atoms, plus `<none of those>` unless
exactly one of them always holds; every other fluent is a binary variable. Fluents that appear
negated in a condition stay binary (a finite-domain variable cannot say "not this value" in one
condition). Conditional effects change finite-domain variables as Fast Downward's translator
has them do (see sas_operator): citycar's cars, on a road or at a junction, are one variable.
Mutex groups that span variables are written as mutex facts too.

Operators: those whose preconditions h² shows no reachable state holds are left out. Relaxed
reachability keeps, say, picking an item up from every receptacle at every location it might be
at; h² sees that an item in a receptacle is where that receptacle is (on a scrubbed
rearrangement(10) problem 362 of 1,922 operators remain, and the search takes a third as long).
Of operators with the same preconditions and effects only the first by name is kept: courier's
bags fill their slots in any order, 5,040 `stowinbagthreeslot` operators for 840 distinct ones.
"""

from __future__ import annotations

import dataclasses
import heapq
from collections import defaultdict
from dataclasses import dataclass, field

from tgc.errors import TgcError
from tgc.passes.ground import GroundProblem, mutex_groups

NONE_OF_THOSE = "<none of those>"
H2_MAX_FACTS = 10_000  # full Taskography problems: tiny ~3,900 facts (3.7 s), medium ~6,800 (13 s)


class Variables:
    """Fluents as (variable, value) facts; binary variables have the fluent's negation as value 1,
    and every variable's last value is the one it has where none of its fluents holds initially."""

    def __init__(self, problem: GroundProblem, more_groups: list[list[int]] = ()):
        binary_only = set(problem.goal_false)
        for a in problem.actions:
            binary_only.update(a.pre_false)
            for c in a.conditional:
                binary_only.update(c.when_false)
        self.binary_only = binary_only
        self.groups = mutex_groups(problem) + list(more_groups)
        self.values: list[list[str]] = []
        self.fact: dict[int, tuple[int, int]] = {}
        self.binary: set[int] = set()
        candidates = [set(g) - binary_only for g in self.groups]
        while candidates and len(chosen := max(candidates, key=len)) > 1:
            candidates = [c - chosen for c in candidates if c is not chosen]
            fluents = sorted(chosen)
            self._add(problem, fluents, [] if _exactly_one(problem, chosen) else [NONE_OF_THOSE])
        for f in range(len(problem.fluents)):
            if f not in self.fact:
                self.binary.add(len(self.values))
                self._add(problem, [f], [f"NegatedAtom {_atom(problem.fluents[f])}"])

    def _add(self, problem: GroundProblem, fluents: list[int], more: list[str]) -> None:
        for value, f in enumerate(fluents):
            self.fact[f] = (len(self.values), value)
        self.values.append([f"Atom {_atom(problem.fluents[f])}" for f in fluents] + more)

    def reorder(self, order) -> dict[int, int]:
        """Renumber the variables so that old variable order[i] becomes variable i; the map
        old → new."""
        new = {old: i for i, old in enumerate(order)}
        self.values = [self.values[old] for old in order]
        self.fact = {f: (new[var], value) for f, (var, value) in self.fact.items()}
        self.binary = {new[var] for var in self.binary}
        return new

    def initial_state(self, problem: GroundProblem) -> list[int]:
        """Each variable's value in the problem's initial state."""
        state = [len(names) - 1 for names in self.values]
        for f in problem.init:
            var, value = self.fact[f]
            state[var] = value
        return state

    def negated(self, f: int) -> tuple[int, int]:
        """The fact that says fluent f is false (binary variables only)."""
        return self.fact[f][0], 1

    def cleared(self, var: int) -> int:
        """The value a variable takes when its fluent is deleted."""
        if var in self.binary or self.values[var][-1] == NONE_OF_THOSE:
            return len(self.values[var]) - 1
        raise _Conflict(f"an action deletes one of the always-one-true facts of {self.values[var][0]}")


class _Conflict(Exception):
    """An action this writer cannot state as one SAS+ operator."""


def _exactly_one(problem: GroundProblem, group: set[int]) -> bool:
    """One of `group` holds initially and every effect that deletes one adds one, or its
    action adds one unconditionally."""

    def refills(added, deleted) -> bool:
        return group.isdisjoint(deleted) or not group.isdisjoint(added)

    return len(group & problem.init) == 1 and all(
        refills(a.add, a.delete) and all(refills((*c.add, *a.add), c.delete) for c in a.conditional)
        for a in problem.actions
    )


def _atom(atom: tuple[str, ...]) -> str:
    return f"{atom[0]}({', '.join(atom[1:])})"


@dataclass
class Operator:
    """One SAS+ operator: its precondition (variable → value) and its effects (condition,
    variable, new value); an effect's variable keeps its precondition's value as `pre`."""

    name: str
    pre: dict[int, int]
    effects: list[tuple[list[tuple[int, int]], int, int]]
    cost: int = 1

    def behaviour(self) -> tuple:
        """What the operator does: operators alike in it (a bag's slots filled in another
        order, say) are interchangeable in any plan, and the task keeps the cheapest, the
        first by name among equals."""
        return frozenset(self.pre.items()), frozenset((tuple(c), var, value) for c, var, value in self.effects)

    def lines(self) -> list[str]:
        affected = {var for _, var, _ in self.effects}
        prevail = sorted((var, value) for var, value in self.pre.items() if var not in affected)
        lines = ["begin_operator", self.name, str(len(prevail)), *(f"{var} {value}" for var, value in prevail)]
        lines.append(str(len(self.effects)))
        for condition, var, value in self.effects:
            facts = " ".join(f"{v} {x}" for v, x in condition)
            fields = (str(len(condition)), facts, str(var), str(self.pre.get(var, -1)), str(value))
            lines.append(" ".join(filter(None, fields)))
        return lines + [str(self.cost), "end_operator"]


def sas_operator(variables: Variables, action) -> Operator | None:
    """The action as an operator (None: its precondition is contradictory, or it changes nothing).

    PDDL's semantics in SAS+ effects, each of which sets one variable where its condition holds
    before: an effect's condition is written without what the precondition says, and an effect
    that cannot fire, or changes nothing, is left out. An add sets its variable to the atom. A
    delete clears its variable where the atom holds (a condition on its variable, unless the
    precondition says it) and no add of the action on that variable fires (an add wins over a
    delete, as in PDDL): where an add's condition may not hold, one effect per way it fails."""
    pre: dict[int, int] = {}
    for var, value in [variables.fact[f] for f in action.pre] + [variables.negated(f) for f in action.pre_false]:
        if pre.setdefault(var, value) != value:
            return None
    fact = variables.fact
    adds = [(_ALWAYS, *fact[f]) for f in action.add]  # (condition, variable, value)
    deletes = [(_ALWAYS, *fact[f]) for f in action.delete]  # (condition, variable, the value deleted)
    for c in action.conditional:  # the grounder leaves an effect's adds out of its deletes (PDDL: the add wins)
        condition = _beyond(pre, [fact[f] for f in c.when] + [variables.negated(f) for f in c.when_false])
        if condition is not None:
            adds += [(condition, *fact[f]) for f in c.add]
            deletes += [(condition, *fact[f]) for f in c.delete]
    effects = {(_items(c), var): value for c, var, value in adds if value != pre.get(var) and value != c.get(var)}
    adding = defaultdict(list)  # variable → the conditions of adds on it
    for c, var, _ in adds:
        adding[var].append(c)
    for condition, var, value in deletes:
        if pre.get(var, value) != value or condition.get(var, value) != value:
            continue  # another value holds: the atom is false already
        if var not in variables.binary and var not in pre:
            condition = {**condition, var: value}
        cases = _none_fires(variables, condition, adding.get(var, ()))
        if cases is None:
            raise _Conflict(f"{action} deletes an atom where more than {MAX_CASES} cases of its adds fail")
        for case in cases:
            effects[(_items(case), var)] = variables.cleared(var)
    ordered = [(list(c), var, value) for (c, var), value in sorted(effects.items(), key=lambda e: (e[0][0] != (), e))]
    return Operator(" ".join((action.name, *action.args)), pre, ordered, action.cost) if ordered else None


_ALWAYS: dict[int, int] = {}  # the condition of an unconditional effect (never changed)


def _items(condition: dict[int, int]) -> tuple[tuple[int, int], ...]:
    return tuple(sorted(condition.items())) if condition else ()


MAX_CASES = 64  # effects one delete may become (one per way the adds it yields to fail)


def _beyond(pre: dict[int, int], facts) -> dict[int, int] | None:
    """The facts the precondition does not say (None: they contradict it or each other)."""
    condition: dict[int, int] = {}
    for var, value in facts:
        if pre.get(var, value) != value or condition.setdefault(var, value) != value:
            return None
    return {var: value for var, value in condition.items() if var not in pre}


def _none_fires(variables: Variables, condition: dict[int, int], conditions: list[dict[int, int]]):
    """`condition` extended in each way that none of `conditions` holds (one fact of each made
    false: another value of its variable), where it does not make that condition false
    already; None where there are more than MAX_CASES ways."""
    cases = [condition]
    for other in conditions:
        extended = []
        for case in cases:
            if any(case.get(var, value) != value for var, value in other.items()):
                extended.append(case)  # false in this case already
                continue
            extended += [
                {**case, var: x}
                for var, value in other.items()
                if var not in case
                for x in range(len(variables.values[var]))
                if x != value
            ]
        if len(extended) > MAX_CASES:
            return None
        cases = extended
    return cases


def causal_graph_order(count: int, operators: list[Operator], goal) -> list[int]:
    """Variables 0..count-1 in Fast Downward's translator's order, which its searches are tuned
    to (on one task, numbered by fluent, lama-first did not finish in 65 s what it solved in 54
    expansions in this order): the causal graph's strongly connected components in topological
    order (a variable's effects' sources first), each ordered by taking next the variable with
    the least weight of arcs from those not yet taken; variables the goal does not depend on
    last. An arc source → target weighs the operators where source is a condition of an effect
    on target."""
    weight: list[dict[int, int]] = [defaultdict(int) for _ in range(count)]
    for op in operators:
        sources = list(op.pre)
        for condition, target, _ in op.effects:
            for source in (*sources, *(var for var, _ in condition)):
                if source != target:
                    weight[source][target] += 1
    relevant = _backward_reachable({var for var, _ in goal}, weight, count)
    order = []
    for component in _components(count, weight):
        inside = set(component)
        order += _least_incoming_first(
            component, {v: {t: w for t, w in weight[v].items() if t in inside} for v in inside}
        )
    return [v for v in order if v in relevant] + [v for v in order if v not in relevant]


def _backward_reachable(targets: set[int], weight: list[dict[int, int]], count: int) -> set[int]:
    predecessors: list[list[int]] = [[] for _ in range(count)]
    for source in range(count):
        for target in weight[source]:
            predecessors[target].append(source)
    reached, stack = set(targets), list(targets)
    while stack:
        for source in predecessors[stack.pop()]:
            if source not in reached:
                reached.add(source)
                stack.append(source)
    return reached


def _components(count: int, weight: list[dict[int, int]]) -> list[list[int]]:
    """The strongly connected components, sources first (Tarjan's algorithm, iteratively: a
    task's causal graph may be deep), each in increasing variable order."""
    index: list[int | None] = [None] * count
    low = [0] * count
    on_stack = [False] * count
    stack: list[int] = []
    found: list[list[int]] = []
    counter = 0
    successors = [sorted(weight[v]) for v in range(count)]
    for root in range(count):
        if index[root] is not None:
            continue
        work = [(root, 0)]
        while work:
            v, child = work.pop()
            if child == 0:
                index[v] = low[v] = counter
                counter += 1
                stack.append(v)
                on_stack[v] = True
            if child < len(successors[v]):
                work.append((v, child + 1))
                w = successors[v][child]
                if index[w] is None:
                    work.append((w, 0))
                elif on_stack[w]:
                    low[v] = min(low[v], index[w])
                continue
            if low[v] == index[v]:
                component = []
                while True:
                    w = stack.pop()
                    on_stack[w] = False
                    component.append(w)
                    if w == v:
                        break
                found.append(sorted(component))
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[v])
    return found[::-1]  # Tarjan finds sinks first


def _least_incoming_first(nodes: list[int], arcs: dict[int, dict[int, int]]) -> list[int]:
    """`nodes` ordered by taking next the one with the least weight of arcs from the nodes not
    yet taken (the first in `nodes` among equals): an approximately maximal acyclic subgraph
    of the component, as Fast Downward's translator takes it."""
    incoming = dict.fromkeys(nodes, 0)
    for targets in arcs.values():
        for target, w in targets.items():
            incoming[target] += w
    heap = [(incoming[v], i, v) for i, v in enumerate(nodes)]  # among equals, first queued first
    heapq.heapify(heap)
    queued = len(heap)
    taken: set[int] = set()
    order = []
    while heap:
        w, _, v = heapq.heappop(heap)
        if v in taken or w != incoming[v]:
            continue
        taken.add(v)
        order.append(v)
        for target, arc in arcs[v].items():
            if target not in taken:
                incoming[target] -= arc
                heapq.heappush(heap, (incoming[target], queued, target))
                queued += 1
    return order


def bits(numbers) -> int:
    """The bit set of `numbers` (which may repeat: a sum would carry into another bit)."""
    mask = 0
    for n in numbers:
        mask |= 1 << n
    return mask


def h2_reachable(state: list[int], operators: list[Operator], goal) -> "PairReachability | None":
    """Which pairs of facts some reachable state may hold together, by forward h² (Haslum and
    Geffner's fixpoint over fact pairs, as in Fast Downward's h² preprocessor): a test
    `pairwise(facts)`, False only where no reachable state holds all `facts`, for facts of some
    precondition, effect condition or of the goal. Those are the only facts tracked: a pair of
    them is derived from pairs of them alone, so the others need not be numbered. None where
    more than H2_MAX_FACTS facts are tracked (the pairs grow with their square).

    with_[f] is the bit set of the facts reached together with f (f itself once f is reached).
    The effects of one condition (none, for the unconditional ones) are a rule of their own: its
    facts are reached where the precondition and the condition hold together, and pair with
    what holds there but on the variables they and the unconditional effects set, and with every
    fact the operator may set (other conditions may hold too)."""
    number: dict[tuple[int, int], int] = {}
    for facts in [goal, *(op.pre.items() for op in operators)]:
        for fact in facts:
            number.setdefault(fact, len(number))
    for op in operators:
        for condition, _, _ in op.effects:
            for fact in condition:
                number.setdefault(fact, len(number))
    if len(number) > H2_MAX_FACTS:
        return None
    var_mask: dict[int, int] = defaultdict(int)
    for (var, _), f in number.items():
        var_mask[var] |= 1 << f
    other_values = {var: ~mask for var, mask in var_mask.items()}  # shared: each big int costs memory
    reached = sum(1 << number[fact] for fact in enumerate(state) if fact in number)
    with_ = [0] * len(number)
    for fact in enumerate(state):
        if fact in number:
            with_[number[fact]] = reached
    compiled = {}  # rules alike on the tracked facts count once
    for op in operators:
        by_condition: dict[tuple, list[tuple[int, int]]] = defaultdict(list)
        unconditional = 0
        for condition, var, value in op.effects:
            by_condition[tuple(condition)].append((var, value))
            if not condition:
                unconditional |= var_mask[var]
        pairs_with = bits(number[fact] for facts in by_condition.values() for fact in facts if fact in number)
        for condition, facts in by_condition.items():
            pre = [number[fact] for fact in (*op.pre.items(), *condition)]
            added = [(number[fact], fact[0]) for fact in facts if fact in number]
            own = bits(f for f, _ in added)  # an effect may be written twice
            changed = unconditional
            for var, _ in facts if condition else ():
                changed |= var_mask[var]
            unchanged = ~changed  # the key shares its ints: on a full problem, extra ones slow h² 2.5×
            adds = [(f, other_values[var]) for f, var in added]
            pre_mask = bits(pre)
            compiled[(pre_mask, own, unchanged, pairs_with)] = (pre, pre_mask, adds, pairs_with, unchanged, own)
    compiled = _relaxed_order(list(compiled.values()), reached)
    grown_before = (1 << len(number)) - 1  # facts whose partners grew since an operator's last evaluation
    while grown_before:
        grown = 0
        for pre, pre_mask, adds, pairs_with, unchanged, own in compiled:
            if pre_mask & ~reached or pre and not pre_mask & (grown_before | grown):
                continue
            together = reached
            for f in pre:
                together &= with_[f]
            if pre_mask & ~together:  # two of its preconditions are never reached together
                continue
            together = (together & unchanged) | pairs_with
            for f, others in adds:
                new = ((together & others) | (1 << f)) & ~with_[f]
                if not new:
                    continue
                with_[f] |= new
                grown |= new | (1 << f)
                bit = 1 << f
                while new:
                    low = new & -new
                    with_[low.bit_length() - 1] |= bit
                    new ^= low
            reached |= own
        compiled.reverse()  # facts travel both ways along the order in two rounds
        grown_before = grown

    return PairReachability(number, with_)


class PairReachability:
    """h²'s verdict: `self(facts)` is False only where no reachable state holds all `facts`
    (facts of some precondition or of the goal, the `tracked` ones); `partners(fact)` is the bit
    set, by `number`, of the tracked facts some reachable state holds together with `fact`."""

    def __init__(self, number: dict[tuple[int, int], int], together: list[int]):
        self.number, self.together = number, together
        self.tracked = number.keys()

    def __call__(self, facts) -> bool:
        mask = bits(self.number[fact] for fact in facts)
        return all(self.together[self.number[fact]] & mask == mask for fact in facts)

    def partners(self, fact: tuple[int, int]) -> int:
        return self.together[self.number[fact]]


def _relaxed_order(compiled: list[tuple], reached: int) -> list[tuple]:
    """The operators with tracked effects that the delete relaxation reaches, layer by layer
    (so one round of h² carries facts as far as relaxed reachability does)."""
    waiting = [len(pre) for pre, *_ in compiled]
    users = defaultdict(list)
    for i, (pre, *_) in enumerate(compiled):
        for f in pre:
            users[f].append(i)
    order = [i for i, n in enumerate(waiting) if n == 0]
    new, done = [f for f in range(reached.bit_length()) if reached >> f & 1], 0
    while new or done < len(order):
        for f in new:
            for i in users[f]:
                waiting[i] -= 1
                if not waiting[i]:
                    order.append(i)
        new, start, done = [], done, len(order)
        for i in order[start:done]:
            for f, _ in compiled[i][2]:
                if not reached >> f & 1:
                    reached |= 1 << f
                    new.append(f)
    return [compiled[i] for i in order if compiled[i][2]]


def _task(
    values: list[list[str]], groups: list, state: list[int], goal: list, operators: list[list[str]], metric=False
) -> str:
    lines = ["begin_version", "3", "end_version", "begin_metric", str(int(metric)), "end_metric", str(len(values))]
    for var, names in enumerate(values):
        lines += ["begin_variable", f"var{var}", "-1", str(len(names)), *names, "end_variable"]
    lines.append(str(len(groups)))
    for group in groups:
        lines += ["begin_mutex_group", str(len(group)), *(f"{v} {x}" for v, x in group), "end_mutex_group"]
    lines += ["begin_state", *map(str, state), "end_state"]
    lines += ["begin_goal", str(len(goal)), *(f"{v} {x}" for v, x in goal), "end_goal", str(len(operators))]
    for operator in operators:
        lines += operator
    lines.append("0")  # axioms
    return "\n".join(lines) + "\n"


def _trivial(solved: bool) -> str:
    """A task of one variable whose goal holds initially or is never reached (the search wants
    at least one variable)."""
    return _task([["Atom goal-reached()", "NegatedAtom goal-reached()"]], [], [0 if solved else 1], [(0, 0)], [])


UNSOLVABLE, SOLVED = _trivial(False), _trivial(True)


@dataclass
class PrunedTask:
    """A ground problem's SAS+ variables and the operators left after h² (see sas_task), or
    `verdict` where its goal is decided without search ('unsolvable' or 'solved')."""

    variables: Variables | None = None
    state: list[int] = field(default_factory=list)
    goal: set = field(default_factory=set)
    operators: list[Operator] = field(default_factory=list)
    verdict: str | None = None


def _operators(problem: GroundProblem, variables: Variables, actions) -> list[Operator]:
    """The actions as operators, one (the cheapest) of those alike."""
    alike: dict[tuple, Operator] = {}
    try:
        for a in actions:
            if (op := sas_operator(variables, a)) is not None:
                kept = alike.setdefault(op.behaviour(), op)
                if op.cost < kept.cost:
                    alike[op.behaviour()] = op
    except _Conflict as conflict:
        raise TgcError(f"no SAS+ translation of this problem: {conflict}") from None
    return list(alike.values())


def _goal(problem: GroundProblem, variables: Variables) -> set[tuple[int, int]]:
    return {variables.fact[f] for f in problem.goal} | {variables.negated(f) for f in problem.goal_false}


def pruned_task(problem: GroundProblem) -> PrunedTask:
    """Operators h² shows applicable, and variables that merge the binary ones h² shows
    mutually exclusive (see mutex_cliques): the task sas_task writes, before its variables are
    put in causal-graph order, and the one tgc.lpbound counts operators of."""
    if not problem.goal_reachable:
        return PrunedTask(verdict="unsolvable")
    variables = Variables(problem)
    operators = _operators(problem, variables, problem.actions)
    goal = _goal(problem, variables)
    if len({var for var, _ in goal}) < len(goal):
        return PrunedTask(verdict="unsolvable")
    if not goal:  # static facts decided it (else it is not reachable), or no fluent changes
        return PrunedTask(verdict="solved")
    state = variables.initial_state(problem)
    pairwise = h2_reachable(state, operators, goal)
    if pairwise is None:
        return PrunedTask(variables, state, goal, operators)
    if not pairwise(goal):  # operators whose preconditions no reachable state holds are dropped
        return PrunedTask(verdict="unsolvable")
    operators = [op for op in operators if pairwise(op.pre.items())]
    cliques = mutex_cliques(problem, variables, pairwise)
    if cliques:
        kept = {op.name for op in operators}
        variables = Variables(problem, cliques)
        operators = _operators(problem, variables, [a for a in problem.actions if " ".join((a.name, *a.args)) in kept])
        goal, state = _goal(problem, variables), variables.initial_state(problem)
    return PrunedTask(variables, state, goal, operators)


def mutex_cliques(problem: GroundProblem, variables: Variables, pairwise) -> list[list[int]]:
    """Groups of fluents of binary variables that h² shows no reachable state holds two of,
    found greedily (each fluent joins the largest group it is exclusive with): invariants that
    span predicates, which mutex_groups (one predicate, one free argument) cannot see, such as
    a block being on another, on the table or held (blocksworld: 41 → 11 variables, as Fast
    Downward's invariant synthesis finds). Only fluents some precondition, effect condition or
    the goal names are tracked by h², so only those are merged; and only those no action
    deletes without requiring them, so that no operator gets a conditional effect (which optimal
    searches refuse)."""
    kept_binary = variables.binary_only | {f for a in problem.actions for f in set(a.delete) - set(a.pre)}
    bit = {
        f: pairwise.number[fact]
        for f, fact in sorted(variables.fact.items())
        if fact[0] in variables.binary and fact[1] == 0 and fact in pairwise.tracked and f not in kept_binary
    }
    candidates = sum(1 << b for b in bit.values())
    exclusive = {f: candidates & ~pairwise.partners(variables.fact[f]) & ~(1 << b) for f, b in bit.items()}
    groups: list[tuple[list[int], list[int]]] = []  # ([its bit set], its fluents)
    for f in sorted(bit, key=lambda f: (-exclusive[f].bit_count(), f)):
        fitting = [g for g in groups if not g[0][0] & ~exclusive[f]]
        if fitting:
            mask, members = max(fitting, key=lambda g: len(g[1]))
            mask[0] |= 1 << bit[f]
            members.append(f)
        else:
            groups.append(([1 << bit[f]], [f]))
    groups = [members for _, members in groups]
    return [sorted(g) for g in groups if len(g) > 1]


def sas_task(problem: GroundProblem, causal_order: bool = True) -> str:
    """The SAS+ task of `problem`, with its action costs where it minimises them (else unit
    costs), without the operators h² proves never applicable, and with one operator (the
    cheapest, the first by name among equals) of those that do the same. A goal the delete
    relaxation or h² cannot reach, or one asking two values of a variable, gives a task whose
    goal no operator reaches, which the search reports unsolvable, as it would after its own
    translator. Variables are in Fast Downward's causal-graph order (`causal_order=False`: in
    the order of their fluents, for benchmarks/sas_translation.py to compare)."""
    pruned = pruned_task(problem)
    if pruned.verdict is not None:
        return SOLVED if pruned.verdict == "solved" else UNSOLVABLE
    variables = pruned.variables
    count = len(variables.values)
    new = variables.reorder(causal_graph_order(count, pruned.operators, pruned.goal) if causal_order else range(count))
    operators = [_renumbered(op, new) for op in pruned.operators]
    state = [pruned.state[old] for old in sorted(new, key=new.get)]
    goal = sorted((new[var], value) for var, value in pruned.goal)
    groups = [[variables.fact[f] for f in g] for g in variables.groups]
    groups = [g for g in groups if len({var for var, _ in g}) > 1]  # else the variable says it already
    lines = [op.lines() for op in operators]
    return _task(variables.values, groups, state, goal, lines, problem.metric)


def _renumbered(op: Operator, new: dict[int, int]) -> Operator:
    pre = {new[var]: value for var, value in op.pre.items()}
    effects = [([(new[v], x) for v, x in condition], new[var], value) for condition, var, value in op.effects]
    return dataclasses.replace(op, pre=pre, effects=effects)


def useful_actions(problem: GroundProblem) -> GroundProblem | None:
    """`problem` with only the actions sas_task keeps (h² pruning, one of actions alike), for
    searches of tgc's ground task; None where no plan exists. Where no SAS+ translation is
    made (conflicting effects), the problem as it is."""
    try:
        pruned = pruned_task(problem)
    except TgcError:
        return problem
    if pruned.verdict == "unsolvable":
        return None
    by_name = {" ".join((a.name, *a.args)): a for a in problem.actions}
    return dataclasses.replace(problem, actions=tuple(by_name[op.name] for op in pruned.operators))


def translate(domain, problem) -> str | None:
    """tgc's SAS+ task of an IR problem for Fast Downward's search, or None where the grounder
    or this writer cannot take it (a disjunction over fluents, say). Fast Downward's own
    translator then reads the PDDL."""
    from tgc.passes.ground import ground

    try:
        return sas_task(ground(domain, problem))
    except TgcError:
        return None
