"""Grounding: an IR problem → ground actions over ground fluents, by relaxed reachability.

The fluents are the atoms of predicates that some effect changes; every other predicate is
static and folded away (a static precondition is decided while grounding and never reaches
the result). An action is instantiated where its positive preconditions can hold in the
delete relaxation: a fixpoint over the atoms reachable so far, joining each action's
precondition atoms against indexes of the static and reachable facts (next the atom with the
fewest facts per key), semi-naively (after the first round, only bindings that use a fact new in
the round before are joined). Fluents, actions and their literals come out sorted, so every consumer (the SAT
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
    cost: int = 1  # the action's cost where the problem minimises total-cost, else 1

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
    metric: bool = False  # costs are the actions' own (the problem minimises total-cost)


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
        self.of_type_set = {t: frozenset(names) for t, names in self.of_type.items()}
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
        self._plans: dict[tuple, tuple] = {}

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

    def _join_plan(
        self, action: ir.Action, atoms: list[ir.Atom], bound: frozenset[str]
    ) -> tuple[list[tuple], list[str]]:
        """`atoms` in join order, each with the positions bound when it is reached and the
        variables it binds (next, the atom with the smallest mean number of facts per key), and
        the parameters no atom binds."""
        plan, bound, atoms = [], set(bound), list(atoms)

        def positions(a: ir.Atom) -> tuple[int, ...]:
            return tuple(j for j, t in enumerate(a.args) if not isinstance(t, ir.Variable) or t.name in bound)

        def mean(a: ir.Atom) -> float:
            index = self._index(a.predicate, positions(a))
            return sum(map(len, index.values())) / max(1, len(index))

        while atoms:
            atom = min(atoms, key=mean)
            atoms.remove(atom)
            keys = [(isinstance(atom.args[j], ir.Variable), atom.args[j].name) for j in positions(atom)]
            binds = [(j, t.name) for j, t in enumerate(atom.args) if j not in positions(atom)]
            plan.append((atom.predicate, positions(atom), keys, binds))
            bound |= {name for _, name in binds}
        free = [p.name for p in action.parameters if p.name not in bound]
        return plan, free

    def join(self, action: ir.Action, atoms: list[ir.Atom], bound: frozenset[str] = frozenset(), plan_key=None):
        """A function from a seed binding (of the variables `bound`) to every binding extending
        it that makes `atoms` hold in the facts reached so far: a join in _join_plan's order,
        planned once per `plan_key`, over indexes taken now (facts grow between rounds only)."""
        key = (action.name, plan_key)
        if key not in self._plans:
            self._plans[key] = self._join_plan(action, atoms, bound)
        plan, free = self._plans[key]
        steps = [(self._index(predicate, positions), keys, binds) for predicate, positions, keys, binds in plan]
        types = {p.name: p.type for p in action.parameters}
        allowed = {name: self.of_type_set.get(t, frozenset()) for name, t in types.items()}
        free_values = [self.of_type.get(types[n], ()) for n in free]

        def extend(i: int, binding: dict[str, str]):
            if i == len(steps):
                for values in itertools.product(*free_values):
                    yield {**binding, **dict(zip(free, values))}
                return
            index, keys, binds = steps[i]
            for fact in index.get(tuple(binding[name] if variable else name for variable, name in keys), ()):
                new = dict(binding)
                for j, name in binds:
                    value = fact[1 + j]
                    if new.setdefault(name, value) != value or value not in allowed[name]:
                        break
                else:
                    yield from extend(i + 1, new)

        return lambda seed: extend(0, seed)

    def _new_bindings(self, action: ir.Action, atoms: list[ir.Atom], new: set[Atom]):
        """The bindings in which some fluent atom of `atoms` matches a fact of `new` (semi-naive
        evaluation: a binding all of whose facts were reached before was found before)."""
        types = {p.name: p.type for p in action.parameters}
        allowed = {name: self.of_type_set.get(t, frozenset()) for name, t in types.items()}
        by_predicate = defaultdict(list)
        for fact in new:
            by_predicate[fact[0]].append(fact)
        for number, atom in enumerate(atoms):
            facts = by_predicate.get(atom.predicate, ())  # a static atom's are never new
            if not facts:
                continue
            bound = frozenset(t.name for t in atom.args if isinstance(t, ir.Variable))
            rest = self.join(action, [a for a in atoms if a is not atom], bound, plan_key=number)
            for fact in facts:
                seed = _unify(atom, fact, {}, allowed)
                if seed is not None:
                    yield from rest(seed)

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
        """(body, binding) for each binding of the quantified variables that matters: where the
        body matters only with a static atom of them true (assembly's `forall ?prev (imply
        (assemble-order ?prev ?part ?whole) ...)`), those of the static facts that match it,
        found by their index, instead of every object of every type."""
        types = {v.name: v.type for v in f.variables}
        guard = _static_guard(f, self.fluent_predicates)
        quantified = lambda t: isinstance(t, ir.Variable) and t.name in types
        by_guard = [] if guard is None else [(i, t.name) for i, t in enumerate(guard.args) if quantified(t)]
        if not by_guard:
            domains = [self.of_type.get(t, ()) for t in types.values()]
            return [(f.body, {**binding, **dict(zip(types, values))}) for values in itertools.product(*domains)]
        keyed = [(i, t) for i, t in enumerate(guard.args) if not quantified(t)]
        key = tuple(binding[t.name] if isinstance(t, ir.Variable) else t.name for _, t in keyed)
        free = [name for name in types if name not in {name for _, name in by_guard}]
        free_values = [self.of_type.get(types[name], ()) for name in free]
        expanded = []
        for fact in self._index(guard.predicate, tuple(i for i, _ in keyed)).get(key, ()):
            inner: dict[str, str] = {}
            for i, name in by_guard:
                value = fact[1 + i]
                if inner.setdefault(name, value) != value or value not in self.of_type_set.get(types[name], ()):
                    break
            else:
                for values in itertools.product(*free_values):
                    expanded.append((f.body, {**binding, **inner, **dict(zip(free, values))}))
        return expanded

    def _possible_adds(self, effects, binding: dict[str, str]) -> set[Atom]:
        """Every atom `effects` add under `binding` where all their conditions hold."""
        atoms: set[Atom] = set()
        for effect in effects:
            if isinstance(effect, ir.Literal):
                if not effect.negated:
                    atoms.add((effect.atom.predicate, *(binding.get(t.name, t.name) for t in effect.atom.args)))
            elif isinstance(effect, ir.ForallEffect):
                for _, inner in self._expand(ir.Forall(effect.variables, ir.TRUE), binding):
                    atoms |= self._possible_adds(effect.effects, inner)
            else:
                atoms |= self._possible_adds(effect.effects, binding)
        return atoms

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
        """The relaxed-reachable fluents (self.reached) and action bindings (self.found)."""
        self.schemas = {a.name: _Schema(a, self.fluent_predicates) for a in self.domain.actions}
        self.found = {a.name: {} for a in self.domain.actions}
        dead: dict[str, set[tuple]] = {a.name: set() for a in self.domain.actions}  # static part false
        new, first = set(self.reached), True
        pending: dict[tuple, set[Atom]] = {}  # what a found binding's conditional effects may add, not reached yet
        while new or first:
            grown: set[Atom] = set()
            changed = {a[0] for a in new}
            for action in self.domain.actions:
                schema = self.schemas[action.name]
                if not first and not schema.needs & changed:
                    continue
                if first or not schema.incremental:
                    candidates = self.join(action, schema.joins)({})
                else:
                    candidates = self._new_bindings(action, schema.joins, new)
                found, failed = self.found[action.name], dead[action.name]
                again = bool(schema.condition_needs & changed)  # its effects' conditions may hold now
                for binding in candidates:
                    key = tuple(binding[p.name] for p in action.parameters)
                    if key in found:  # its precondition holds still: relaxed reachability only grows
                        unreached = pending.get((action.name, key))
                        if not again or not unreached or not (unreached := unreached - self.reached):
                            continue
                        pending[(action.name, key)] = unreached
                    elif key in failed or any(
                        self.literals(c, binding, relaxed=True) is None for c in schema.static_rest
                    ):
                        failed.add(key)  # false in every state: not tried again
                        continue
                    elif any(self.literals(c, binding, relaxed=True) is None for c in schema.fluent_rest):
                        continue
                    found[key] = binding
                    if schema.adds is not None:
                        grown.update(a for a in (add(binding) for add in schema.adds) if a not in self.reached)
                        continue
                    for _, adds, _ in self.effects(action.effects, binding, relaxed=True):
                        grown.update(a for a in adds if a not in self.reached)
                    if schema.condition_needs and (action.name, key) not in pending:
                        pending[(action.name, key)] = self._possible_adds(action.effects, binding) - self.reached
            self.reached |= grown
            new, first = grown, False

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
                self.costs.get((name, args), 1),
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
            ir.judged_by_cost(self.domain, self.problem),
        )

    def _instances(self):
        """Every relaxed-reachable instance (see _instance), each effect group a (when,
        when_false, add, delete) of atom sets; where the problem minimises total-cost, their
        costs in self.costs (an instance whose cost has no value is not applicable, as in PDDL)."""
        values, by_cost = ir.cost_values(self.problem), ir.judged_by_cost(self.domain, self.problem)
        self.costs: dict[tuple, int] = {}
        for action in sorted(self.domain.actions, key=lambda a: a.name):
            schema = self.schemas[action.name]
            for _, binding in sorted(self.found[action.name].items()):
                if by_cost:
                    cost = ir.action_cost(action, binding, values)
                    if cost is None:
                        continue
                    self.costs[(action.name, tuple(binding[p.name] for p in action.parameters))] = cost
                pre = [(atom(binding), True) for atom in schema.fluent_joins]
                pre += [(atom(binding), False) for atom in schema.negated]
                for c in schema.rest:
                    got = self.literals(c, binding, relaxed=False)
                    if got is None:
                        break
                    pre += got
                else:
                    if any(positive and atom not in self.reached for atom, positive in pre):
                        continue
                    if schema.adds is not None:
                        groups = [([], [add(binding) for add in schema.adds], [d(binding) for d in schema.deletes])]
                    else:
                        groups = self.effects(action.effects, binding, relaxed=False)
                    yield self._instance(action, binding, pre, groups)

    def _instance(self, action: ir.Action, binding: dict[str, str], pre, groups):
        """(name, args, main, conditional...): main's `when` is the precondition."""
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
        return (action.name, tuple(binding[p.name] for p in action.parameters), *parts)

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


def mutex_groups(problem: GroundProblem) -> list[list[int]]:
    """Fluent groups p(x.., _, ..x) (one argument free) of which at most one is ever true: at
    most one initially, and every action adds one at most, conditional effects included, each
    add where its effect's conditions already hold one or where it deletes one they hold."""
    candidates = defaultdict(list)
    for f, atom in enumerate(problem.fluents):
        for position in range(1, len(atom)):
            candidates[(atom[0], position, atom[1:position] + atom[position + 1 :])].append(f)
    adders = defaultdict(list)  # fluent → the actions that add it
    for a in problem.actions:
        for f in a.add:
            adders[f].append(a)
    conditional = [a for a in problem.actions if a.conditional]
    groups = []
    for key in sorted(candidates):
        group = set(candidates[key])
        if len(group) < 2 or len(group & problem.init) > 1:
            continue
        touching = {id(a): a for f in group for a in adders[f]} | {id(a): a for a in conditional}
        if all(_adds_one_for_one(a, group) for a in touching.values()):
            groups.append(sorted(group))
    return groups


def _adds_one_for_one(action: GroundAction, group: set[int]) -> bool:
    """Whether `action` keeps at most one of `group` true: it adds one at most, by any of its
    effects, and each effect that adds one requires one true already (so none other is) or
    deletes, or has deleted unconditionally, one that it requires (its condition's fluents with
    the precondition's)."""
    required = set(action.pre)
    parts = [(required, set(action.add), set(action.delete))]
    parts += [(required | set(c.when), set(c.add), set(c.delete)) for c in action.conditional]
    if len(set().union(*(group & add for _, add, _ in parts))) > 1:
        return False
    always_deleted = parts[0][2]
    return all(
        not (group & add) - required or group & required & (delete | always_deleted) for required, add, delete in parts
    )


class _Schema:
    """What grounding needs of one action, worked out once: the precondition's top-level atoms
    (joined; a binding the join gives makes them true), its negated fluent atoms (which the
    delete relaxation ignores), the rest of it (checked per binding), the fluent predicates
    its precondition and its effects' conditions read (it is looked at again where one of
    them grows), and for effects that are plain literals, functions from a binding to the
    ground atoms added and deleted."""

    def __init__(self, action: ir.Action, fluents: set[str]):
        conjuncts = _conjuncts(action.precondition)
        self.joins = [c for c in conjuncts if isinstance(c, ir.Atom)]
        self.fluent_joins = [_instantiator(a) for a in self.joins if a.predicate in fluents]
        residual = [c for c in conjuncts if not isinstance(c, ir.Atom)]
        negated = [c.operand for c in residual if isinstance(c, ir.Not) and _is_fluent(c.operand, fluents)]
        self.negated = [_instantiator(a) for a in negated]  # the delete relaxation ignores them
        self.rest = [c for c in residual if not (isinstance(c, ir.Not) and c.operand in negated)]
        reads_fluents = lambda c: any(isinstance(f, ir.Atom) and f.predicate in fluents for f in ir.walk(c))
        self.static_rest = [c for c in self.rest if not reads_fluents(c)]
        self.fluent_rest = [c for c in self.rest if reads_fluents(c)]
        conditions = [e.condition for e in ir.walk_effects(action.effects) if isinstance(e, ir.When)]
        self.condition_needs = {f.predicate for c in conditions for f in ir.walk(c) if isinstance(f, ir.Atom)} & fluents
        self.needs = {f.predicate for f in ir.walk(action.precondition) if isinstance(f, ir.Atom)} & fluents
        self.needs |= self.condition_needs  # an effect's condition reached later adds more
        self.incremental = _joins_decide(action, fluents)
        self.adds = self.deletes = None
        if all(isinstance(e, ir.Literal) for e in action.effects):
            self.adds = [_instantiator(e.atom) for e in action.effects if not e.negated]
            self.deletes = [_instantiator(e.atom) for e in action.effects if e.negated]


def _is_fluent(f: ir.Formula, fluents: set[str]) -> bool:
    return isinstance(f, ir.Atom) and f.predicate in fluents


def _instantiator(atom: ir.Atom):
    """A function from a binding to the ground atom of `atom`."""
    terms = [(isinstance(t, ir.Variable), t.name) for t in atom.args]
    predicate = atom.predicate
    return lambda binding: (predicate, *[binding[name] if variable else name for variable, name in terms])


def _unify(atom: ir.Atom, fact: Atom, binding: dict[str, str], allowed: dict[str, frozenset]) -> dict[str, str] | None:
    """`binding` extended so that `atom` is `fact` (None: it cannot be)."""
    new = dict(binding)
    for term, value in zip(atom.args, fact[1:]):
        if isinstance(term, ir.Variable):
            if new.setdefault(term.name, value) != value or value not in allowed.get(term.name, ()):
                return None
        elif term.name != value:
            return None
    return new


def _joins_decide(action: ir.Action, fluents: set[str]) -> bool:
    """Whether the join atoms are all a relaxed precondition check depends on over time: every
    fluent atom of the precondition is a join atom or a negated top-level conjunct, and no
    effect is conditional. Else a binding that fails now may hold later, and is tried again."""
    outside = [
        f
        for c in _conjuncts(action.precondition)
        if not isinstance(c, ir.Atom) and not (isinstance(c, ir.Not) and isinstance(c.operand, ir.Atom))
        for f in ir.walk(c)
        if isinstance(f, ir.Atom) and f.predicate in fluents
    ]
    conditional = any(isinstance(e, ir.When) for e in ir.walk_effects(action.effects))
    return not outside and not conditional


def _static_guard(f: ir.Exists | ir.Forall, fluents: set[str]) -> ir.Atom | None:
    """A static atom without which the quantifier's body does not matter: a conjunct of an
    existential's body, or of the condition of a universal's implication (or of what it
    negates), where false makes the body true."""
    body = f.body
    if isinstance(f, ir.Exists):
        candidates = _conjuncts(body)
    elif isinstance(body, ir.Imply):
        candidates = _conjuncts(body.condition)
    elif isinstance(body, ir.Not):
        candidates = _conjuncts(body.operand)
    elif isinstance(body, ir.Or):
        candidates = [o.operand for o in body.operands if isinstance(o, ir.Not)]
    else:
        candidates = []
    return next((c for c in candidates if isinstance(c, ir.Atom) and c.predicate not in fluents), None)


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


def successor(action: GroundAction, state: frozenset[int]) -> frozenset[int] | None:
    """The state after `action`, or None where it is not applicable."""
    if not state.issuperset(action.pre) or state.intersection(action.pre_false):
        return None
    adds, deletes = set(action.add), set(action.delete)
    for c in action.conditional:
        if state.issuperset(c.when) and not state.intersection(c.when_false):
            adds |= set(c.add)
            deletes |= set(c.delete)
    return frozenset((state - (deletes - adds)) | adds)


def ground(domain: ir.Domain, problem: ir.Problem) -> GroundProblem:
    """The reachable ground actions and fluents of `problem` (see the module docstring)."""
    return _Grounder(domain, problem).ground()
