"""The unified-planning backend: IR → `unified_planning.model.Problem`, built directly.

No PDDL is written and read back. Initial values are set only for true facts, with fluents
defaulting to false, and `problem.initial_values` (which enumerates every ground atom, see
unified-planning #689) is never touched here. unified_planning is imported on first use.
"""

from __future__ import annotations

from typing import Any

from tgc import ir
from tgc.errors import TgcError
from tgc.passes.inline_derived import inline_derived


class _Translation:
    def __init__(self, domain: ir.Domain, name: str):
        import unified_planning.model as model
        from unified_planning.shortcuts import BoolType, IntType, UserType, get_environment

        self.model = model
        self.em = get_environment().expression_manager
        self.problem = model.Problem(name)
        uses_object = any(
            p.type == ir.OBJECT
            for params in [
                *(a.parameters for a in domain.actions),
                *(p.parameters for p in domain.predicates),
                domain.constants,
            ]
            for p in params
        )
        self.types: dict[str, Any] = {}
        if uses_object:
            self.types[ir.OBJECT] = UserType(ir.OBJECT)
        pending = list(domain.types)
        while pending:  # supertypes first; check_domain has ruled out cycles
            t = pending.pop(0)
            parent = t.parent or ir.OBJECT
            if parent != ir.OBJECT and parent not in self.types:
                pending.append(t)
                continue
            self.types[t.name] = UserType(t.name, self.types.get(parent))
        self.fluents = {}
        self.costs: dict[Any, Any] = {}
        for p in domain.predicates:
            fluent = model.Fluent(
                p.name, BoolType(), [model.Parameter(x.name, self.type(x.type)) for x in p.parameters]
            )
            self.problem.add_fluent(fluent, default_initial_value=False)
            self.fluents[p.name] = fluent
        self.functions = {}
        for f in domain.functions:  # static: set in the initial state, read by action costs only
            fluent = model.Fluent(
                f.name, IntType(0), [model.Parameter(x.name, self.type(x.type)) for x in f.parameters]
            )
            self.problem.add_fluent(fluent)
            self.functions[f.name] = fluent
        self.objects: dict[str, Any] = {}
        self.add_objects(domain.constants)

    def type(self, name: str):
        return self.types[name]

    def add_objects(self, names: tuple[ir.TypedName, ...]) -> None:
        for o in names:
            obj = self.model.Object(o.name, self.type(o.type))
            self.problem.add_object(obj)
            self.objects[o.name] = obj

    def term(self, t, scope: dict[str, Any]):
        if isinstance(t, ir.Variable):
            return scope[t.name]
        return self.em.ObjectExp(self.objects[t.name])

    def atom(self, a: ir.Atom, scope: dict[str, Any]):
        return self.fluents[a.predicate](*[self.term(t, scope) for t in a.args])

    def formula(self, f: ir.Formula, scope: dict[str, Any]):
        em = self.em
        if isinstance(f, ir.Atom):
            return self.atom(f, scope)
        if isinstance(f, ir.Equals):
            return em.Equals(self.term(f.left, scope), self.term(f.right, scope))
        if isinstance(f, ir.Not):
            return em.Not(self.formula(f.operand, scope))
        if isinstance(f, ir.And):
            return em.And(*[self.formula(o, scope) for o in f.operands])
        if isinstance(f, ir.Or):
            return em.Or(*[self.formula(o, scope) for o in f.operands])
        if isinstance(f, ir.Imply):
            return em.Implies(self.formula(f.condition, scope), self.formula(f.consequence, scope))
        if isinstance(f, (ir.Exists, ir.Forall)):
            variables = [self.model.Variable(v.name, self.type(v.type)) for v in f.variables]
            inner = {**scope, **{v.name: em.VariableExp(uv) for v, uv in zip(f.variables, variables)}}
            body = self.formula(f.body, inner)
            return em.Exists(body, *variables) if isinstance(f, ir.Exists) else em.Forall(body, *variables)
        raise TypeError(f"not a formula: {f!r}")

    def effects(self, action, effects: tuple[ir.Effect, ...], scope: dict[str, Any], condition=None, forall=()):
        for e in effects:
            if isinstance(e, ir.Literal):
                action.add_effect(
                    self.atom(e.atom, scope), not e.negated, True if condition is None else condition, forall=forall
                )
            elif isinstance(e, ir.When):
                cond = self.formula(e.condition, scope)
                both = cond if condition is None else self.em.And(condition, cond)
                self.effects(action, e.effects, scope, both, forall)
            elif isinstance(e, ir.ForallEffect):
                variables = [self.model.Variable(v.name, self.type(v.type)) for v in e.variables]
                inner = {**scope, **{v.name: self.em.VariableExp(uv) for v, uv in zip(e.variables, variables)}}
                self.effects(action, e.effects, inner, condition, tuple(forall) + tuple(variables))

    def add_action(self, a) -> None:
        from collections import OrderedDict

        action = self.model.InstantaneousAction(a.name, OrderedDict((p.name, self.type(p.type)) for p in a.parameters))
        scope = {p.name: self.em.ParameterExp(action.parameter(p.name)) for p in a.parameters}
        if a.precondition != ir.And(()):
            action.add_precondition(self.formula(a.precondition, scope))
        self.effects(action, a.effects, scope)
        self.problem.add_action(action)
        if isinstance(a.cost, ir.FunctionTerm):
            self.costs[action] = self.functions[a.cost.function](*[self.term(t, scope) for t in a.cost.args])
        else:
            self.costs[action] = self.em.Int(a.cost or 0)

    def add_metric(self, problem: ir.Problem) -> None:
        """The problem's function values, and where it minimises total-cost, UP's metric of it."""
        for term, value in problem.function_values:
            fact = self.functions[term.function](*[self.term(t, {}) for t in term.args])
            self.problem.set_initial_value(fact, self.em.Int(value))
        if problem.metric:  # a domain without costs: each action costs 0, as in PDDL
            self.problem.add_quality_metric(self.model.metrics.MinimizeActionCosts(self.costs))


def to_up(domain: ir.Domain, problem: ir.Problem | None = None):
    """The UP problem of `domain` (and `problem`, if given). Derived predicates are inlined,
    since UP has no axioms."""
    domain, problem = inline_derived(domain, problem)
    translation = _Translation(domain, problem.name if problem else domain.name)
    try:
        for action in domain.actions:
            translation.add_action(action)
        if problem is not None:
            translation.add_objects(problem.objects)
            up_problem = translation.problem
            for fact in problem.init:
                up_problem.set_initial_value(translation.atom(fact, {}), True)
            if problem.goal != ir.And(()):
                up_problem.add_goal(translation.formula(problem.goal, {}))
            translation.add_metric(problem)
    except Exception as exc:  # UP's own checks (name clashes, types) on input our checks allowed
        if type(exc).__module__.startswith("unified_planning"):
            raise TgcError(
                f"unified-planning rejects the problem: {exc}",
                hint="UP needs distinct names for types, fluents, actions and objects",
            ) from None
        raise
    return translation.problem


def summary(up_problem) -> dict[str, Any]:
    """Counts and kind of a UP problem, without enumerating its initial values."""
    return {
        "name": up_problem.name,
        "kind": sorted(up_problem.kind.features),
        "types": len(up_problem.user_types),
        "fluents": len(up_problem.fluents),
        "actions": len(up_problem.actions),
        "objects": len(up_problem.all_objects),
        "initial_facts": len(up_problem.explicit_initial_values),
        "goals": len(up_problem.goals),
    }
