"""tgc's planners as unified-planning engines, registered in UP's factory as `tgc-<planner>`.

    from tgc.backends.up_engines import register
    register()                       # register(prefer=True): UP's factory tries them first
    with OneshotPlanner(name="tgc-fd-lama-first") as planner:
        result = planner.solve(up_problem)

The engine turns the UP problem into tgc's IR (`from_up`), so the planner is handed PDDL that
tgc writes, not UP's writer's (which enumerates every ground atom, unified-planning #689), runs
it under tgc's hard limits and validates the plan twice: on tgc's IR, and with UP's own
sequential plan validator on the UP problem, before handing it back as UP action instances.

UP names are case-sensitive and may be any text; tgc's are PDDL names. `UpNames` gives each UP
type, fluent, action and object a legal tgc name that no other one has, and maps plans back.
"""

from __future__ import annotations

import itertools
import re
import tempfile
import threading
import time
from collections import OrderedDict
from pathlib import Path

import unified_planning.model as up_model
from unified_planning.engines import (
    Credits,
    Engine,
    LogLevel,
    LogMessage,
    PlanGenerationResult,
    PlanGenerationResultStatus,
)
from unified_planning.engines.mixins import AnytimePlannerMixin, OneshotPlannerMixin
from unified_planning.exceptions import UPUnsupportedProblemTypeError
from unified_planning.model import ProblemKind
from unified_planning.plans import ActionInstance, SequentialPlan

from tgc import ir
from tgc.backends.planners import PLANNERS
from tgc.backends.planners.base import NO_PLAN_AFTER_SCRUB
from tgc.errors import TgcError
from tgc.ir.check import PDDL_KEYWORDS

STATUS = {
    "solved": PlanGenerationResultStatus.SOLVED_SATISFICING,
    "timeout": PlanGenerationResultStatus.TIMEOUT,
    "memout": PlanGenerationResultStatus.MEMOUT,
    "unsolvable": PlanGenerationResultStatus.UNSOLVABLE_PROVEN,
    NO_PLAN_AFTER_SCRUB: PlanGenerationResultStatus.UNSOLVABLE_INCOMPLETELY,  # nothing proven of the problem
    "error": PlanGenerationResultStatus.INTERNAL_ERROR,
    "invalid": PlanGenerationResultStatus.INTERNAL_ERROR,
}
CLASSICAL_CONDITIONS = (
    "NEGATIVE_CONDITIONS",
    "DISJUNCTIVE_CONDITIONS",
    "EQUALITIES",
    "EXISTENTIAL_CONDITIONS",
    "UNIVERSAL_CONDITIONS",
)
CLASSICAL_EFFECTS = (
    "CONDITIONAL_EFFECTS",
    "FORALL_EFFECTS",
    "STATIC_FLUENTS_IN_BOOLEAN_ASSIGNMENTS",
    "FLUENTS_IN_BOOLEAN_ASSIGNMENTS",
)
_ILLEGAL = re.compile(r"[^a-z0-9_\-]")


def _unsupported(what: str) -> UPUnsupportedProblemTypeError:
    return UPUnsupportedProblemTypeError(
        f"{what}: tgc plans classical problems (Boolean fluents, instantaneous actions, action costs "
        "that are integers or static numeric fluents)"
    )


# ---------------------------------------------------------------- names


def legal_name(text: str) -> str:
    """A PDDL name like `text`: lower case, other characters '_', a letter first, no keyword."""
    name = _ILLEGAL.sub("_", text.lower()) or "x"
    if not name[0].isalpha():
        name = "x" + name
    return name + "_" if name in PDDL_KEYWORDS else name


class UpNames:
    """Legal, distinct tgc names for UP's names (one namespace, as UP's), and the way back."""

    def __init__(self, taken: tuple[str, ...] = (ir.OBJECT, ir.TOTAL_COST)):
        self.taken = set(taken)
        self.given: dict[tuple[str, str], str] = {}

    def __call__(self, kind: str, up_name: str) -> str:
        key = (kind, up_name)
        if key not in self.given:
            base = legal_name(up_name)
            name = next(
                n for n in itertools.chain([base], (f"{base}-{k}" for k in itertools.count(2))) if n not in self.taken
            )
            self.taken.add(name)
            self.given[key] = name
        return self.given[key]


# ---------------------------------------------------------------- UP → IR


class _FromUp:
    """One UP problem's translation to the IR, with the names used kept for the way back."""

    def __init__(self, problem):
        self.up = problem
        self.names = UpNames()
        self.variables = UpNames(taken=())  # parameters and quantified variables: names of their own
        self.cost_fluents: dict[str, object] = {}
        self.constants: dict[str, object] = {}  # objects the actions name: the domain's constants
        self.in_actions = False

    def type(self, t) -> str:
        if not t.is_user_type():
            raise _unsupported(f"a parameter of type {t}")
        return self.names("type", t.name)

    def typed(self, name: str, t) -> ir.TypedName:
        return ir.TypedName(self.variables("variable", name), self.type(t))

    def term(self, node) -> ir.Term:
        if node.is_parameter_exp():
            return ir.Variable(self.variables("variable", node.parameter().name))
        if node.is_variable_exp():
            return ir.Variable(self.variables("variable", node.variable().name))
        if node.is_object_exp():
            name = self.names("object", node.object().name)
            if self.in_actions:
                self.constants[name] = node.object()
            return ir.Constant(name)
        raise _unsupported(f"the term {node}")

    def formula(self, node) -> ir.Formula:
        if node.is_bool_constant():
            return ir.TRUE if node.bool_constant_value() else ir.FALSE
        if node.is_fluent_exp():
            if not node.fluent().type.is_bool_type():
                raise _unsupported(f"the numeric fluent {node.fluent().name} in a condition")
            return ir.Atom(self.names("fluent", node.fluent().name), tuple(self.term(a) for a in node.args))
        if node.is_equals():
            return ir.Equals(self.term(node.arg(0)), self.term(node.arg(1)))
        if node.is_not():
            return ir.Not(self.formula(node.arg(0)))
        if node.is_and():
            return ir.combine(ir.And, [self.formula(a) for a in node.args])
        if node.is_or():
            return ir.combine(ir.Or, [self.formula(a) for a in node.args])
        if node.is_implies():
            return ir.Imply(self.formula(node.arg(0)), self.formula(node.arg(1)))
        if node.is_iff():
            left, right = self.formula(node.arg(0)), self.formula(node.arg(1))
            return ir.And((ir.Imply(left, right), ir.Imply(right, left)))
        if node.is_exists() or node.is_forall():
            variables = tuple(self.typed(v.name, v.type) for v in node.variables())
            return (ir.Exists if node.is_exists() else ir.Forall)(variables, self.formula(node.arg(0)))
        raise _unsupported(f"the condition {node}")

    def effect(self, effect) -> list[ir.Effect]:
        if not effect.is_assignment() or not effect.fluent.fluent().type.is_bool_type():
            raise _unsupported(f"the numeric effect {effect}")
        atom = self.formula(effect.fluent)
        condition = None if effect.condition.is_true() else self.formula(effect.condition)
        if effect.value.is_bool_constant():
            cases = [(condition, ir.Literal(atom, negated=not effect.value.bool_constant_value()))]
        else:  # f := g, as two conditional effects
            value = self.formula(effect.value)
            cases = [
                (ir.combine(ir.And, [c for c in (condition, value) if c is not None]), ir.Literal(atom)),
                (ir.combine(ir.And, [c for c in (condition, ir.Not(value)) if c is not None]), ir.Literal(atom, True)),
            ]
        out: list[ir.Effect] = [lit if when is None else ir.When(when, (lit,)) for when, lit in cases]
        if effect.forall:
            variables = tuple(self.typed(v.name, v.type) for v in effect.forall)
            out = [ir.ForallEffect(variables, tuple(out))]
        return out

    def cost(self, node) -> ir.Cost:
        if node.is_int_constant() or (node.is_real_constant() and node.constant_value() == int(node.constant_value())):
            value = int(node.constant_value())
            if value < 0:
                raise _unsupported(f"the negative action cost {value}")
            return value
        if node.is_fluent_exp() and (node.fluent().type.is_int_type() or node.fluent().type.is_real_type()):
            # a static fluent (UP's PDDL reader types PDDL's numbers as reals): each value is checked whole
            fluent = node.fluent()
            name = self.names("fluent", fluent.name)
            self.cost_fluents[name] = fluent
            return ir.FunctionTerm(name, tuple(self.term(a) for a in node.args))
        raise _unsupported(f"the action cost {node} (a whole number or a static integer fluent)")

    def costs(self) -> tuple[bool, dict]:
        """Whether the problem minimises action costs, and each action's cost."""
        metric, costs = False, {}
        for quality in self.up.quality_metrics:
            if quality.is_minimize_action_costs():
                metric = True
                for action in self.up.actions:
                    cost = quality.get_action_cost(action)
                    if cost is not None:
                        costs[action.name] = self.cost(cost)
            elif not quality.is_minimize_sequential_plan_length():
                raise _unsupported(f"the quality metric {quality}")
        return metric, costs

    def groundings(self, fluent):
        """Every argument tuple of `fluent`, as UP objects."""
        return itertools.product(*(self.up.objects(p.type) for p in fluent.signature))

    def initial_state(self) -> tuple[ir.Atom, ...]:
        """The true facts: those set true, and for fluents defaulting to true, every grounding
        not set false (tgc's problems are closed-world: it is given them explicitly)."""
        explicit = self.up.explicit_initial_values
        init = [self.formula(f) for f, v in explicit.items() if f.fluent().type.is_bool_type() and v.is_true()]
        em = self.up.environment.expression_manager
        for fluent, default in self.up.fluents_defaults.items():
            if fluent.type.is_bool_type() and default.is_true():
                for args in self.groundings(fluent):
                    fact = em.FluentExp(fluent, [em.ObjectExp(o) for o in args])
                    if fact not in explicit:
                        init.append(self.formula(fact))
        return tuple(dict.fromkeys(init))

    def function_values(self) -> tuple[tuple[ir.FunctionTerm, int], ...]:
        values = []
        em = self.up.environment.expression_manager
        for name, fluent in self.cost_fluents.items():
            default = self.up.fluents_defaults.get(fluent)
            for args in self.groundings(fluent):
                value = self.up.explicit_initial_values.get(
                    em.FluentExp(fluent, [em.ObjectExp(o) for o in args]), default
                )
                if value is None:
                    continue
                whole = value.is_int_constant() or (
                    value.is_real_constant() and value.constant_value() == int(value.constant_value())
                )
                if not whole or value.constant_value() < 0:
                    raise _unsupported(f"the cost value {value} of {fluent.name} (tgc's costs are whole numbers)")
                terms = tuple(ir.Constant(self.names("object", o.name)) for o in args)
                values.append((ir.FunctionTerm(name, terms), int(value.constant_value())))
        return tuple(values)

    def translate(self) -> tuple[ir.Domain, ir.Problem]:
        problem = self.up
        types = tuple(ir.Type(self.type(t), self.type(t.father) if t.father else ir.OBJECT) for t in problem.user_types)
        metric, costs = self.costs()
        predicates = []
        for fluent in problem.fluents:
            if fluent.type.is_bool_type():
                parameters = tuple(self.typed(p.name, p.type) for p in fluent.signature)
                predicates.append(ir.Predicate(self.names("fluent", fluent.name), parameters))
            elif self.names("fluent", fluent.name) not in self.cost_fluents:
                raise _unsupported(f"the numeric fluent {fluent.name}")
        actions = []
        self.in_actions = True
        for action in problem.actions:
            if not isinstance(action, up_model.InstantaneousAction):
                raise _unsupported(f"the action {action.name}, which is not instantaneous")
            actions.append(
                ir.Action(
                    self.names("action", action.name),
                    tuple(self.typed(p.name, p.type) for p in action.parameters),
                    ir.combine(ir.And, [self.formula(c) for c in action.preconditions]),
                    tuple(e for effect in action.effects for e in self.effect(effect)),
                    cost=costs.get(action.name),
                )
            )
        self.in_actions = False
        functions = tuple(
            ir.Predicate(name, tuple(self.typed(p.name, p.type) for p in fluent.signature))
            for name, fluent in self.cost_fluents.items()
        )
        domain_name = legal_name(problem.name or "domain")
        constants = tuple(ir.TypedName(name, self.type(o.type)) for name, o in self.constants.items())
        domain = ir.Domain(domain_name, types, constants, tuple(predicates), tuple(actions), functions=functions)
        objects = tuple(
            ir.TypedName(name, self.type(o.type))
            for o in problem.all_objects
            if (name := self.names("object", o.name)) not in self.constants
        )
        goal = ir.combine(ir.And, [self.formula(g) for g in problem.goals])
        init = self.initial_state()
        tgc_problem = ir.Problem(
            legal_name(problem.name or "problem"),
            domain.name,
            objects,
            init,
            goal,
            metric=metric,
            function_values=self.function_values(),
        )
        return domain, tgc_problem

    def plan(self, steps: list[str]) -> SequentialPlan:
        """tgc's plan steps as UP action instances of the UP problem."""
        actions = {self.names("action", a.name): a for a in self.up.actions}
        objects = {self.names("object", o.name): o for o in self.up.all_objects}
        instances = []
        for text in steps:
            name, *args = text.strip("()").split()
            instances.append(ActionInstance(actions[name], [objects[a] for a in args]))
        return SequentialPlan(instances)


def from_up(problem) -> tuple[ir.Domain, ir.Problem]:
    """The IR of a classical UP problem; UPUnsupportedProblemTypeError for anything else."""
    return _FromUp(problem).translate()


# ---------------------------------------------------------------- the engines


def _kind(planner) -> ProblemKind:
    """The UP problems `planner` solves: every classical one (tgc compiles away for it what it
    does not read), costs where it reads them; none where it cannot run here, needs a model of
    `tgc train` (UP passes none) or picks its own objects (UP problems declare no SCRUB
    relations); flat types only where a UP engine under it takes no others."""
    kind = ProblemKind(version=2)
    if planner.unavailable() is not None or planner.needs_model or planner.chooses_objects:
        return kind
    kind.set_problem_class("ACTION_BASED")
    kind.set_typing("FLAT_TYPING")
    if not planner.flat_types_only:
        kind.set_typing("HIERARCHICAL_TYPING")
    for feature in CLASSICAL_CONDITIONS:
        kind.set_conditions_kind(feature)
    for feature in CLASSICAL_EFFECTS:
        kind.set_effects_kind(feature)
    kind.set_quality_metrics("PLAN_LENGTH")
    if planner.cost_aware:
        kind.set_quality_metrics("ACTIONS_COST")
        kind.set_actions_cost_kind("STATIC_FLUENTS_IN_ACTIONS_COST")
        kind.set_actions_cost_kind("INT_NUMBERS_IN_ACTIONS_COST")
        # as UP's PDDL reader makes costs: real-typed static fluents, undefined where no road is
        # (an undefined cost makes the instance inapplicable); each value must be whole
        kind.set_actions_cost_kind("REAL_NUMBERS_IN_ACTIONS_COST")
        kind.set_initial_state("UNDEFINED_INITIAL_NUMERIC")
    return kind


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

    @classmethod
    def supported_kind(cls) -> ProblemKind:
        return _kind(PLANNERS[cls.planner_name])

    @classmethod
    def supports(cls, problem_kind: ProblemKind) -> bool:
        return problem_kind <= cls.supported_kind()

    @classmethod
    def satisfies(cls, optimality_guarantee) -> bool:
        return PLANNERS[cls.planner_name].optimal

    @staticmethod
    def get_credits(**kwargs) -> Credits:
        return Credits("tgc", "the tgc developers", "", "", "MIT", "tgc's planners as UP engines", "")

    def _solve(self, problem, heuristic=None, timeout=None, output_stream=None) -> PlanGenerationResult:
        from tgc.planning import plan

        translation = _FromUp(problem)
        domain, tgc_problem = translation.translate()
        try:
            report = plan(domain, tgc_problem, self.planner_name, timeout, self.memory_mb)
        except TgcError as error:
            return self._result(problem, translation, None, [LogMessage(LogLevel.ERROR, str(error))])
        return self._result(problem, translation, report, [])

    def _result(self, problem, translation: _FromUp, report, logs: list) -> PlanGenerationResult:
        """UP's result of a tgc report: the plan as UP action instances, checked by UP's own
        validator; the planner's notes and output tail as log messages."""
        if report is None:
            return PlanGenerationResult(PlanGenerationResultStatus.INTERNAL_ERROR, None, self.name, log_messages=logs)
        logs.append(LogMessage(LogLevel.INFO, f"{self.planner_name}: {report.status} in {report.wall_seconds:.2f} s"))
        if report.message:
            level = LogLevel.INFO if report.status == "solved" else LogLevel.ERROR
            logs.append(LogMessage(level, report.message))
        if report.status != "solved":
            return PlanGenerationResult(STATUS[report.status], None, self.name, log_messages=logs)
        up_plan = translation.plan(report.plan)
        verdict = _up_validation(problem, up_plan)
        if verdict is not None:
            logs.append(LogMessage(LogLevel.ERROR, f"UP's validator rejects the plan tgc validated: {verdict}"))
            return PlanGenerationResult(PlanGenerationResultStatus.INTERNAL_ERROR, None, self.name, log_messages=logs)
        status = PlanGenerationResultStatus.SOLVED_SATISFICING
        if PLANNERS[self.planner_name].optimal and problem.quality_metrics:
            status = PlanGenerationResultStatus.SOLVED_OPTIMALLY
        return PlanGenerationResult(status, up_plan, self.name, log_messages=logs)


def _up_validation(problem, up_plan) -> str | None:
    """None where UP's sequential plan validator accepts the plan, else why not."""
    from unified_planning.engines.plan_validator import SequentialPlanValidator

    validator = SequentialPlanValidator()
    validator.skip_checks = True  # it accepts any classical problem tgc accepted
    result = validator.validate(problem, up_plan)
    if result.status.name == "VALID":
        return None
    return "; ".join(str(m.message) for m in result.log_messages) or result.status.name


class TgcAnytimePlanner(TgcPlanner, AnytimePlannerMixin):
    """An anytime planner of tgc (fd-lama, the portfolio): each plan its searches write, as they
    write it; the final result is the best."""

    def __init__(self, **options):
        TgcPlanner.__init__(self, **options)
        AnytimePlannerMixin.__init__(self)

    @staticmethod
    def ensures(anytime_guarantee) -> bool:
        return anytime_guarantee.name == "INCREASING_QUALITY"

    def _get_solutions(self, problem, timeout=None, output_stream=None):
        from tgc.planning import plan

        translation = _FromUp(problem)
        domain, tgc_problem = translation.translate()
        outcome: dict = {}
        with tempfile.TemporaryDirectory(prefix="tgc-anytime-") as tmp:
            work = Path(tmp)

            def run():
                try:
                    outcome["report"] = plan(
                        domain, tgc_problem, self.planner_name, timeout, self.memory_mb, workdir=work
                    )
                except TgcError as error:
                    outcome["error"] = error

            thread = threading.Thread(target=run, daemon=True)
            thread.start()
            watch = _Watch()
            while True:
                finished = not thread.is_alive()
                for result in self._new_plans(problem, translation, work, watch):
                    yield result
                if finished:
                    break
                time.sleep(0.05)
        logs = [LogMessage(LogLevel.ERROR, str(outcome["error"]))] if "error" in outcome else []
        yield self._result(problem, translation, outcome.get("report"), logs)

    def _new_plans(self, problem, translation: _FromUp, work: Path, watch: "_Watch"):
        """The plans the searches have written since the last look (a plan file is complete
        once its cost line is), each cheaper than the last one given and checked by UP's
        validator, as intermediate results; a portfolio's members write in folders below."""
        from tgc.errors import Source
        from tgc.validate import parse_plan

        numbered = lambda p: (str(p.parent), int(p.suffix[1:]) if p.suffix[1:].isdigit() else 0)  # noqa: E731
        for path in sorted(work.rglob("plan.*"), key=numbered):
            if path in watch.seen:
                continue
            try:
                text = path.read_text()
            except OSError:
                continue
            cost = re.search(r"; cost = (\d+)", text)
            if cost is None:
                continue
            watch.seen.add(path)
            if int(cost.group(1)) >= watch.best:
                continue
            up_plan = translation.plan([str(s) for s in parse_plan(Source(path.name, text))])
            if _up_validation(problem, up_plan) is None:
                watch.best = int(cost.group(1))
                yield PlanGenerationResult(PlanGenerationResultStatus.INTERMEDIATE, up_plan, self.name)


class _Watch:
    """What an anytime run's watcher has seen: the plan files read, the cost of the last plan given."""

    def __init__(self):
        self.seen: set[Path] = set()
        self.best = float("inf")


ENGINES = OrderedDict()
for _name, _planner in PLANNERS.items():
    _class_name = "Tgc_" + _name.replace("-", "_")
    _base = TgcAnytimePlanner if getattr(_planner, "anytime", False) else TgcPlanner
    globals()[_class_name] = type(_class_name, (_base,), {"planner_name": _name})
    ENGINES[f"tgc-{_name}"] = _class_name


def register(environment=None, prefer: bool = False) -> list[str]:
    """Add every tgc planner to UP's factory (`tgc-fd-lama-first`, ...); returns the names.
    With `prefer`, they go first in UP's preference list, so `OneshotPlanner(problem_kind=...)`
    picks a tgc planner wherever one supports the problem."""
    from unified_planning.shortcuts import get_environment

    factory = (environment or get_environment()).factory
    for engine_name, class_name in ENGINES.items():
        if engine_name not in factory.engines:
            factory.add_engine(engine_name, __name__, class_name)
    if prefer:
        names = list(ENGINES)
        factory.preference_list = names + [n for n in factory.preference_list if n not in names]
    return list(ENGINES)
