"""Fast Downward's SAS+ input (translator format, version 3) from tgc's ground problem.

Fast Downward's own translator is a second Python process that parses the PDDL tgc has just
written and grounds it again; on a scrubbed problem that is most of a run. tgc grounds in the
process that already holds the IR and hands the search this text instead.

Variables: each chosen mutex group (largest first, as Fast Downward's translator chooses them)
becomes one finite-domain variable whose values are its atoms, plus `<none of those>` unless
exactly one of them always holds; every other fluent is a binary variable. Fluents that appear
negated in a condition, or in a conditional effect, stay binary (a finite-domain variable cannot
say "not this value" in one condition). All mutex groups are written as mutex facts too.
"""

from __future__ import annotations

from tgc.errors import TgcError
from tgc.passes.ground import GroundProblem, mutex_groups

NONE_OF_THOSE = "<none of those>"


class Variables:
    """Fluents as (variable, value) facts; binary variables have the fluent's negation as value 1,
    and every variable's last value is the one it has where none of its fluents holds initially."""

    def __init__(self, problem: GroundProblem):
        binary_only = set(problem.goal_false)
        for a in problem.actions:
            binary_only.update(a.pre_false)
            for c in a.conditional:
                binary_only.update((*c.when, *c.when_false, *c.add, *c.delete))
        self.groups = mutex_groups(problem)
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
    """One of `group` holds initially and every action that deletes one adds one."""
    return len(group & problem.init) == 1 and all(
        not group & set(a.delete) or group & set(a.add) for a in problem.actions
    )


def _atom(atom: tuple[str, ...]) -> str:
    return f"{atom[0]}({', '.join(atom[1:])})"


def _operator(variables: Variables, action) -> list[str] | None:
    """The operator's lines (None: its precondition is contradictory, or it changes nothing)."""
    pre: dict[int, int] = {}
    for var, value in [variables.fact[f] for f in action.pre] + [variables.negated(f) for f in action.pre_false]:
        if pre.setdefault(var, value) != value:
            return None
    post: dict[int, tuple[list, int]] = {var: ([], value) for var, value in map(variables.fact.get, action.add)}
    for f in action.delete:  # an add wins over a delete of the same fluent, as in PDDL
        var, value = variables.fact[f]
        if var in post:
            continue
        if var not in pre:  # it may not hold: clear the variable only where it does
            post[var] = ([] if var in variables.binary else [(var, value)], variables.cleared(var))
        elif pre[var] == value:  # else another value holds, so f is false already
            post[var] = ([], variables.cleared(var))
    effects = [(condition, var, value) for var, (condition, value) in sorted(post.items()) if pre.get(var) != value]
    for c in action.conditional:
        condition = [variables.fact[f] for f in c.when] + [variables.negated(f) for f in c.when_false]
        changed = [variables.negated(f) for f in c.delete if f not in c.add] + [variables.fact[f] for f in c.add]
        for var, value in changed:
            if var in post:
                raise _Conflict(f"{action} changes one fluent both always and conditionally")
            effects.append((condition, var, value))
    if not effects:
        return None
    affected = {var for _, var, _ in effects}
    prevail = sorted((var, value) for var, value in pre.items() if var not in affected)
    lines = ["begin_operator", " ".join((action.name, *action.args)), str(len(prevail))]
    lines += [f"{var} {value}" for var, value in prevail]
    lines.append(str(len(effects)))
    for condition, var, value in effects:
        facts = " ".join(f"{v} {x}" for v, x in condition)
        lines.append(" ".join(filter(None, (str(len(condition)), facts, str(var), str(pre.get(var, -1)), str(value)))))
    lines += ["1", "end_operator"]
    return lines


def _task(values: list[list[str]], groups: list, state: list[int], goal: list, operators: list[list[str]]) -> str:
    lines = ["begin_version", "3", "end_version", "begin_metric", "0", "end_metric", str(len(values))]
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


def sas_task(problem: GroundProblem) -> str:
    """The SAS+ task of `problem`, with unit costs. A goal the delete relaxation cannot reach, or
    one asking two values of a variable, gives a task whose goal no operator reaches, which the
    search reports unsolvable, as it would after its own translator."""
    if not problem.goal_reachable:
        return UNSOLVABLE
    try:
        variables = Variables(problem)
        operators = [lines for a in problem.actions if (lines := _operator(variables, a)) is not None]
    except _Conflict as conflict:
        raise TgcError(f"no SAS+ translation of this problem: {conflict}") from None
    goal = {variables.fact[f] for f in problem.goal} | {variables.negated(f) for f in problem.goal_false}
    if len({var for var, _ in goal}) < len(goal):
        return UNSOLVABLE
    if not variables.values:  # no fluent changes, and the goal holds (else it is not reachable)
        return SOLVED
    state = [len(names) - 1 for names in variables.values]
    for f in problem.init:
        var, value = variables.fact[f]
        state[var] = value
    groups = [[variables.fact[f] for f in g] for g in variables.groups]
    groups = [g for g in groups if len({var for var, _ in g}) > 1]  # else the variable says it already
    return _task(variables.values, groups, state, sorted(goal), operators)


def translate(domain, problem) -> str | None:
    """tgc's SAS+ task of an IR problem, or None where the grounder or this writer cannot take
    it (a disjunction over fluents, say): Fast Downward's own translator then reads the PDDL."""
    from tgc.passes.ground import ground

    try:
        return sas_task(ground(domain, problem))
    except TgcError:
        return None
