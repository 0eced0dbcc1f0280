"""Compile a domain and problem to STRIPS with typing, for planners that read no more
(pyperplan's own command line, many learning pipelines): `tgc compile --to pddl --strips`.

Derived predicates are inlined; quantifiers expand over the problem's objects (those a formula
then names become domain constants); each action becomes one action per case of its
precondition's disjunctive normal form and of which of its conditional effects fire (a
conditional effect that does not fire has a false condition, one more disjunction), named
`NAME--caseK` where there is more than one; negation and equality are compiled away last
(tgc.passes.positive). Each compiled plan is a plan of the input, its steps renamed.
"""

from __future__ import annotations

import dataclasses
import itertools

from tgc import ir
from tgc.errors import TgcError
from tgc.passes.inline_derived import inline_derived
from tgc.passes.positive import nnf, positive

MAX_CASES = 256  # actions one action may become, and disjuncts a goal may have (one)
CASE = "--case"
GOAL_ACTION, GOAL_FACT = "tgc-reach-goal", "tgc-goal-reached"  # what a disjunctive goal becomes

Literal = ir.Formula  # an atom, an equality, or the negation of one


class _Objects:
    """The objects of each type (constants included), for expanding quantifiers."""

    def __init__(self, domain: ir.Domain, problem: ir.Problem | None):
        self.problem = problem
        self.types = ir.TypeHierarchy(domain)
        self.named = [*domain.constants, *(problem.objects if problem else ())]
        self.problem_names = {o.name for o in problem.objects} if problem else set()
        self.used: set[str] = set()  # problem objects a compiled formula names

    def of(self, type_name: str, span) -> list[str]:
        if self.problem is None:
            raise TgcError(
                "a quantifier has no STRIPS form without the problem's objects",
                span,
                "give a problem (--problem or --scene) with --strips",
            )
        return [o.name for o in self.named if self.types.is_subtype(o.type, type_name)]


def _term(t: ir.Term, binding: dict[str, str]) -> ir.Term:
    return ir.Constant(binding[t.name]) if isinstance(t, ir.Variable) and t.name in binding else t


def _bound(f: ir.Formula, binding: dict[str, str]) -> ir.Formula:
    def change(leaf):
        if isinstance(leaf, ir.Atom):
            return dataclasses.replace(leaf, args=tuple(_term(a, binding) for a in leaf.args))
        left, right = _term(leaf.left, binding), _term(leaf.right, binding)
        if isinstance(left, ir.Constant) and isinstance(right, ir.Constant):
            return ir.TRUE if left.name == right.name else ir.FALSE
        return dataclasses.replace(leaf, left=left, right=right)

    return ir.map_leaves(f, change)


def _bindings(variables, objects: _Objects, span):
    names = [v.name for v in variables]
    for values in itertools.product(*(objects.of(v.type, span) for v in variables)):
        yield dict(zip(names, values))


def _expanded(f: ir.Formula, objects: _Objects) -> ir.Formula:
    """`f` (in NNF) with every quantifier replaced by the disjunction or conjunction of its instances."""
    if isinstance(f, (ir.Exists, ir.Forall)):
        kind = ir.Or if isinstance(f, ir.Exists) else ir.And
        return ir.combine(
            kind, [_expanded(_bound(f.body, b), objects) for b in _bindings(f.variables, objects, f.span)]
        )
    if isinstance(f, (ir.And, ir.Or)):
        return ir.combine(type(f), [_expanded(o, objects) for o in f.operands])
    return f


def _dnf(f: ir.Formula, span) -> list[tuple[Literal, ...]]:
    """The disjuncts of an NNF, quantifier-free formula, each a conjunction of literals;
    contradictory ones left out."""
    if isinstance(f, ir.Or):
        cases = [case for o in f.operands for case in _dnf(o, span)]
    elif isinstance(f, ir.And):
        cases = [()]
        for o in f.operands:
            cases = [a + b for a in cases for b in _dnf(o, span)]
            if len(cases) > MAX_CASES:
                break
    elif isinstance(f, ir.Not) and isinstance(f.operand, (ir.And, ir.Or)):  # an equality decided
        cases = _dnf(nnf(f), span)
    else:
        cases = [(f,)]
    if len(cases) > MAX_CASES:
        raise TgcError(
            f"the STRIPS form needs more than {MAX_CASES} cases of one condition", span, "plan on the ADL output"
        )
    consistent = []
    for case in cases:
        literals = tuple(dict.fromkeys(case))
        if not any(ir.Not(x) in literals for x in literals) and literals not in consistent:
            consistent.append(literals)
    return consistent


def _effects(effects, objects: _Objects, binding: dict[str, str]):
    """(unconditional literals, [(condition, literals)]) of an action's effects, universal
    effects expanded."""
    always, conditional = [], []
    for e in effects:
        if isinstance(e, ir.Literal):
            always.append(dataclasses.replace(e, atom=_bound(e.atom, binding)))
        elif isinstance(e, ir.When):
            inner, nested = _effects(e.effects, objects, binding)
            condition = _expanded(nnf(_bound(e.condition, binding)), objects)
            conditional.append((condition, inner))
            conditional += [(ir.combine(ir.And, [condition, c]), lits) for c, lits in nested]
        else:
            for b in _bindings(e.variables, objects, e.span):
                inner, nested = _effects(e.effects, objects, {**binding, **b})
                always += inner
                conditional += nested
    return always, conditional


def _cases(action: ir.Action, objects: _Objects) -> list[tuple[tuple[Literal, ...], tuple[ir.Literal, ...]]]:
    """(precondition literals, effects) of each STRIPS action `action` becomes."""
    always, conditional = _effects(action.effects, objects, {})
    precondition = _expanded(nnf(action.precondition), objects)
    cases = []
    for fired in itertools.product((True, False), repeat=len(conditional)):
        parts = [precondition]
        effects = list(always)
        for fires, (condition, literals) in zip(fired, conditional):
            parts.append(condition if fires else _expanded(nnf(condition, negate=True), objects))
            if fires:
                effects += literals
        for literals in _dnf(ir.combine(ir.And, parts), action.span):
            cases.append((literals, tuple(dict.fromkeys(effects))))
        if len(cases) > MAX_CASES:
            raise TgcError(
                f"action '{action.name}' has more than {MAX_CASES} STRIPS cases", action.span, "plan on the ADL output"
            )
    return cases


def _constants(f, objects: _Objects) -> None:
    """Note the problem objects `f` names (they become domain constants)."""
    for node in ir.walk(f):
        terms = (
            node.args if isinstance(node, ir.Atom) else (node.left, node.right) if isinstance(node, ir.Equals) else ()
        )
        named = (t.name for t in terms if isinstance(t, ir.Constant))
        objects.used.update(n for n in named if n in objects.problem_names)


def to_strips(
    domain: ir.Domain,
    problem: ir.Problem | None = None,
    goal_action: bool = False,
    keep: frozenset[str] = frozenset(),
    positive_goal: bool = False,
) -> tuple[ir.Domain, ir.Problem | None]:
    """The STRIPS (typing, positive preconditions) form of `domain` and `problem`, but for the
    literals a planner reads, `keep`: with `:negative-preconditions` negative literals are kept,
    with `:equality` too equalities (equality alone is not kept: it compiles with negation). A
    disjunctive goal is an error, or with `goal_action` the precondition of one more action,
    GOAL_ACTION, whose effect is the new goal GOAL_FACT (a planner's plan then ends in it: drop
    that step); with `positive_goal` too, so is a goal with a negative literal."""
    domain, problem = inline_derived(domain, problem)
    objects = _Objects(domain, problem)
    goals = None
    if problem is not None:
        goals = _dnf(_expanded(nnf(problem.goal), objects), getattr(problem.goal, "span", None))
        negative = positive_goal and any(isinstance(x, ir.Not) for case in goals for x in case)
        if (len(goals) != 1 or negative) and goal_action:  # none: a goal never true, which no action reaches
            reached = ir.Atom(GOAL_FACT)
            action = ir.Action(
                GOAL_ACTION, (), problem.goal, (ir.Literal(reached),), cost=0 if domain.has_costs else None
            )
            actions = (action,) if goals else ()
            domain = dataclasses.replace(
                domain, predicates=domain.predicates + (ir.Predicate(GOAL_FACT),), actions=domain.actions + actions
            )
            goals = [(reached,)]
    actions = []
    for action in domain.actions:
        cases = _cases(action, objects)
        names = [action.name] if len(cases) == 1 else [f"{action.name}{CASE}{k}" for k in range(1, len(cases) + 1)]
        for name, (literals, effects) in zip(names, cases):
            precondition = ir.combine(ir.And, list(literals))
            for f in (precondition, *(e.atom for e in effects)):
                _constants(f, objects)
            actions.append(dataclasses.replace(action, name=name, precondition=precondition, effects=effects))
    domain = dataclasses.replace(domain, actions=tuple(actions))
    if problem is None:
        return _literals_away(domain, ir.Problem("none", domain.name), keep)[0], None
    if len(goals) != 1:
        raise TgcError(
            "the goal is a disjunction, which STRIPS cannot state" if goals else "the goal is never true",
            problem.span,
            "plan on the ADL output, or give a goal that is a conjunction",
        )
    problem = dataclasses.replace(problem, goal=ir.combine(ir.And, list(goals[0])))
    if objects.used:
        moved = tuple(o for o in problem.objects if o.name in objects.used)
        domain = dataclasses.replace(domain, constants=domain.constants + moved)
        problem = dataclasses.replace(problem, objects=tuple(o for o in problem.objects if o.name not in objects.used))
    return _literals_away(domain, problem, keep)


def _literals_away(domain: ir.Domain, problem: ir.Problem, keep: frozenset[str]) -> tuple[ir.Domain, ir.Problem]:
    if {":negative-preconditions", ":equality"} <= keep:
        return domain, problem
    return positive(domain, problem, keep_negation=":negative-preconditions" in keep)
