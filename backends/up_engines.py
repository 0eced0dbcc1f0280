"""tgc's planners as unified-planning engines, registered in UP's factory as `tgc-<planner>`.

    from tgc.backends.up_engines import register
    register()
    with OneshotPlanner(name="tgc-fd-lama-first") as planner:
        result = planner.solve(up_problem)

The engine turns the UP problem into tgc's IR (`from_up`), so the planner is handed PDDL that
tgc writes, not UP's writer's (which enumerates every ground atom, unified-planning #689), runs
it under tgc's hard limits and validates the plan before handing it back as UP action instances.
"""

from __future__ import annotations

from collections import OrderedDict

import unified_planning.model as up_model
from unified_planning.engines import Credits, Engine, PlanGenerationResult, PlanGenerationResultStatus
from unified_planning.engines.mixins import OneshotPlannerMixin
from unified_planning.model import ProblemKind
from unified_planning.plans import ActionInstance, SequentialPlan

from tgc import ir
from tgc.backends.planners import PLANNERS
from tgc.errors import TgcError

STATUS = {
    "solved": PlanGenerationResultStatus.SOLVED_SATISFICING,
    "timeout": PlanGenerationResultStatus.TIMEOUT,
    "memout": PlanGenerationResultStatus.MEMOUT,
    "unsolvable": PlanGenerationResultStatus.UNSOLVABLE_PROVEN,
    "error": PlanGenerationResultStatus.INTERNAL_ERROR,
    "invalid": PlanGenerationResultStatus.INTERNAL_ERROR,
}


# ---------------------------------------------------------------- UP → IR


def _term(node) -> ir.Term:
    if node.is_parameter_exp():
        return ir.Variable(node.parameter().name.lower())
    if node.is_variable_exp():
        return ir.Variable(node.variable().name.lower())
    if node.is_object_exp():
        return ir.Constant(node.object().name.lower())
    raise TgcError(f"tgc's IR has no term like {node}")


def _formula(node) -> ir.Formula:
    if node.is_bool_constant():
        return ir.TRUE if node.bool_constant_value() else ir.FALSE
    if node.is_fluent_exp():
        return ir.Atom(node.fluent().name.lower(), tuple(_term(a) for a in node.args))
    if node.is_equals():
        return ir.Equals(_term(node.arg(0)), _term(node.arg(1)))
    if node.is_not():
        return ir.Not(_formula(node.arg(0)))
    if node.is_and():
        return ir.combine(ir.And, [_formula(a) for a in node.args])
    if node.is_or():
        return ir.combine(ir.Or, [_formula(a) for a in node.args])
    if node.is_implies():
        return ir.Imply(_formula(node.arg(0)), _formula(node.arg(1)))
    if node.is_exists() or node.is_forall():
        variables = tuple(ir.TypedName(v.name.lower(), v.type.name.lower()) for v in node.variables())
        return (ir.Exists if node.is_exists() else ir.Forall)(variables, _formula(node.arg(0)))
    raise TgcError(f"tgc's IR has no formula like {node}", hint="tgc plans classical (STRIPS/ADL) problems")


def _effect(effect) -> ir.Effect:
    if not effect.value.is_bool_constant():
        raise TgcError(f"tgc plans with Boolean fluents only, not the effect {effect}")
    out: ir.Effect = ir.Literal(_formula(effect.fluent), negated=not effect.value.bool_constant_value())
    if not effect.condition.is_true():
        out = ir.When(_formula(effect.condition), (out,))
    if effect.forall:
        variables = tuple(ir.TypedName(v.name.lower(), v.type.name.lower()) for v in effect.forall)
        out = ir.ForallEffect(variables, (out,))
    return out


def from_up(problem) -> tuple[ir.Domain, ir.Problem]:
    """The IR of a classical UP problem (Boolean fluents defaulting to false, instantaneous actions)."""
    types = tuple(ir.Type(t.name.lower(), t.father.name.lower() if t.father else ir.OBJECT) for t in problem.user_types)
    predicates = []
    for fluent in problem.fluents:
        if not fluent.type.is_bool_type():
            raise TgcError(f"fluent {fluent.name} is not Boolean; tgc plans classical problems")
        if problem.fluents_defaults.get(fluent) is not None and problem.fluents_defaults[fluent].is_true():
            raise TgcError(f"fluent {fluent.name} defaults to true; tgc needs closed-world (false) defaults")
        predicates.append(
            ir.Predicate(
                fluent.name.lower(), tuple(ir.TypedName(p.name.lower(), p.type.name.lower()) for p in fluent.signature)
            )
        )
    actions = []
    for action in problem.actions:
        if not isinstance(action, up_model.InstantaneousAction):
            raise TgcError(f"action {action.name} is not instantaneous; tgc plans classical problems")
        actions.append(
            ir.Action(
                action.name.lower(),
                tuple(ir.TypedName(p.name.lower(), p.type.name.lower()) for p in action.parameters),
                ir.combine(ir.And, [_formula(c) for c in action.preconditions]),
                tuple(_effect(e) for e in action.effects),
            )
        )
    domain = ir.Domain(problem.name.lower() or "domain", types, (), tuple(predicates), tuple(actions))
    objects = tuple(ir.TypedName(o.name.lower(), o.type.name.lower()) for o in problem.all_objects)
    init = tuple(_formula(fluent) for fluent, value in problem.explicit_initial_values.items() if value.is_true())
    goal = ir.combine(ir.And, [_formula(g) for g in problem.goals])
    return domain, ir.Problem(problem.name.lower() or "problem", domain.name, objects, init, goal)


# ---------------------------------------------------------------- the engines


class TgcPlanner(Engine, OneshotPlannerMixin):
    """One of tgc's planners behind UP's one-shot planner interface."""

    planner_name = "fd-lama-first"

    def __init__(self, **options):
        Engine.__init__(self)
        OneshotPlannerMixin.__init__(self)
        self.memory_mb = options.get("memory_mb")

    @property
    def name(self) -> str:
        return f"tgc-{self.planner_name}"

    @staticmethod
    def supported_kind() -> ProblemKind:
        kind = ProblemKind()
        kind.set_problem_class("ACTION_BASED")
        for feature in ("FLAT_TYPING", "HIERARCHICAL_TYPING"):
            kind.set_typing(feature)
        for feature in (
            "NEGATIVE_CONDITIONS",
            "DISJUNCTIVE_CONDITIONS",
            "EQUALITIES",
            "EXISTENTIAL_CONDITIONS",
            "UNIVERSAL_CONDITIONS",
        ):
            kind.set_conditions_kind(feature)
        kind.set_effects_kind("CONDITIONAL_EFFECTS")
        kind.set_effects_kind("FORALL_EFFECTS")
        return kind

    @staticmethod
    def supports(problem_kind: ProblemKind) -> bool:
        return problem_kind <= TgcPlanner.supported_kind()

    @staticmethod
    def get_credits(**kwargs) -> Credits:
        return Credits("tgc", "the tgc developers", "", "", "MIT", "tgc's planners as UP engines", "")

    def _solve(self, problem, heuristic=None, timeout=None, output_stream=None) -> PlanGenerationResult:
        from tgc.planning import plan

        domain, tgc_problem = from_up(problem)
        report = plan(domain, tgc_problem, self.planner_name, timeout, self.memory_mb)
        if report.status != "solved":
            return PlanGenerationResult(STATUS[report.status], None, self.name, log_messages=None)
        actions = {a.name.lower(): a for a in problem.actions}
        objects = {o.name.lower(): o for o in problem.all_objects}
        steps = []
        for text in report.plan:
            name, *args = text.strip("()").split()
            steps.append(ActionInstance(actions[name], [objects[a] for a in args]))
        status = PlanGenerationResultStatus.SOLVED_SATISFICING
        if PLANNERS[self.planner_name].optimal and problem.quality_metrics:
            status = PlanGenerationResultStatus.SOLVED_OPTIMALLY
        return PlanGenerationResult(status, SequentialPlan(steps), self.name)


ENGINES = OrderedDict()
for _name in PLANNERS:
    _class_name = "Tgc_" + _name.replace("-", "_")
    globals()[_class_name] = type(_class_name, (TgcPlanner,), {"planner_name": _name})
    ENGINES[f"tgc-{_name}"] = _class_name


def register(environment=None) -> list[str]:
    """Add every tgc planner to UP's factory (`tgc-fd-lama-first`, ...); returns the names."""
    from unified_planning.shortcuts import get_environment

    factory = (environment or get_environment()).factory
    for engine_name, class_name in ENGINES.items():
        if engine_name not in factory.engines:
            factory.add_engine(engine_name, __name__, class_name)
    return list(ENGINES)
