"""The typed IR every frontend builds and every pass and backend reads.

Small frozen dataclasses, compared structurally; spans are kept for error messages but left
out of equality so a PDDL → IR → PDDL → IR round trip compares equal. Names are lower case
(PDDL is case-insensitive); variables are stored without the leading `?`.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Callable, Iterable, Iterator, Union

from tgc.errors import Span

OBJECT = "object"


def _span() -> Span | None:
    return field(default=None, compare=False, repr=False)


# ---------------------------------------------------------------- terms


@dataclass(frozen=True)
class Variable:
    """A parameter of an action, predicate or quantifier (`?x` in PDDL)."""

    name: str
    span: Span | None = _span()


@dataclass(frozen=True)
class Constant:
    """A domain constant or problem object used as an argument."""

    name: str
    span: Span | None = _span()


Term = Union[Variable, Constant]


@dataclass(frozen=True)
class TypedName:
    """A declared name with its type: a parameter, an object or a constant."""

    name: str
    type: str = OBJECT
    span: Span | None = _span()
    type_span: Span | None = _span()


# ---------------------------------------------------------------- formulas


@dataclass(frozen=True)
class Atom:
    predicate: str
    args: tuple[Term, ...] = ()
    span: Span | None = _span()


@dataclass(frozen=True)
class Equals:
    left: Term
    right: Term
    span: Span | None = _span()


@dataclass(frozen=True)
class Not:
    operand: "Formula"
    span: Span | None = _span()


@dataclass(frozen=True)
class And:
    operands: tuple["Formula", ...]
    span: Span | None = _span()


@dataclass(frozen=True)
class Or:
    operands: tuple["Formula", ...]
    span: Span | None = _span()


@dataclass(frozen=True)
class Imply:
    condition: "Formula"
    consequence: "Formula"
    span: Span | None = _span()


@dataclass(frozen=True)
class Exists:
    variables: tuple[TypedName, ...]
    body: "Formula"
    span: Span | None = _span()


@dataclass(frozen=True)
class Forall:
    variables: tuple[TypedName, ...]
    body: "Formula"
    span: Span | None = _span()


Formula = Union[Atom, Equals, Not, And, Or, Imply, Exists, Forall]
TRUE = And(())
FALSE = Or(())


def combine(kind: type, parts: list, span: Span | None = None) -> Formula:
    """`kind` (And or Or) of `parts`, nested ones of the same kind merged in, one part unwrapped.

    Every frontend builds conjunctions and disjunctions through this, so the same formula
    always has the same IR whichever way it was written.
    """
    flat: list = []
    for part in parts:
        flat.extend(part.operands if isinstance(part, kind) else (part,))
    if len(flat) == 1:
        return flat[0]
    return kind(tuple(flat), span)


# ---------------------------------------------------------------- effects


@dataclass(frozen=True)
class Literal:
    """Make an atom true (`negated=False`) or false (`negated=True`)."""

    atom: Atom
    negated: bool = False
    span: Span | None = _span()


@dataclass(frozen=True)
class When:
    """Conditional effect: `effects` happen only where `condition` holds before the action."""

    condition: Formula
    effects: tuple["Effect", ...]
    span: Span | None = _span()


@dataclass(frozen=True)
class ForallEffect:
    variables: tuple[TypedName, ...]
    effects: tuple["Effect", ...]
    span: Span | None = _span()


Effect = Union[Literal, When, ForallEffect]


# ---------------------------------------------------------------- action costs


TOTAL_COST = "total-cost"


@dataclass(frozen=True)
class FunctionTerm:
    """The value of a static numeric function, `(road-length ?from ?to)` in PDDL: an action's
    cost where it is not a number (PDDL's :action-costs allows exactly these two)."""

    function: str
    args: tuple[Term, ...] = ()
    span: Span | None = _span()


Cost = Union[int, FunctionTerm]


# ---------------------------------------------------------------- declarations


@dataclass(frozen=True)
class Type:
    name: str
    parent: str | None = OBJECT
    span: Span | None = _span()


@dataclass(frozen=True)
class Predicate:
    name: str
    parameters: tuple[TypedName, ...] = ()
    span: Span | None = _span()

    @property
    def arity(self) -> int:
        return len(self.parameters)


@dataclass(frozen=True)
class Action:
    name: str
    parameters: tuple[TypedName, ...]
    precondition: Formula
    effects: tuple[Effect, ...]
    span: Span | None = _span()
    cost: Cost | None = None  # `(increase (total-cost) cost)`; None: the action costs nothing


@dataclass(frozen=True)
class DerivedPredicate:
    """An axiom: `predicate(parameters)` holds exactly where `body` holds."""

    predicate: Predicate
    body: Formula
    span: Span | None = _span()


@dataclass(frozen=True)
class ObjectRule:
    """Objects of `type` in a problem bound to a scene: the scene's entities of `kind`, the fixed
    `names`, or one class object per class of the knowledge base's `vocabulary` ('items' or
    'receptacles')."""

    type: str
    kind: str | None = None
    names: tuple[str, ...] = ()
    vocabulary: str | None = None
    span: Span | None = _span()


@dataclass(frozen=True)
class FactRule:
    """`head` holds initially for every binding of its variables that satisfies `body`, a formula
    over the scene's relations (tgc.scenes.model.SCENE_RELATIONS)."""

    head: Atom
    body: Formula
    span: Span | None = _span()


@dataclass(frozen=True)
class SceneInput:
    """What the task chooses of a scene. One entity of `kind` (the agent's start place): a
    constant in fact bodies, by default the first that satisfies `where`. Or, with `parameters`,
    a set of tuples that satisfy `where` (which doors are locked, where each key lies): a relation
    of that name in fact bodies, by default empty, or with `each`, one tuple per value of that
    parameter (the first that fits). A sampler draws them at random."""

    name: str
    kind: str = ""
    where: Formula = TRUE
    span: Span | None = _span()
    parameters: tuple[TypedName, ...] = ()
    each: str | None = None

    @property
    def is_set(self) -> bool:
        return bool(self.parameters)


@dataclass(frozen=True)
class SceneBinding:
    """How a scene graph becomes a problem's objects and initial facts, declared in the spec."""

    inputs: tuple[SceneInput, ...] = ()
    objects: tuple[ObjectRule, ...] = ()
    facts: tuple[FactRule, ...] = ()


@dataclass(frozen=True)
class ScrubRelations:
    """What SCRUB may rely on, declared in the spec rather than hard-coded to Taskography's names:
    types whose objects every plan may need (`keep`); binary predicates p(x, y) along which a
    kept x keeps y, its ancestor (`follow`), or a kept y keeps x, e.g. a room its door place
    (`follow_back`); the room graph's predicates (`connectivity`); and p(instance, class)
    relations whose classes may stand for one instance each (`instances`, lifted goals); and the
    SCRUB modes that keep a plan wherever the full problem has one (`complete`), so that no plan
    after them proves there is none (otherwise tgc plans the full problem to know), and those that
    keep an optimal plan of it (`optimal`: the scrubbed problem's optimum is the full one's, which
    `tgc plan --bound` reads on the smaller problem)."""

    keep: tuple[str, ...] = ()
    follow: tuple[str, ...] = ()
    follow_back: tuple[str, ...] = ()
    connectivity: tuple[str, ...] = ()
    instances: tuple[str, ...] = ()
    complete: tuple[str, ...] = ()
    optimal: tuple[str, ...] = ()


@dataclass(frozen=True)
class Domain:
    """A planning domain, from a spec or a PDDL file: its types, constants, predicates, actions
    and derived predicates, and the spec's `scene:` binding and `scrub:` relations where it has
    them (outside equality: two domains that plan alike compare equal)."""

    name: str
    types: tuple[Type, ...] = ()
    constants: tuple[TypedName, ...] = ()
    predicates: tuple[Predicate, ...] = ()
    actions: tuple[Action, ...] = ()
    derived: tuple[DerivedPredicate, ...] = ()
    span: Span | None = _span()
    scene: SceneBinding | None = field(default=None, compare=False, repr=False)
    relations: ScrubRelations | None = field(default=None, compare=False, repr=False)
    functions: tuple[Predicate, ...] = ()  # static numeric functions that costs may name

    @property
    def has_costs(self) -> bool:
        """Some action has a cost (the domain uses PDDL's :action-costs)."""
        return any(a.cost is not None for a in self.actions)

    def function(self, name: str) -> Predicate | None:
        return next((f for f in self.functions if f.name == name), None)

    def predicate(self, name: str) -> Predicate | None:
        for predicate in self.predicates:
            if predicate.name == name:
                return predicate
        for axiom in self.derived:
            if axiom.predicate.name == name:
                return axiom.predicate
        return None

    def action(self, name: str) -> Action | None:
        return next((a for a in self.actions if a.name == name), None)


@dataclass(frozen=True)
class Problem:
    """A problem of a domain: its objects, initial facts (closed world: what is not listed is
    false) and goal, and whether it minimises total cost."""

    name: str
    domain_name: str
    objects: tuple[TypedName, ...] = ()
    init: tuple[Atom, ...] = ()
    goal: Formula = TRUE
    span: Span | None = _span()
    metric: bool = False  # `(:metric minimize (total-cost))`: plans are judged by cost, not length
    function_values: tuple[tuple[FunctionTerm, int], ...] = ()  # `(= (road-length a b) 5)`
    comment: str = field(default="", compare=False)  # lines the PDDL file opens with (`; ...`)


def judged_by_cost(domain: Domain, problem: Problem) -> bool:
    """The problem minimises total-cost and its domain has costs; else plans are judged by
    their length (a metric over a domain without costs would make every plan cost 0)."""
    return problem.metric and domain.has_costs


def cost_values(problem: Problem) -> dict[tuple[str, ...], int]:
    """The problem's function values by ground term (function, arg, ...)."""
    return {(term.function, *(a.name for a in term.args)): value for term, value in problem.function_values}


def action_cost(action: Action, binding: dict[str, str], values: dict[tuple[str, ...], int]) -> int | None:
    """What one instance of `action` costs (0 without a cost); None where its cost function has
    no value for these arguments, which in PDDL makes the instance inapplicable."""
    if action.cost is None:
        return 0
    if isinstance(action.cost, int):
        return action.cost
    key = (action.cost.function, *(binding[a.name] if isinstance(a, Variable) else a.name for a in action.cost.args))
    return values.get(key)


# ---------------------------------------------------------------- traversal


def subformulas(f: Formula) -> tuple[Formula, ...]:
    """The direct operands of a formula node."""
    if isinstance(f, Not):
        return (f.operand,)
    if isinstance(f, (And, Or)):
        return f.operands
    if isinstance(f, Imply):
        return (f.condition, f.consequence)
    if isinstance(f, (Exists, Forall)):
        return (f.body,)
    return ()


def walk(f: Formula) -> Iterator[Formula]:
    """`f` and every formula inside it, outermost first."""
    yield f
    for sub in subformulas(f):
        yield from walk(sub)


def map_leaves(f: Formula, change: Callable[[Formula], Formula]) -> Formula:
    """`f` with every atom and equality replaced by what `change` makes of it."""
    if isinstance(f, (Atom, Equals)):
        return change(f)
    if isinstance(f, Not):
        return replace(f, operand=map_leaves(f.operand, change))
    if isinstance(f, (And, Or)):
        return replace(f, operands=tuple(map_leaves(o, change) for o in f.operands))
    if isinstance(f, Imply):
        return replace(f, condition=map_leaves(f.condition, change), consequence=map_leaves(f.consequence, change))
    if isinstance(f, (Exists, Forall)):
        return replace(f, body=map_leaves(f.body, change))
    return f


def map_terms(f: Formula, change: Callable[[Term], Term], bound: frozenset[str] = frozenset()) -> Formula:
    """`f` with every term replaced by `change(term)`, but variables a quantifier inside binds."""

    def term(t: Term) -> Term:
        return t if isinstance(t, Variable) and t.name in bound else change(t)

    if isinstance(f, Atom):
        return replace(f, args=tuple(map(term, f.args)))
    if isinstance(f, Equals):
        return replace(f, left=term(f.left), right=term(f.right))
    if isinstance(f, (Exists, Forall)):
        return replace(f, body=map_terms(f.body, change, bound | {v.name for v in f.variables}))
    if isinstance(f, Not):
        return replace(f, operand=map_terms(f.operand, change, bound))
    if isinstance(f, (And, Or)):
        return replace(f, operands=tuple(map_terms(o, change, bound) for o in f.operands))
    if isinstance(f, Imply):
        return replace(
            f, condition=map_terms(f.condition, change, bound), consequence=map_terms(f.consequence, change, bound)
        )
    return f


def simplified(f: Formula) -> Formula:
    """`f` with TRUE and FALSE folded away (`(imply (and) (and))` is TRUE): some readers
    (LAPKT's) assume a negation or an implication has a compound part. Quantifiers stay (over
    an empty type, `exists` of TRUE is false)."""
    if isinstance(f, (Atom, Equals)):
        return f
    if isinstance(f, Not):
        inner = simplified(f.operand)
        return FALSE if inner == TRUE else TRUE if inner == FALSE else replace(f, operand=inner)
    if isinstance(f, (And, Or)):
        unit, zero = (TRUE, FALSE) if isinstance(f, And) else (FALSE, TRUE)
        parts = [p for p in map(simplified, f.operands) if p != unit]
        return zero if zero in parts else combine(type(f), parts, f.span)
    if isinstance(f, Imply):
        condition, consequence = simplified(f.condition), simplified(f.consequence)
        if condition == FALSE or consequence == TRUE:
            return TRUE
        if condition == TRUE:
            return consequence
        return (
            simplified(Not(condition))
            if consequence == FALSE
            else replace(f, condition=condition, consequence=consequence)
        )
    if isinstance(f, (Exists, Forall)):
        return replace(f, body=simplified(f.body))
    return f


def walk_effects(effects: Iterable[Effect]) -> Iterator[Effect]:
    """Every effect, conditional and universal ones' inner effects included."""
    for e in effects:
        yield e
        if isinstance(e, (When, ForallEffect)):
            yield from walk_effects(e.effects)
