"""Plans: reading them and checking them against a domain and problem in the IR.

The checker simulates the plan with PDDL's semantics (closed world, effects evaluated in the
state before the action, deletes applied before adds) and reports the first step that fails
and why, so every plan tgc hands out is validated against the full problem.
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass
from functools import cached_property
from typing import Iterable

from tgc import ir
from tgc.errors import Source, Span, TgcError
from tgc.ir.evaluate import Evaluator
from tgc.passes.inline_derived import inline_derived

GroundAtom = tuple[str, ...]


@dataclass(frozen=True)
class Step:
    action: str
    args: tuple[str, ...]

    def __str__(self) -> str:
        return "(" + " ".join((self.action, *self.args)) + ")"


def parse_plan(source: Source) -> list[Step]:
    """A plan in the planners' usual format: one `(action arg ...)` a line, `;` comments."""
    steps = []
    for number, line in enumerate(source.text.splitlines(), 1):
        text = line.split(";", 1)[0].strip()
        if not text:
            continue
        m = re.fullmatch(r"(?:\d+(?:\.\d+)?\s*:\s*)?\(\s*([^()\s]+)((?:\s+[^()\s]+)*)\s*\)(?:\s*\[[\d.]+\])?", text)
        if not m:
            raise TgcError("a plan step must look like (action arg1 arg2 ...)", Span(source, number, 1, len(line)))
        steps.append(Step(m.group(1).lower(), tuple(a.lower() for a in m.group(2).split())))
    return steps


@dataclass
class Validation:
    """A plan's verdict: true where the plan is valid; `message` names the failing step and the
    precondition false there, or the goal literal not reached."""

    valid: bool
    message: str
    failed_step: int | None = None  # 0-based index into the plan; None when the plan ran
    cost: int | None = None  # the plan's total cost where the problem minimises it, else its length

    def __bool__(self) -> bool:
        return self.valid


class _Simulator(Evaluator):
    reads: set[GroundAtom] | None = None  # where set: every atom a state was asked for, gathered

    def __init__(self, domain: ir.Domain, problem: ir.Problem):
        try:  # derived predicates inlined where they can be: no closure to compute per state
            self.domain, self.problem = inline_derived(domain, problem)
        except TgcError:  # recursive ones: evaluated as axioms, stratum by stratum, in each state
            self.domain, self.problem = domain, problem
        self.strata = strata(self.domain.derived)
        self.types = ir.TypeHierarchy(self.domain)
        self.object_type = {o.name: o.type for o in (*self.domain.constants, *self.problem.objects)}
        self.of_type: dict[str, list[str]] = {}
        for name, t in self.object_type.items():
            for ancestor in self.types.ancestors(t):
                self.of_type.setdefault(ancestor, []).append(name)

    def ground(self, a: ir.Atom, binding: dict[str, str]) -> GroundAtom:
        return (a.predicate, *(self.value(t, binding) for t in a.args))

    def atom(self, a: ir.Atom, binding: dict[str, str], state: set[GroundAtom]) -> bool:
        ground = self.ground(a, binding)
        if self.reads is not None:
            self.reads.add(ground)
        return ground in state

    def quantified(self, f, binding: dict[str, str], state: set[GroundAtom]) -> bool:
        test = any if isinstance(f, ir.Exists) else all
        return test(self.holds(f.body, b, state) for b in self.bindings(f.variables, binding))

    def bindings(self, variables, binding: dict[str, str]) -> Iterable[dict[str, str]]:
        if not variables:
            yield binding
            return
        first, rest = variables[0], variables[1:]
        for obj in self.of_type.get(first.type, []):
            yield from self.bindings(rest, {**binding, first.name: obj})

    def changes(self, effects: tuple[ir.Effect, ...], state, binding, adds: set, deletes: set) -> None:
        for e in effects:
            if isinstance(e, ir.Literal):
                (deletes if e.negated else adds).add(self.ground(e.atom, binding))
            elif isinstance(e, ir.When):
                if self.holds(e.condition, binding, state):
                    self.changes(e.effects, state, binding, adds, deletes)
            elif isinstance(e, ir.ForallEffect):
                for b in self.bindings(e.variables, binding):
                    self.changes(e.effects, state, b, adds, deletes)

    def closure(self, state: set[GroundAtom]) -> set[GroundAtom]:
        """`state` with the derived atoms its axioms make true: the least fixpoint of each
        stratum's rules in turn (those a rule negates are complete before it)."""
        if not self.strata:
            return state
        closed = set(state)
        for stratum in self.strata:
            grown = True
            while grown:
                grown = False
                for axiom in stratum:
                    parameters = axiom.predicate.parameters
                    for binding in self.bindings(parameters, {}):
                        atom = (axiom.predicate.name, *(binding[p.name] for p in parameters))
                        if self.reads is not None:
                            self.reads.add(atom)
                        if atom not in closed and self.holds(axiom.body, binding, closed):
                            closed.add(atom)
                            grown = True
        return closed

    def failing_part(self, f: ir.Formula, state, binding) -> ir.Formula:
        """The first conjunct of a failed precondition that is false, for the message."""
        if isinstance(f, ir.And):
            return next((o for o in f.operands if not self.holds(o, binding, state)), f)
        return f

    @cached_property
    def initial(self) -> frozenset[GroundAtom]:
        """The initial state, grounded once for tgc plan's two validations of a problem."""
        return frozenset(self.ground(a, {}) for a in self.problem.init)

    def run(self, plan: list[Step]) -> Validation:
        state: set[GroundAtom] = set(self.initial)
        values, cost, by_cost = ir.cost_values(self.problem), 0, ir.judged_by_cost(self.domain, self.problem)
        for index, step in enumerate(plan):
            view = self.closure(state)  # what conditions read: the state with its derived atoms
            action = self.domain.action(step.action) or self.domain.action(_case_of(step.action))
            where = f"step {index + 1} {step}"
            if action is None:
                return Validation(False, f"{where}: unknown action '{step.action}'", index)
            if len(step.args) != len(action.parameters):
                return Validation(False, f"{where}: '{action.name}' takes {len(action.parameters)} arguments", index)
            for arg, param in zip(step.args, action.parameters):
                if arg not in self.object_type:
                    return Validation(False, f"{where}: unknown object '{arg}'", index)
                if not self.types.is_subtype(self.object_type[arg], param.type):
                    return Validation(
                        False,
                        f"{where}: '{arg}' is a {self.object_type[arg]}, '{param.name}' needs a {param.type}",
                        index,
                    )
            binding = {p.name: a for p, a in zip(action.parameters, step.args)}
            if not self.holds(action.precondition, binding, view):
                part = self.failing_part(action.precondition, view, binding)
                return Validation(
                    False,
                    f"{where}: precondition {_pddl(part)} is false "
                    f"(with {', '.join(f'?{k}={v}' for k, v in binding.items())})",
                    index,
                )
            step_cost = ir.action_cost(action, binding, values) if by_cost else 1
            if step_cost is None:
                term = (action.cost.function, *(self.value(a, binding) for a in action.cost.args))
                return Validation(False, f"{where}: its cost ({' '.join(term)}) has no value", index)
            cost += step_cost
            adds: set[GroundAtom] = set()
            deletes: set[GroundAtom] = set()
            self.changes(action.effects, view, binding, adds, deletes)
            state -= deletes  # in place, after every effect was read: a step costs its changes,
            state |= adds  # not a copy of a state of 100,000 facts
        view = self.closure(state)
        if not self.holds(self.problem.goal, {}, view):
            part = self.failing_part(self.problem.goal, view, {})
            return Validation(False, f"the goal is not reached: {_pddl(part)} is false after the plan")
        costs = f", cost {cost}" if by_cost else ""
        return Validation(True, f"valid plan of {len(plan)} steps{costs}", cost=cost)


def strata(derived: tuple[ir.DerivedPredicate, ...]) -> list[list[ir.DerivedPredicate]]:
    """Derived predicates in strata: each after those it uses negated (and with those it uses
    positively in a cycle, which a least fixpoint evaluates together); a TgcError where a cycle
    goes through a negation, which PDDL 2.2 does not allow (no stratification exists)."""
    from tgc.passes.positive import nnf

    names = {d.predicate.name: d for d in derived}
    uses: dict[str, dict[str, bool]] = {}  # predicate → derived predicates it uses → negated?
    for d in derived:
        body = nnf(d.body)
        negated = {id(n.operand) for n in ir.walk(body) if isinstance(n, ir.Not)}
        found: dict[str, bool] = {}
        for n in ir.walk(body):
            if isinstance(n, ir.Atom) and n.predicate in names:
                found[n.predicate] = found.get(n.predicate, False) or id(n) in negated
        uses[d.predicate.name] = found
    level = dict.fromkeys(names, 0)
    for _ in range(len(names) + 1):  # levels rise along the uses; past len(names) they cycle through a negation
        changed = False
        for name, used in uses.items():
            for other, negated in used.items():
                wanted = level[other] + (1 if negated else 0)
                if level[name] < wanted:
                    level[name], changed = wanted, True
        if not changed:
            return [[names[n] for n in names if level[n] == k] for k in sorted(set(level.values()))]
    cycle = max(level, key=level.get)
    raise TgcError(
        f"derived predicate '{cycle}' depends on its own negation",
        names[cycle].span,
        "PDDL's derived predicates must be stratified: no cycle of rules through a 'not'",
    )


def _case_of(name: str) -> str:
    """The action whose STRIPS case (`tgc compile --strips`) `name` is: plans of the STRIPS
    output are checked against the domain it came from."""
    return re.sub(r"--case\d+$", "", name)


def _pddl(f: ir.Formula) -> str:
    """`f` as PDDL, for messages (the PDDL backend, and Jinja2 with it, loads only for a failure)."""
    from tgc.backends.pddl import formula

    return formula(f)


def validate_plan(
    domain: ir.Domain, problem: ir.Problem, plan: list[Step], reads: set[GroundAtom] | None = None
) -> Validation:
    """The plan's verdict on the problem. With `reads`, every ground atom the verdict looked up
    is added to it: the verdict depends on the initial state through those alone, so another
    problem with the same objects, goal and costs whose initial state differs from this one's
    in none of them gets the same verdict (tgc.Session reuses a plan by it)."""
    simulator = _simulator(domain, problem)
    if reads is not None:
        simulator = copy.copy(simulator)  # its own: the shared one may be validating in another thread
        simulator.reads = reads
    return simulator.run(plan)


_last: tuple[ir.Domain, ir.Problem, _Simulator] | None = None


def _simulator(domain: ir.Domain, problem: ir.Problem) -> _Simulator:
    """The simulator of the problem validated last where it is this one (the very objects, held
    here so that they stay those): tgc plan validates one problem twice, the empty plan first (a
    goal that holds already) and its plan last, and a large problem's simulator takes a tenth of
    a second to make. The entry is read once, so a server's threads never take another's."""
    global _last
    last = _last
    if last is not None and last[0] is domain and last[1] is problem:
        return last[2]
    simulator = _Simulator(domain, problem)
    _last = (domain, problem, simulator)
    return simulator
