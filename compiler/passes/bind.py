"""Bind a scene graph to a domain: the pass (domain, scene, task) → problem.

The domain spec's `scene` section says which scene entities become objects of which type and
which initial facts hold (`placeinroom(p, r): parent(p, r)`); this pass evaluates those rules,
as small conjunctive queries over the scene's relations, so a new domain over the same scenes
needs no Python. What belongs to the task, not the scene (the agent's start, the goal), comes
in `Task`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import partial
from typing import TYPE_CHECKING, Iterator

from tgc import ir
from tgc.errors import TgcError, did_you_mean, warn
from tgc.ir.evaluate import Evaluator
from tgc.scenes.knowledge import Knowledge, knowledge
from tgc.scenes.vocabulary import KINDS, RELATION_KINDS, SCENE_RELATIONS, ancestor_kinds, class_object, natural_key

if TYPE_CHECKING:
    from tgc.scenes.model import SceneGraph

VOCABULARIES = ("items", "receptacles")


@dataclass(frozen=True)
class Task:
    """The task's side of a problem: chosen scene inputs (e.g. start=PLACE) and the goal."""

    inputs: dict[str, object] = dataclasses.field(default_factory=dict)  # a set input's: its tuples
    goal: ir.Formula = ir.TRUE
    name: str | None = None
    comment: str = ""  # what the problem file says of how it was made (the drawn inputs)


def _binding(domain: ir.Domain) -> ir.SceneBinding:
    if domain.scene is None:
        raise TgcError(
            f"domain '{domain.name}' does not say how to bind a scene",
            hint="add a 'scene:' section (objects and facts) to its spec, or give one with --relations "
            "FILE.yaml (a file of scene: and scrub: sections; for a PDDL domain too)",
        )
    return domain.scene


def check_binding(domain: ir.Domain) -> None:
    """Errors in a spec's scene section, at the span of the offending rule."""
    binding = _binding(domain)
    types = ir.TypeHierarchy(domain)
    for i in binding.inputs:
        if not i.is_set and i.kind not in KINDS:
            raise TgcError(f"unknown scene kind '{i.kind}'", i.span, did_you_mean(i.kind, KINDS))
    typed = set()
    for rule in binding.objects:
        types.require(rule.type, rule.span)
        if rule.kind is not None and rule.kind not in KINDS:
            raise TgcError(f"unknown scene kind '{rule.kind}'", rule.span, did_you_mean(rule.kind, KINDS))
        if rule.vocabulary is not None and rule.vocabulary not in VOCABULARIES:
            raise TgcError(f"unknown vocabulary '{rule.vocabulary}'", rule.span, "known: " + ", ".join(VOCABULARIES))
        typed.add(rule.type)

    def has_objects(type_name: str) -> bool:
        return any(types.is_subtype(t, type_name) for t in typed)

    kinds = SceneKinds(types, binding.objects)
    sets = input_relations(binding, kinds)
    for rule in binding.facts:
        predicate = domain.predicate(rule.head.predicate)
        if predicate is None:
            raise TgcError(
                f"unknown predicate '{rule.head.predicate}'",
                rule.head.span,
                did_you_mean(rule.head.predicate, [p.name for p in domain.predicates]),
            )
        if len(rule.head.args) != predicate.arity:
            raise TgcError(
                f"'{predicate.name}' takes {predicate.arity} argument(s), got {len(rule.head.args)}", rule.head.span
            )
        names = [a.name for a in rule.head.args]
        if len(set(names)) != len(names):
            raise TgcError("the variables of a fact rule's head must be distinct", rule.head.span)
        for param in predicate.parameters:
            if not has_objects(param.type):
                raise TgcError(
                    f"no scene.objects rule gives objects of type '{param.type}' for '{predicate.name}'",
                    rule.span,
                    f"add '{param.type}: KIND' (or names) under scene.objects",
                )
        check_scene_formula(rule.body, types, sets)
        head = {a.name: p.type for a, p in zip(rule.head.args, predicate.parameters)}
        check_relation_kinds(rule.body, {v: kinds.of(t) for v, t in head.items()}, kinds, head, sets)
    check_inputs(binding.inputs, kinds)


def input_relations(binding: ir.SceneBinding, kinds: "SceneKinds") -> dict[str, tuple]:
    """Each set input as the relation rule bodies may ask: the kinds of its arguments."""
    return {i.name: tuple(kinds.of(p.type) for p in i.parameters) for i in binding.inputs if i.is_set}


def check_inputs(inputs: tuple[ir.SceneInput, ...], kinds: "SceneKinds", extra: dict | None = None) -> None:
    """Each input's where (or a sampler's, `extra`: input name → formula) over the scene and the
    inputs declared before it, its relations the right way round; a set input's parameters of
    types with objects or scene kinds."""
    known: dict[str, set[str]] = {}
    sets: dict[str, tuple] = {}
    for i in inputs:
        if i.is_set:
            for p in i.parameters:
                if not kinds.of(p.type):
                    raise TgcError(
                        f"input '{i.name}': '{p.type}' is no scene kind and no type of scene.objects",
                        p.type_span or p.span or i.span,
                        did_you_mean(p.type, KINDS) or "known kinds: " + ", ".join(KINDS),
                    )
            variables = {p.name: kinds.of(p.type) for p in i.parameters}
            typed = {p.name: p.type for p in i.parameters}
        else:
            variables, typed = {i.name: {i.kind}}, {i.name: i.kind}
        for where in (i.where, *([extra[i.name]] if extra and i.name in extra else [])):
            check_scene_formula(where, relations=sets)  # quantifiers over scene kinds, or types with objects
            check_relation_kinds(where, {**known, **variables}, kinds, typed, sets)
        if i.is_set:
            sets[i.name] = tuple(kinds.of(p.type) for p in i.parameters)
        else:
            known[i.name] = {i.kind}


class SceneKinds:
    """The scene kinds the objects of each type are entities of (from `scene.objects`; a type
    with no rule that is a scene kind ranges over that kind, as a quantifier in a rule does)."""

    def __init__(self, types: ir.TypeHierarchy | None, rules: tuple[ir.ObjectRule, ...]):
        self.types, self.rules = types, rules

    def of(self, type_name: str) -> set[str]:
        found = set()
        for rule in self.rules:
            if self.types.is_subtype(rule.type, type_name):
                if rule.kind is not None:
                    found.add(rule.kind)
                elif rule.vocabulary is not None:
                    found.add("iclass" if rule.vocabulary == "items" else "rclass")
                else:
                    found.add("fixed")  # names the spec lists (the agent): no scene relation holds of them
        if not found and type_name in (*KINDS, "iclass", "rclass"):
            found.add(type_name)
        return found


def check_relation_kinds(
    f: ir.Formula, known: dict[str, set[str]], kinds: SceneKinds, typed: dict[str, str], sets: dict | None = None
) -> None:
    """A TgcError at a scene relation (or a set input, `sets`) whose argument is a variable of
    kinds the relation never holds of (`door(x, p)` with x a room): such a rule would bind
    nothing, silently."""
    if isinstance(f, (ir.Exists, ir.Forall)):
        inner = {**known, **{v.name: kinds.of(v.type) for v in f.variables}}
        check_relation_kinds(f.body, inner, kinds, {**typed, **{v.name: v.type for v in f.variables}}, sets)
        return
    if not isinstance(f, ir.Atom):
        for sub in ir.subformulas(f):
            check_relation_kinds(sub, known, kinds, typed, sets)
        return
    expected = RELATION_KINDS.get(f.predicate) or (sets or {}).get(f.predicate)
    if expected is None:
        return
    given = [known.get(a.name) if isinstance(a, ir.Variable) or a.name in known else None for a in f.args]
    for position, (want, have) in enumerate(zip(expected, given)):
        if want is None or not have or want == "size":
            continue
        wanted = {want} if isinstance(want, str) else set(want)  # a set input's: the set of its kinds
        if not have & wanted:
            _wrong_kind(f, position, "a " + " or ".join(sorted(wanted)), have, typed)
    if f.predicate in ("parent", "within") and given[0] and given[1]:
        above = {u for k in given[0] for u in ancestor_kinds(k)[: 1 if f.predicate == "parent" else None]}
        if not above & given[1]:
            what = "parent" if f.predicate == "parent" else "ancestor"
            _wrong_kind(
                f,
                1,
                f"the {what} of a {' or '.join(sorted(given[0]))} (a {' or '.join(sorted(above))})",
                given[1],
                typed,
            )


def _wrong_kind(atom: ir.Atom, position: int, wanted: str, have: set[str], typed: dict[str, str]) -> None:
    name = atom.args[position].name
    kind = " or ".join(sorted(have))
    of_type = f" (type {typed[name]})" if name in typed and typed[name] != kind else ""
    signature = SCENE_RELATIONS[atom.predicate][1] if atom.predicate in SCENE_RELATIONS else f"input {atom.predicate}"
    raise TgcError(
        f"argument {position + 1} of scene relation '{atom.predicate}' must be {wanted}, but '{name}' is a "
        f"{kind}{of_type}: this rule would bind nothing",
        atom.span,
        signature + " — are the arguments in the wrong order?",
    )


def check_scene_formula(f: ir.Formula, types: ir.TypeHierarchy | None = None, relations: dict | None = None) -> None:
    """A formula over a scene's relations (a fact rule's body, an input's or a sampler's
    `where`) and the set inputs (`relations`: name → their arguments): known relations at their
    arities, quantifiers over known types. The names it uses are checked on each scene
    (`resolve_values`)."""
    relations = relations or {}
    for node in ir.walk(f):
        if isinstance(node, (ir.Exists, ir.Forall)) and types is not None:
            for v in node.variables:
                types.require(v.type, v.type_span or v.span)
        if not isinstance(node, ir.Atom):
            continue
        arity = (
            len(relations[node.predicate])
            if node.predicate in relations
            else SCENE_RELATIONS.get(node.predicate, (None,))[0]
        )
        if arity is None:
            known = [*SCENE_RELATIONS, *relations]
            raise TgcError(
                f"unknown scene relation '{node.predicate}'",
                node.span,
                did_you_mean(node.predicate, known) or "known: " + ", ".join(known),
            )
        if len(node.args) != arity:
            raise TgcError(
                f"scene relation '{node.predicate}' takes {arity} argument(s)",
                node.span,
                SCENE_RELATIONS[node.predicate][1] if node.predicate in SCENE_RELATIONS else f"a set input of {arity}",
            )


def resolve_values(f: ir.Formula, names: set[str], classes: set[str], inputs: set[str]) -> ir.Formula:
    """`f` on one scene: a class written in `classof(x, CLASS)` spelt as the scene spells class
    objects (`dining_table` and `diningtable` are both `diningtable`), and every other name an
    input, a size (any name: families define their own) or one of the scene's `names` (entities
    and objects). A class neither the scene nor the knowledge base knows, or a name nothing
    binds, is an error at its position: never a silent literal that matches nothing."""

    def value(atom: ir.Formula, term: ir.Term, position: int | None) -> ir.Term:
        if not isinstance(term, ir.Constant) or term.name in inputs:
            return term
        relation = (getattr(atom, "predicate", None), position)
        if relation == ("classof", 1):
            name = class_object(term.name)
            if name not in classes:
                raise TgcError(
                    f"unknown class '{term.name}'",
                    term.span or atom.span,
                    did_you_mean(name, classes) or "classes are listed in specs/knowledge.yaml",
                )
            return dataclasses.replace(term, name=name)
        if term.name in names or relation == ("sized", 1):
            return term
        raise TgcError(
            f"'{term.name}' is bound by nothing: not a variable of the rule, an input, or an entity of the scene",
            term.span or atom.span,
            "name it in the rule's head, quantify it (exists(x: type): ...), or declare it under scene.inputs"
            + (f"; inputs: {', '.join(sorted(inputs))}" if inputs else ""),
        )

    def resolve(node):
        if isinstance(node, ir.Atom):
            return dataclasses.replace(node, args=tuple(value(node, a, i) for i, a in enumerate(node.args)))
        return dataclasses.replace(node, left=value(node, node.left, None), right=value(node, node.right, None))

    return ir.map_leaves(f, resolve)


def known_classes(scene: SceneGraph, kb: Knowledge) -> set[str]:
    """The class objects a scene's formulas may name: the scene's own and the knowledge base's."""
    return {c for _, c in scene.relations()["classof"]} | {class_object(c) for c in kb.vocabulary}


class SceneQuery(Evaluator):
    """Conjunctive queries with negation over one scene's relations."""

    def __init__(
        self, relations: dict[str, set[tuple[str, ...]]], domains: dict[str, list[str]], constants: dict[str, str]
    ):
        self.relations = relations
        self.domains = domains  # type → object names
        self.constants = constants
        self.index: dict[tuple[str, int], dict[str, list[tuple[str, ...]]]] = {}
        self._free: dict[int, tuple[ir.Formula, list[str]]] = {}  # by id: a query asks it per solution

    def value(self, term: ir.Term, binding: dict[str, str]) -> str | None:
        if isinstance(term, ir.Variable):
            return binding.get(term.name)
        return self.constants.get(term.name, term.name)  # a scene input, or a literal value

    def _tuples(self, predicate: str, position: int | None, value: str | None):
        if position is None:
            return self.relations[predicate]
        key = (predicate, position)
        if key not in self.index:
            table: dict[str, list[tuple[str, ...]]] = {}
            for t in self.relations[predicate]:
                table.setdefault(t[position], []).append(t)
            self.index[key] = table
        return self.index[key].get(value, ())

    def solve(self, f: ir.Formula, binding: dict[str, str], types: dict[str, str]) -> Iterator[dict[str, str]]:
        """Every extension of `binding` (variables → names, `types` their domains) satisfying `f`."""
        if isinstance(f, ir.Atom):
            values = [self.value(a, binding) for a in f.args]
            bound = next((i for i, v in enumerate(values) if v is not None), None)
            for t in self._tuples(f.predicate, bound, values[bound] if bound is not None else None):
                extended = dict(binding)
                for arg, value, given in zip(f.args, t, values):
                    if given is not None:
                        if given != value:
                            break
                    elif arg.name in extended and extended[arg.name] != value:
                        break
                    elif arg.name in types and value not in self.domain_set(types[arg.name]):
                        break
                    else:
                        extended[arg.name] = value
                else:
                    yield extended
            return
        if isinstance(f, ir.And):
            yield from self._conjunction(list(f.operands), binding, types)
            return
        if isinstance(f, ir.Exists):  # generate: solve the body, then forget the witnesses
            names = {v.name for v in f.variables}
            inner = {k: v for k, v in binding.items() if k not in names}
            inner_types = {**types, **{v.name: v.type for v in f.variables}}
            seen = set()
            for solution in self.solve(f.body, inner, inner_types):
                projected = {k: v for k, v in solution.items() if k not in names}
                projected.update((k, binding[k]) for k in names if k in binding)
                key = tuple(sorted(projected.items()))
                if key not in seen:
                    seen.add(key)
                    yield projected
            return
        free = [v for v in self.free(f) if v not in binding]
        if free:  # a test that needs values: enumerate the first free variable's domain
            var = free[0]
            for value in self.domains.get(types.get(var, ""), []):
                yield from self.solve(f, {**binding, var: value}, types)
            return
        if self.holds(f, binding, types):
            yield binding

    def domain_set(self, type_name: str) -> set[str]:
        key = ("domain", type_name)
        if key not in self.index:
            self.index[key] = set(self.domains.get(type_name, []))  # type: ignore[assignment]
        return self.index[key]  # type: ignore[return-value]

    def solutions(
        self, f: ir.Formula, variables: dict[str, str], binding: dict[str, str] | None = None
    ) -> Iterator[dict[str, str]]:
        """Every binding of `variables` (name → type) that satisfies `f`, including the variables
        `f` leaves unconstrained (they range over their type)."""
        parts = list(f.operands) if isinstance(f, ir.And) else [f]
        generated = {a.name for p in parts if isinstance(p, ir.Atom) for a in p.args if isinstance(a, ir.Variable)}
        # an atom of the conjunction gives its variables values (of their types); the rest range over their type
        takes_values = [ir.Equals(ir.Variable(v), ir.Variable(v)) for v in variables if v not in generated]
        yield from self._conjunction([*parts, *takes_values], binding or {}, variables)

    def _conjunction(self, parts: list[ir.Formula], binding, types) -> Iterator[dict[str, str]]:
        if not parts:
            yield binding
            return
        # a test whose variables are all bound first, then an atom that can generate values
        ready = next((p for p in parts if not isinstance(p, ir.Atom) and all(v in binding for v in self.free(p))), None)
        chosen = ready or next((p for p in parts if isinstance(p, ir.Atom)), parts[0])
        rest = [p for p in parts if p is not chosen]
        for extended in self.solve(chosen, binding, types):
            yield from self._conjunction(rest, extended, types)

    def free(self, f: ir.Formula) -> list[str]:
        """`f`'s free variables in the order they appear (computed once per formula)."""
        known = self._free.get(id(f))
        if known is None or known[0] is not f:
            known = self._free[id(f)] = (f, self._free_variables(f))
        return known[1]

    def _free_variables(self, f: ir.Formula) -> list[str]:
        out: list[str] = []

        def visit(node, bound: frozenset[str]):
            if isinstance(node, ir.Atom):
                terms = node.args
            elif isinstance(node, ir.Equals):
                terms = (node.left, node.right)
            else:
                terms = ()
            for t in terms:
                if isinstance(t, ir.Variable) and t.name not in bound and t.name not in out:
                    out.append(t.name)
            if isinstance(node, (ir.Exists, ir.Forall)):
                bound = bound | {v.name for v in node.variables}
            for sub in ir.subformulas(node):
                visit(sub, bound)

        visit(f, frozenset())
        return out

    def atom(self, a: ir.Atom, binding: dict[str, str], types) -> bool:
        return tuple(self.value(t, binding) for t in a.args) in self.relations[a.predicate]

    def quantified(self, f, binding: dict[str, str], types) -> bool:
        inner_types = {**types, **{v.name: v.type for v in f.variables}}
        inner = {k: v for k, v in binding.items() if k not in {v.name for v in f.variables}}
        if isinstance(f, ir.Exists):
            return next(self.solve(f.body, inner, inner_types), None) is not None
        return next(self.solve(ir.Not(f.body), inner, inner_types), None) is None


def _objects(binding: ir.SceneBinding, scene: SceneGraph, kb: Knowledge) -> list[ir.TypedName]:
    out: list[ir.TypedName] = []
    for rule in binding.objects:
        if rule.kind is not None:
            names = scene.of_kind(rule.kind)
        elif rule.vocabulary is not None:
            classes = scene.vocabulary(rule.vocabulary) or (
                kb.item_classes if rule.vocabulary == "items" else kb.receptacle_classes
            )
            names = sorted({class_object(c) for c in classes})
        else:
            names = list(rule.names)
        out += [ir.TypedName(n, rule.type) for n in names]
    return out


CLASS_KINDS = {"iclass": "item", "rclass": "receptacle"}  # class objects, by the entity kind they class


def scene_domains(scene: SceneGraph) -> dict[str, list[str]]:
    """What a scene formula's quantifier over each scene kind ranges over: the scene's entities
    of that kind, and for iclass/rclass the class objects of its items and receptacles."""
    domains = {kind: scene.of_kind(kind) for kind in ("room", "place", "location", "receptacle", "item")}
    for class_kind, entity in CLASS_KINDS.items():
        domains[class_kind] = sorted({class_object(scene.attrs(e)["cls"]) for e in domains[entity]})
    return domains


class BoundScene:
    """A scene as a domain's binding sees it: the objects, what each type and scene kind ranges
    over, the scene's relations, and the inputs' values as they are chosen (a scalar input a
    constant, a set input a relation of its name), in declaration order: an input's `where` may
    name those before it. `bind` and the task sampler choose through the same candidates."""

    def __init__(self, domain: ir.Domain, scene: SceneGraph, kb: Knowledge | None = None):
        self.domain, self.scene, self.binding = domain, scene, _binding(domain)
        self.kb = kb = kb or knowledge()
        self._index_objects()
        self.relations = dict(scene.relations())  # set inputs join them as they are chosen
        names = set(scene.graph) | {o.name for o in self.objects} | {c for k in CLASS_KINDS for c in self.domains[k]}
        scalars = {i.name for i in self.binding.inputs if not i.is_set}
        self.resolve = partial(resolve_values, names=names, classes=known_classes(scene, kb), inputs=scalars)
        self.values: dict[str, str | tuple[tuple[str, ...], ...]] = {}
        self.query = SceneQuery(self.relations, self.domains, self.values)

    def _index_objects(self) -> None:
        """The objects and what each type and scene kind ranges over, from the scene as it is."""
        types = ir.TypeHierarchy(self.domain)
        self.objects = _objects(self.binding, self.scene, self.kb)
        self.domains: dict[str, list[str]] = {}
        for o in self.objects:
            for t in types.ancestors(o.type):
                self.domains.setdefault(t, []).append(o.name)
        for kind, entities in scene_domains(self.scene).items():  # scene kinds the domain has no type for
            self.domains.setdefault(kind, entities)

    def reindex(self) -> None:
        """After objects were added to or removed from the scene (tgc.Session's updates)."""
        self._index_objects()
        self.query.domains = self.domains
        self.query.index = {k: v for k, v in self.query.index.items() if k[0] != "domain"}

    def changed(self, relation: str, added: set, removed: set) -> None:
        """After `relation` changed in place by these tuples: the query's indexes of it too."""
        for (name, position), table in self.query.index.items():
            if name != relation:
                continue
            for t in removed:
                rows = table.get(t[position])
                if rows is not None and t in rows:
                    rows.remove(t)
            for t in added:
                table.setdefault(t[position], []).append(t)

    def candidates(self, i: ir.SceneInput, extra: ir.Formula = ir.TRUE) -> list:
        """What input `i` may be here (its `where` and `extra`, over the inputs chosen so far): the
        entities of its kind, or for a set input the tuples it may hold, in name order."""
        where = self.resolve(ir.combine(ir.And, [i.where, extra]))
        if not i.is_set:
            entities = self.scene.of_kind(i.kind)
            if where == ir.TRUE:
                return entities
            return [c for c in entities if self.query.holds(where, {i.name: c}, {i.name: ""})]
        variables = {p.name: p.type for p in i.parameters}
        found = {tuple(b[p.name] for p in i.parameters) for b in self.query.solutions(where, variables)}
        return sorted(found, key=lambda t: [natural_key(x) for x in t])

    def choose(self, i: ir.SceneInput, value) -> None:
        """`value` as input `i`'s, for the inputs and rules after it."""
        self.values[i.name] = value
        if i.is_set:
            self.relations[i.name] = set(value)
            self.query.index = {k: v for k, v in self.query.index.items() if k[0] != i.name}

    def missing(self, i: ir.SceneInput, extra: ir.Formula = ir.TRUE, given: list | None = None) -> str:
        """Why input `i` has no candidate (or none of `given`): the first condition of its where
        (and `extra`) that no candidate left satisfies, as the spec wrote it."""
        parts = [p for f in (i.where, extra) for p in (f.operands if isinstance(f, ir.And) else (f,)) if p != ir.TRUE]
        for n in range(1, len(parts) + 1):
            trial = dataclasses.replace(i, where=ir.combine(ir.And, parts[:n]))
            fits = self.candidates(trial) if given is None else [c for c in self.candidates(trial) if c in given]
            if not fits:
                return condition_text(parts[n - 1])
        return "true"

    def none_fits(self, i: ir.SceneInput, extra: ir.Formula = ir.TRUE) -> str:
        """The message where input `i` has no candidate: which condition nothing satisfies."""
        what = i.kind if not i.is_set else "tuple (" + ", ".join(f"{p.name}: {p.type}" for p in i.parameters) + ")"
        return f"input '{i.name}': the scene has no {what} for which {self.missing(i, extra)}"

    def bind_inputs(self, given: dict) -> None:
        """Every input chosen: `given` values (a task's, `--input`), checked, else the defaults."""
        declared = {i.name: i for i in self.binding.inputs}
        for name in given:
            if name not in declared:
                raise TgcError(f"the scene binding has no input '{name}'", hint=did_you_mean(name, declared))
        for i in self.binding.inputs:
            fits = self.candidates(i)
            value = given.get(i.name)
            if value is None:
                value = _default(i, fits, self.domains)
                if value is None:
                    raise TgcError(self.none_fits(i), i.span)
            else:
                value = _checked(i, value, fits, self)
            self.choose(i, value)


def condition_text(f: ir.Formula) -> str:
    """A condition as its spec wrote it (from its span), else as PDDL."""
    span = getattr(f, "span", None)
    if span is not None and span.length > 1:
        text = span.source.line(span.line)[span.column - 1 : span.column - 1 + span.length]
        if text:
            return text
    from tgc.backends.pddl import formula

    return " ".join(formula(f).split())


def each_values(i: ir.SceneInput, domains: dict[str, list[str]]) -> list[str]:
    """The values of a set input's `each` parameter: one tuple each."""
    parameter = next(p for p in i.parameters if p.name == i.each)
    return domains.get(parameter.type, [])


def _default(i: ir.SceneInput, fits: list, domains) -> object:
    """The first that fits; a set input: empty, or with `each` the first fit per value; None
    where an input needs a value and none fits."""
    if not i.is_set:
        return fits[0] if fits else None
    if i.each is None:
        return ()
    at = [p.name for p in i.parameters].index(i.each)
    chosen = []
    for v in each_values(i, domains):
        first = next((t for t in fits if t[at] == v), None)
        if first is None:
            return None
        chosen.append(first)
    return tuple(chosen)


def _checked(i: ir.SceneInput, value, fits: list, scene: BoundScene):
    """A given value of `i` (`--input NAME=VALUE`; a set input's tuples as `a:b,c:d`) where it
    fits, else a TgcError saying which condition it fails."""
    if not i.is_set:
        if value not in scene.scene.of_kind(i.kind):
            raise TgcError(f"input {i.name}={value} is not a {i.kind} of the scene", i.span, did_you_mean(value, fits))
        if value not in fits:
            raise TgcError(
                f"input {i.name}={value} does not fit: {scene.missing(i, given=[value])} is false of it",
                i.span,
                did_you_mean(value, fits),
            )
        return value
    tuples = tuple(tuple(t.split(":")) for t in value.split(",") if t) if isinstance(value, str) else tuple(value)
    for t in tuples:
        if len(t) != len(i.parameters):
            raise TgcError(
                f"input {i.name}: '{':'.join(t)}' has {len(t)} part(s); each tuple has {len(i.parameters)}",
                i.span,
                "give tuples as a:b, several as a:b,c:d",
            )
        if t not in fits:
            raise TgcError(
                f"input {i.name}: {':'.join(t)} does not fit: {scene.missing(i, given=[t])} is false of it", i.span
            )
    if i.each is not None:
        at = [p.name for p in i.parameters].index(i.each)
        wanted = each_values(i, scene.domains)
        got = sorted(t[at] for t in tuples)
        if got != sorted(wanted):
            raise TgcError(
                f"input {i.name} takes one tuple for each {i.each} ({', '.join(wanted)}), "
                f"not for {', '.join(got) or 'none'}",
                i.span,
            )
    return tuples


def bind(domain: ir.Domain, scene: SceneGraph, task: Task = Task(), kb: Knowledge | None = None) -> ir.Problem:
    """The problem of `domain` on `scene`: objects and initial facts from the spec's rules."""
    bound = BoundScene(domain, scene, kb)
    bound.bind_inputs(task.inputs)
    relations = bound.relations
    init: list[ir.Atom] = []
    needed = _needed_predicates(domain, task.goal)
    for rule in bound.binding.facts:
        predicate = domain.predicate(rule.head.predicate)
        head_types = {a.name: p.type for a, p in zip(rule.head.args, predicate.parameters)}
        found = rule_facts(bound, rule, bound.resolve(rule.body), head_types)
        asked = {n.predicate for n in ir.walk(rule.body) if isinstance(n, ir.Atom)}
        if not found and predicate.name in needed and all(relations[r] for r in asked):
            warn(
                f"the rule for '{predicate.name}' gives no fact on scene '{scene.name}', whose actions or goal "
                f"need {predicate.name}: every problem of this scene may be unsolvable",
                rule.span,
                "the scene has the relations it asks for, but no binding fits: check its names and argument order",
            )
        for args in sorted(found, key=lambda t: [natural_key(a) for a in t]):
            init.append(ir.Atom(rule.head.predicate, tuple(ir.Constant(a) for a in args)))
    problem = ir.Problem(
        task.name or f"{scene.name}-{domain.name}",
        domain.name,
        tuple(bound.objects),
        tuple(init),
        task.goal,
        metric=domain.has_costs,
        comment=task.comment,
    )
    ir.check_problem(problem, domain)
    return problem


def rule_facts(bound: BoundScene, rule: ir.FactRule, body: ir.Formula, head_types: dict[str, str]) -> set[tuple]:
    """The argument tuples of the facts `rule` (its body resolved on the scene) makes true."""
    return {tuple(s[a.name] for a in rule.head.args) for s in bound.query.solutions(body, head_types)}


def _needed_predicates(domain: ir.Domain, goal: ir.Formula) -> set[str]:
    """The predicates a precondition, a condition or the goal asks for as true."""
    from tgc.ir.features import conditions
    from tgc.passes.positive import nnf

    formulas, _ = conditions(domain)
    found = set()
    for f in [*formulas, goal]:
        normal = nnf(f)
        negated = {id(n.operand) for n in ir.walk(normal) if isinstance(n, ir.Not)}
        found |= {n.predicate for n in ir.walk(normal) if isinstance(n, ir.Atom) and id(n) not in negated}
    return found
