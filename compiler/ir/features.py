"""The features of PDDL a domain and problem use, by the names of PDDL's requirements.

One walk serves two readers: the PDDL writer's `:requirements` (what the text says, so an
`exists` under a `not` needs `:existential-preconditions`) and the planners' capabilities (what
the formulas mean once negation is pushed to the atoms, so that same `not exists` is a universal
condition, which is what decides whether Fast Downward's translator needs axioms for it).
Three features have no PDDL requirement: `FLUENT_DISJUNCTIONS`, a disjunction (or an existential)
over facts actions change, which tgc's grounder cannot fold into one case; `COMPLEX_GOALS`, a goal
with a quantifier or a disjunction, and `NEGATIVE_GOALS`, a goal literal that is negated, which
some planners read as if they were not there.
"""

from __future__ import annotations

from typing import Iterable

from tgc.ir import nodes as ir

FLUENT_DISJUNCTIONS = "fluent-disjunctions"
COMPLEX_GOALS = "complex-goals"
NEGATIVE_GOALS = "negative-goals"

FEATURES = {  # in the order :requirements lists them
    ":negative-preconditions": "negative conditions",
    ":disjunctive-preconditions": "disjunctive conditions",
    ":equality": "equality",
    ":existential-preconditions": "existential conditions",
    ":universal-preconditions": "universal conditions",
    ":conditional-effects": "conditional effects",
    ":derived-predicates": "derived predicates",
    ":action-costs": "action costs",
    FLUENT_DISJUNCTIONS: "disjunctions over facts that actions change",
    COMPLEX_GOALS: "goals that are not conjunctions of literals",
    NEGATIVE_GOALS: "negative goal literals",
}
ALL = frozenset(FEATURES)


def constructs(formulas: Iterable[ir.Formula], effects: list[ir.Effect], derived: bool, costs: bool) -> list[str]:
    """The features of FEATURES (but fluent disjunctions) that these formulas and effects use."""
    nodes = [n for f in formulas for n in ir.walk(f)]
    has = lambda *kinds: any(isinstance(n, kinds) for n in nodes)  # noqa: E731
    found = []
    if any(isinstance(n, ir.Not) and isinstance(n.operand, ir.Atom) for n in nodes):
        found.append(":negative-preconditions")
    if has(ir.Or, ir.Imply) or any(
        isinstance(n, ir.Not) and not isinstance(n.operand, (ir.Atom, ir.Equals)) for n in nodes
    ):
        found.append(":disjunctive-preconditions")
    if has(ir.Equals):
        found.append(":equality")
    if has(ir.Exists):
        found.append(":existential-preconditions")
    if has(ir.Forall):
        found.append(":universal-preconditions")
    if any(isinstance(e, (ir.When, ir.ForallEffect)) for e in effects):
        found.append(":conditional-effects")
    if derived:
        found.append(":derived-predicates")
    if costs:
        found.append(":action-costs")
    return found


def conditions(domain: ir.Domain, problem: ir.Problem | None = None) -> tuple[list[ir.Formula], list[ir.Effect]]:
    """Every condition of the domain (preconditions, derived bodies, effect conditions, and the
    problem's goal) and every effect."""
    effects = list(ir.walk_effects(e for a in domain.actions for e in a.effects))
    formulas = [a.precondition for a in domain.actions] + [d.body for d in domain.derived]
    formulas += [e.condition for e in effects if isinstance(e, ir.When)]
    if problem is not None:
        formulas.append(problem.goal)
    return formulas, effects


def features(domain: ir.Domain, problem: ir.Problem | None = None) -> frozenset[str]:
    """What planning this problem asks of a planner: the constructs of its formulas in negation
    normal form, costs where the problem minimises them, and fluent disjunctions."""
    from tgc.errors import TgcError
    from tgc.passes.inline_derived import inline_derived
    from tgc.passes.positive import nnf

    fluents = fluent_predicates(domain)
    try:  # derived predicates used where they are used: `not busy(r)` over `exists ...` is universal
        inlined, inlined_problem = inline_derived(domain, problem)
    except TgcError:  # recursive: no inlining says what they mean
        inlined, inlined_problem = domain, problem
    formulas, effects = conditions(inlined, inlined_problem)
    normal = [nnf(f) for f in formulas]
    costs = ir.judged_by_cost(domain, problem) if problem is not None else domain.has_costs
    found = set(constructs(normal, effects, bool(domain.derived), costs))
    if _fluent_disjunction(normal, fluents):
        found.add(FLUENT_DISJUNCTIONS)
    if problem is not None and any(isinstance(n, (ir.Or, ir.Exists, ir.Forall)) for n in ir.walk(normal[-1])):
        found.add(COMPLEX_GOALS)
    if problem is not None and any(isinstance(n, ir.Not) for n in ir.walk(normal[-1])):
        found.add(NEGATIVE_GOALS)
    return frozenset(found)


def fluent_predicates(domain: ir.Domain) -> set[str]:
    """The predicates some action changes, and the derived ones (which may follow them)."""
    changed = {
        e.atom.predicate
        for e in ir.walk_effects(e for a in domain.actions for e in a.effects)
        if isinstance(e, ir.Literal)
    }
    return changed | {d.predicate.name for d in domain.derived}


def _fluent_disjunction(formulas: list[ir.Formula], fluents: set[str]) -> bool:
    for f in formulas:
        for node in ir.walk(f):
            if isinstance(node, (ir.Or, ir.Exists)) and any(
                isinstance(n, ir.Atom) and n.predicate in fluents for n in ir.walk(node)
            ):
                return True
    return False


def describe(names: Iterable[str]) -> str:
    """The features, as a reader says them: 'derived predicates and conditional effects'."""
    said = [FEATURES[n] for n in FEATURES if n in set(names)]
    return " and ".join(said) if len(said) < 3 else ", ".join(said[:-1]) + " and " + said[-1]
