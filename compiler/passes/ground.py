"""Grounding: an IR problem → ground actions over ground fluents, by relaxed reachability.

The fluents are the atoms of predicates that some effect changes; every other predicate is
static and folded away (a static precondition is decided while grounding and never reaches
the result). An action is instantiated where its positive preconditions can hold in the
delete relaxation: a fixpoint over the atoms reachable so far, joining each action's
precondition atoms against indexes of the static and reachable facts (static atoms first, most
bound first). Fluents, actions and their literals come out sorted, so every consumer (the SAT
encodings above all) is deterministic. Preconditions, goals and effect conditions must ground to
conjunctions of literals once static parts are folded; quantifiers expand over the objects.
Fluents no ground action changes are folded too, into their initial value.
"""

from __future__ import annotations

import itertools
from collections import defaultdict
from dataclasses import dataclass

from tgc import ir
from tgc.errors import TgcError
from tgc.passes.inline_derived import inline_derived

Atom = tuple[str, ...]  # (predicate, arg, ...)


@dataclass(frozen=True)
class Conditional:
    """A conditional effect: `add` and `delete` happen where the condition holds before."""

    when: tuple[int, ...]
    when_false: tuple[int, ...]
    add: tuple[int, ...]
    delete: tuple[int, ...]


@dataclass(frozen=True)
class GroundAction:
    name: str
    args: tuple[str, ...]
    pre: tuple[int, ...]  # fluents that must be true
    pre_false: tuple[int, ...]  # fluents that must be false
    add: tuple[int, ...]
    delete: tuple[int, ...]  # PDDL semantics: an atom both added and deleted ends up true
    conditional: tuple[Conditional, ...] = ()

    def __str__(self) -> str:
        return "(" + " ".join((self.name, *self.args)) + ")"


@dataclass(frozen=True)
class GroundProblem:
    fluents: tuple[Atom, ...]
    actions: tuple[GroundAction, ...]
    init: frozenset[int]  # the fluents true initially
    goal: tuple[int, ...]
    goal_false: tuple[int, ...]
    goal_reachable: bool  # False: some goal atom is not even relaxed-reachable


class _Unsupported(Exception):
    pass


class _Grounder:
    def __init__(self, domain: ir.Domain, problem: ir.Problem):
        self.domain, self.problem = inline_derived(domain, problem)
        types = ir.TypeHierarchy(self.domain)
        objects = (*self.domain.constants, *self.problem.objects)
        self.of_type: dict[str, list[str]] = defaultdict(list)
        for o in sorted(objects, key=lambda o: o.name):
            for t in {o.type, *types.ancestors(o.type)}:
                self.of_type[t].append(o.name)
        self.fluent_predicates = {
            e.atom.predicate
            for a in self.domain.actions
            for e in ir.walk_effects(a.effects)
            if isinstance(e, ir.Literal)
        }
        self.static: set[Atom] = set()
        self.reached: set[Atom] = set()
        for fact in self.problem.init:
            atom = (fact.predicate, *(t.name for t in fact.args))
            (self.reached if fact.predicate in self.fluent_predicates else self.static).add(atom)
        self.init = set(self.reached)
        self._indexes: dict[tuple, dict] = {}

    # ----------------------------------------------------------------- joins

    def _index(self, predicate: str, positions: tuple[int, ...]) -> dict[tuple, list[Atom]]:
        """Facts of `predicate` by the values at `positions` (rebuilt as reached facts grow)."""
        facts = self.reached if predicate in self.fluent_predicates else self.static
        key = (predicate, positions)
        cached = self._indexes.get(key)
        if cached is not None and cached[0] == len(facts):
            return cached[1]
        index: dict[tuple, list[Atom]] = defaultdict(list)
        for fact in facts:
            if fact[0] == predicate:
                index[tuple(fact[1 + p] for p in positions)].append(fact)
        self._indexes[key] = (len(facts), index)
        return index

    def _join_order(self, action: ir.Action) -> list[ir.Atom]:
        """The action's top-level positive precondition atoms, static first, most bound next."""
        atoms = [c for c in _conjuncts(action.precondition) if isinstance(c, ir.Atom)]
        order, bound = [], set()
        while atoms:
            best = max(
                atoms,
                key=lambda a: (
                    a.predicate not in self.fluent_predicates,
                    sum(isinstance(t, ir.Variable) and t.name in bound for t in a.args),
                ),
            )
            atoms.remove(best)
            order.append(best)
            bound |= {t.name for t in best.args if isinstance(t, ir.Variable)}
        return order

    def bindings(self, action: ir.Action, order: list[ir.Atom]):
        """Every parameter binding whose join atoms hold (statics, or reached so far)."""
        types = {p.name: p.type for p in action.parameters}
        allowed = {name: set(self.of_type.get(t, ())) for name, t in types.items()}

        def extend(i: int, binding: dict[str, str]):
            if i == len(order):
                free = [p.name for p in action.parameters if p.name not in binding]
                for values in itertools.product(*(self.of_type.get(types[n], ()) for n in free)):
                    yield {**binding, **dict(zip(free, values))}
                return
            atom = order[i]
            positions = tuple(j for j, t in enumerate(atom.args) if not isinstance(t, ir.Variable) or t.name in binding)
            key = tuple(
                binding[t.name] if isinstance(t, ir.Variable) else t.name for t in (atom.args[j] for j in positions)
            )
            for fact in self._index(atom.predicate, positions).get(key, ()):
                new = dict(binding)
                for term, value in zip(atom.args, fact[1:]):
                    if isinstance(term, ir.Variable):
                        if new.setdefault(term.name, value) != value or value not in allowed.get(term.name, ()):
                            break
                else:
                    yield from extend(i + 1, new)

        yield from extend(0, {})

    # ------------------------------------------------------------- formulas

    def literals(self, f: ir.Formula, binding: dict[str, str], relaxed: bool) -> list[tuple[Atom, bool]] | None:
        """`f` under `binding` as a conjunction of fluent literals (None: false). Relaxed: only
        whether it can hold in the delete relaxation (negative fluent literals ignored)."""
        value = lambda t: binding[t.name] if isinstance(t, ir.Variable) else t.name
        if isinstance(f, ir.Atom):
            atom = (f.predicate, *(value(t) for t in f.args))
            if f.predicate not in self.fluent_predicates:
                return [] if atom in self.static else None
            return [(atom, True)] if not relaxed or atom in self.reached else None
        if isinstance(f, ir.Equals):
            return [] if value(f.left) == value(f.right) else None
        if isinstance(f, ir.Not):
            inner = f.operand
            if isinstance(inner, (ir.Atom, ir.Equals)):
                positive = self.literals(inner, binding, False)
                if isinstance(inner, ir.Equals) or inner.predicate not in self.fluent_predicates:
                    return None if positive is not None else []
                return [] if relaxed else [(positive[0][0], False)]
            return self.literals(_push_not(inner), binding, relaxed)
        if isinstance(f, (ir.And, ir.Forall)):
            parts = [(o, binding) for o in f.operands] if isinstance(f, ir.And) else self._expand(f, binding)
            result: list[tuple[Atom, bool]] = []
            for part, inner in parts:
                got = self.literals(part, inner, relaxed)
                if got is None:
                    return None
                result += got
            return result
        if isinstance(f, (ir.Or, ir.Exists, ir.Imply)):
            if isinstance(f, ir.Imply):
                options = [(ir.Not(f.condition), binding), (f.consequence, binding)]
            elif isinstance(f, ir.Or):
                options = [(o, binding) for o in f.operands]
            else:
                options = self._expand(f, binding)
            alive = [got for part, b in options if (got := self.literals(part, b, relaxed)) is not None]
            if not alive:
                return None
            if any(not got for got in alive) or relaxed:
                return [] if any(not got for got in alive) else min(alive, key=len)
            if len(alive) > 1:
                raise _Unsupported(f)
            return alive[0]
        raise TypeError(f"not a formula: {f!r}")

    def _expand(self, f: ir.Exists | ir.Forall, binding: dict[str, str]):
        names = [v.name for v in f.variables]
        domains = [self.of_type.get(v.type, ()) for v in f.variables]
        return [(f.body, {**binding, **dict(zip(names, values))}) for values in itertools.product(*domains)]

    def effects(self, effects, binding: dict[str, str], relaxed: bool, condition=()) -> list[tuple]:
        """(condition literals, adds, deletes) per effect group, the unconditional one first;
        groups whose condition cannot hold are left out."""
        groups = [(list(condition), [], [])]
        for effect in effects:
            if isinstance(effect, ir.Literal):
                atom = (effect.atom.predicate, *(binding.get(t.name, t.name) for t in effect.atom.args))
                groups[0][2 if effect.negated else 1].append(atom)
            elif isinstance(effect, ir.ForallEffect):
                for _, inner in self._expand(ir.Forall(effect.variables, ir.TRUE), binding):
                    more = self.effects(effect.effects, inner, relaxed, condition)
                    groups[0][1].extend(more[0][1])
                    groups[0][2].extend(more[0][2])
                    groups += more[1:]
            else:
                when = self.literals(effect.condition, binding, relaxed)
                if when is not None:
                    more = self.effects(effect.effects, binding, relaxed, [*condition, *when])
                    groups += [g for g in more if g[1] or g[2]]
        return groups

    # ------------------------------------------------------------- the pass

    def reach(self) -> None:
        orders = {a.name: self._join_order(a) for a in self.domain.actions}
        needs = {
            a.name: {f.predicate for f in ir.walk(a.precondition) if isinstance(f, ir.Atom)} & self.fluent_predicates
            for a in self.domain.actions
        }
        first, changed = True, set(self.fluent_predicates)
        while changed:
            before = len(self.reached)
            grown: set[str] = set()
            for action in self.domain.actions:
                if not first and not needs[action.name] & changed:
                    continue
                new = []
                for binding in self.bindings(action, orders[action.name]):
                    if self.literals(action.precondition, binding, relaxed=True) is not None:
                        for _, adds, _ in self.effects(action.effects, binding, relaxed=True):
                            new += (a for a in adds if a not in self.reached)
                self.reached.update(new)
                grown |= {a[0] for a in new}
            first, changed = False, grown if len(self.reached) > before else set()

    def ground(self) -> GroundProblem:
        try:
            self.reach()
            raw = list(self._instances())
            goal = self.literals(self.problem.goal, {}, relaxed=False)
        except _Unsupported as unsupported:
            node = unsupported.args[0]
            raise TgcError(
                "the grounder needs preconditions and goals that are conjunctions of literals once static "
                "facts are folded, and effects without conditions",
                getattr(node, "span", None),
                hint="a disjunction over fluents or a conditional effect: split the action into one per case",
            ) from None
        while True:  # fold the fluents no action changes: they keep their initial value
            changing = {atom for instance in raw for _, _, add, delete in instance[2:] for atom in add | delete}
            folded = [a for a in (self._fold(r, changing) for r in raw) if a is not None]
            if len(folded) == len(raw):
                break
            raw = folded
        fluents = tuple(sorted(changing))
        number = {atom: i for i, atom in enumerate(fluents)}
        numbered = lambda atoms: tuple(sorted(number[a] for a in atoms))
        if goal is not None:  # else false in every state
            goal = ({a for a, v in goal if v}, {a for a, v in goal if not v}, set(), set())
            goal = self._fold(("goal", (), goal), changing)
        actions = [
            GroundAction(
                name,
                args,
                *(numbered(part) for part in main),
                tuple(Conditional(*(numbered(part) for part in c)) for c in conditional),
            )
            for name, args, main, *conditional in folded
            if main[2] - main[0] or main[3] or conditional  # else it changes nothing
        ]
        return GroundProblem(
            fluents,
            tuple(sorted(actions, key=lambda a: (a.name, a.args))),
            frozenset(number[a] for a in self.init if a in number),
            numbered(goal[2][0]) if goal else (),
            numbered(goal[2][1]) if goal else (),
            goal is not None,
        )

    def _instances(self):
        """(name, args, main, conditional...) of every relaxed-reachable instance, each effect
        group a (when, when_false, add, delete) of atom sets: main's `when` is the precondition."""
        for action in sorted(self.domain.actions, key=lambda a: a.name):
            for binding in self.bindings(action, self._join_order(action)):
                pre = self.literals(action.precondition, binding, relaxed=False)
                if pre is None or any(positive and atom not in self.reached for atom, positive in pre):
                    continue
                groups = self.effects(action.effects, binding, relaxed=False)
                parts = []
                for condition, adds, deletes in [(pre, *groups[0][1:]), *groups[1:]]:
                    add = set(adds)
                    parts.append(
                        (
                            {a for a, positive in condition if positive},
                            {a for a, positive in condition if not positive and a in self.reached},  # else false
                            add,
                            {a for a in deletes if a in self.reached} - add,  # add wins, as in PDDL
                        )
                    )
                yield (action.name, tuple(binding[p.name] for p in action.parameters), *parts)

    def _fold(self, instance, changing: set[Atom]):
        """`instance` with literals over unchanging fluents decided by the initial state: None
        where its precondition is false there, conditional effects that cannot fire dropped and
        those that always fire merged into the main one."""
        name, args, *groups = instance
        decided = []
        for when, when_false, add, delete in groups:
            if any(a not in self.init for a in when - changing) or any(a in self.init for a in when_false - changing):
                if not decided:
                    return None
                continue
            decided.append((when & changing, when_false & changing, add, delete))
        main, conditional = decided[0], []
        for group in decided[1:]:
            if group[0] or group[1]:
                conditional.append(group)
            else:  # always fires: one more unconditional effect
                main = (main[0], main[1], main[2] | group[2], (main[3] | group[3]) - (main[2] | group[2]))
        return (name, args, main, *conditional)


def _conjuncts(f: ir.Formula) -> list[ir.Formula]:
    return [c for part in f.operands for c in _conjuncts(part)] if isinstance(f, ir.And) else [f]


def _push_not(f: ir.Formula) -> ir.Formula:
    """¬f one level down (De Morgan, quantifier duality, double negation)."""
    if isinstance(f, ir.Not):
        return f.operand
    if isinstance(f, ir.And):
        return ir.Or(tuple(ir.Not(o) for o in f.operands))
    if isinstance(f, ir.Or):
        return ir.And(tuple(ir.Not(o) for o in f.operands))
    if isinstance(f, ir.Imply):
        return ir.And((f.condition, ir.Not(f.consequence)))
    if isinstance(f, ir.Exists):
        return ir.Forall(f.variables, ir.Not(f.body))
    if isinstance(f, ir.Forall):
        return ir.Exists(f.variables, ir.Not(f.body))
    raise TypeError(f"not a formula: {f!r}")


def ground(domain: ir.Domain, problem: ir.Problem) -> GroundProblem:
    """The reachable ground actions and fluents of `problem` (see the module docstring)."""
    return _Grounder(domain, problem).ground()
