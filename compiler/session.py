"""A resident planner (tgc.Session): a domain and a scene graph held between plans.

A robot asks for a plan, acts, sees its map change and asks again. A Session reads and binds
the scene once; an update (objects added, removed or moved, the agent's start, facts of the
robot's own state) changes the scene graph in place, the relations it binds from by the
tuples that mention the changed objects, and the problem's facts rule by rule: a rule that
reads none of the changed relations keeps its facts; a conjunction of relation atoms gets its
new facts from the added tuples (semi-naive) and loses those whose every derivation used a
removed one (over-delete, re-derive); any other rule is evaluated again. `plan` plans the
current state as `tgc plan` does (SCRUB, improvement, validation on the full problem).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from tgc import ir
from tgc.errors import TgcError, did_you_mean


@dataclasses.dataclass
class _Rule:
    rule: ir.FactRule
    body: ir.Formula  # resolved on the scene (class spellings, inputs)
    head_types: dict[str, str]
    reads: frozenset[str]  # the relations its body names
    names: frozenset[str]  # the names its body's terms use (an input's name among them)
    conjunctive: bool  # a conjunction of atoms and tests whose atoms are all positive
    parts: list[ir.Formula]  # its conjuncts, inside an `exists` (whose witnesses are projected away)
    types: dict[str, str]  # the head's variables' types and the witnesses'
    facts: set[tuple[str, ...]]


def _order_key(fact: tuple) -> tuple:
    """Where a (predicate, argument names) fact stands in a problem's initial facts: by predicate,
    then the names' natural order, then the names themselves (two names of one natural key)."""
    from tgc.scenes.vocabulary import natural_key

    predicate, args = fact
    return predicate, [natural_key(a) for a in args], args


def _atom(key: tuple) -> ir.Atom:
    predicate, _, args = key
    return ir.Atom(predicate, tuple(map(ir.Constant, args)))


@dataclasses.dataclass
class _Verdict:
    """A plan's validation on a problem of the session, and the ground atoms it looked up: on a
    problem with the same objects, goal and costs whose facts differ in none of those atoms,
    validating the plan again would look up the same answers and give the same verdict."""

    plan: list[str]
    verdict: object  # tgc.validate.Validation
    fixed: tuple  # what else it depends on: _Verdict.fixed_of the problem
    facts: set[tuple]  # the problem's facts, as Session._facts keeps them
    reads: set[tuple[str, ...]]

    @staticmethod
    def fixed_of(problem: ir.Problem) -> tuple:
        return problem.objects, problem.goal, problem.function_values

    def holds_for(self, problem: ir.Problem, facts: set[tuple]) -> bool:
        if self.fixed_of(problem) != self.fixed:
            return False
        return not any((predicate, *args) in self.reads for predicate, args in facts ^ self.facts)


class Session:
    """`domain` (a built-in name, a spec or an ir.Domain) bound to `scene` (a scene file, a
    LoadedScene or a SceneGraph) once, then updated and planned again and again."""

    def __init__(self, domain, scene, inputs: dict[str, str] | None = None, params: dict[str, str] | None = None):
        from tgc.loading import load_domain
        from tgc.passes.bind import BoundScene
        from tgc.scenes.load import load_scene
        from tgc.scenes.model import SceneGraph
        from tgc.scenes.pddl_problem import LoadedScene

        loaded = load_scene(scene) if isinstance(scene, (str, Path)) else scene
        if isinstance(loaded, SceneGraph):
            loaded = LoadedScene(loaded)
        self.domain = (
            domain if isinstance(domain, ir.Domain) else load_domain(domain, {**loaded.params, **(params or {})})
        )
        self.scene = loaded.scene
        declared = {i.name for i in self.domain.scene.inputs} if self.domain.scene else set()
        self.inputs = {"start": loaded.start} if loaded.start and "start" in declared else {}
        self.inputs.update(inputs or {})
        self._bound = BoundScene(self.domain, self.scene)
        self._bound.bind_inputs(self.inputs)
        self._rules = [self._rule(rule) for rule in self._bound.binding.facts]
        self.feedback: dict[ir.Atom, bool] = {}  # the robot's own state, over what the scene binds
        self._plans: dict[tuple, object] = {}  # the last plan's PlanReport, by what decided it (_reuse_key)
        self._facts: tuple[set, list, list] = (set(), [], [])  # the last initial facts, their order keys, atoms
        self._verdict: _Verdict | None = None  # the reused plan's last validation, and what it read
        self._checked: tuple | None = None  # the objects, feedback and goal _check last passed

    def _rule(self, rule: ir.FactRule) -> _Rule:
        from tgc.passes.bind import rule_facts

        predicate = self.domain.predicate(rule.head.predicate)
        head_types = {a.name: p.type for a, p in zip(rule.head.args, predicate.parameters)}
        body = self._bound.resolve(rule.body)
        types = dict(head_types)
        core = body
        if isinstance(body, ir.Exists):  # a projection: its witnesses range over the atoms' tuples too
            types.update((v.name, v.type) for v in body.variables)
            core = body.body
        parts = list(core.operands) if isinstance(core, ir.And) else [core]
        atoms = [n for n in ir.walk(body) if isinstance(n, ir.Atom)]
        in_atoms = {t.name for p in parts if isinstance(p, ir.Atom) for t in p.args if isinstance(t, ir.Variable)}
        variables = {t.name for t in _terms(body) if isinstance(t, ir.Variable)} | set(types)
        # semi-naive where every solution comes from atoms' tuples (no variable ranges over a type)
        conjunctive = all(isinstance(p, (ir.Atom, ir.Equals)) or _is_test(p) for p in parts) and variables <= in_atoms
        facts = rule_facts(self._bound, rule, body, head_types)
        reads = frozenset(a.predicate for a in atoms)
        names = frozenset(t.name for t in _terms(rule.body))
        return _Rule(rule, body, head_types, reads, names, conjunctive, parts, types, facts)

    # ------------------------------------------------------------ the state

    @property
    def objects(self) -> tuple[ir.TypedName, ...]:
        """The problem's objects as the scene is now."""
        return tuple(self._bound.objects)

    def problem(self, goal: ir.Formula | str = ir.TRUE, name: str | None = None) -> ir.Problem:
        """The problem of the current state: the bound facts, the feedback over them, `goal`."""
        from tgc.loading import parse_goal

        if isinstance(goal, str):
            goal = parse_goal(goal, self.domain, "goal")
        problem = ir.Problem(
            name or f"{self.scene.name}-{self.domain.name}",
            self.domain.name,
            self.objects,
            self._initial_facts(),
            goal,
            metric=self.domain.has_costs,
        )
        self._check(problem, tuple(self.feedback))  # the bound facts were checked as bind made them
        return problem

    def _initial_facts(self) -> tuple[ir.Atom, ...]:
        """The bound facts with the feedback over them, in the problem's order (by predicate,
        then the arguments' natural order). Kept between calls and changed by what changed: an
        update moves a handful of a large scene's tens of thousands of facts, and making and
        sorting them all again was half of a replan's time."""
        from bisect import bisect_left

        def fact(atom: ir.Atom) -> tuple:
            return atom.predicate, tuple(t.name for t in atom.args)

        current = {(r.rule.head.predicate, args) for r in self._rules for args in r.facts}
        current -= {fact(a) for a, value in self.feedback.items() if not value}
        current |= {fact(a) for a, value in self.feedback.items() if value}
        kept, keys, atoms = self._facts
        added, removed = current - kept, kept - current
        if len(added) + len(removed) > len(current) // 10:  # many changed (or the first call): sort them all
            keys = sorted(map(_order_key, current))
            atoms = [_atom(key) for key in keys]
        else:
            keys, atoms = list(keys), list(atoms)
            for gone in map(_order_key, removed):
                at = bisect_left(keys, gone)
                del keys[at], atoms[at]
            for new in map(_order_key, added):
                at = bisect_left(keys, new)
                keys.insert(at, new)
                atoms.insert(at, _atom(new))
        self._facts = (current, keys, atoms)
        return tuple(atoms)

    def _check(self, problem: ir.Problem, atoms: tuple[ir.Atom, ...]) -> None:
        """The goal and `atoms` against the domain and the objects now: arity, names, types
        (not again where none of them changed since they passed: a replan after a move)."""
        checked = (problem.objects, atoms, problem.goal)
        if checked != self._checked:
            ir.check_problem(dataclasses.replace(problem, init=atoms), self.domain)
            self._checked = checked

    def plan(self, goal: ir.Formula | str, planner: str | None = None, scrub: str | None = "instances", **options):
        """A plan from the current state (tgc.plan's options: timeout, budget, improve, ...),
        validated on the current full problem. Where the update left the SCRUBbed problems as
        they were when this session last planned them the same way (an object moved that the
        goal does not reach), planning them again would give the same plan: it is reused, and
        validated on the current full problem (a plan that fails there is planned afresh)."""
        import time

        from tgc.api import plan

        start = time.perf_counter()
        problem = self.problem(goal)
        key = self._reuse_key(problem, planner, scrub, options)
        if key is not None and key in self._plans:
            reused = self._reused(self._plans[key], problem, start)
            if reused is not None:
                return reused
        report = plan(self.domain, problem, planner, scrub=scrub, **options)
        if key is not None and report.status == "solved" and "may differ" not in report.message:
            self._plans = {key: report}  # the last plan only: a robot's next ask is about the state it left
        return report

    def _reuse_key(self, problem: ir.Problem, planner, scrub, options) -> tuple | None:
        """What decides a plan (the SCRUBbed problems tgc plan would plan on, the planner and its
        options), or None where the plan depends on more than that (a budget's wall, a model, a
        bound's search) and is planned every time."""
        from tgc.planning import scrubbed_targets

        if scrub is None or any(options.get(k) is not None for k in ("budget", "model", "bound")):
            return None
        targets = tuple((mode, t.objects, t.init, t.goal) for mode, t in scrubbed_targets(self.domain, problem, scrub))
        return targets, planner, tuple(sorted(options.items()))

    def _reused(self, earlier, problem: ir.Problem, start: float):
        """`earlier`'s plan as the report of planning `problem`, validated on it; None where it
        fails there."""
        import time

        from tgc.errors import Source
        from tgc.validate import parse_plan, validate_plan

        compiled = time.perf_counter()
        facts = self._facts[0]
        last = self._verdict
        if last is not None and last.plan == earlier.plan and last.holds_for(problem, facts):
            verdict = last.verdict  # the update changed no fact the plan's validation looked at
        else:
            reads: set[tuple[str, ...]] = set()
            steps = parse_plan(Source("plan", "\n".join(earlier.plan)))
            verdict = validate_plan(self.domain, problem, steps, reads)
            fixed = _Verdict.fixed_of(problem)
            self._verdict = _Verdict(earlier.plan, verdict, fixed, facts, reads)  # facts: a new set each call
        if not verdict:
            return None
        said = "the SCRUBbed problem is the one this session planned last: its plan, validated on the current problem"
        return dataclasses.replace(
            earlier,
            cost=verdict.cost,
            compile_seconds=compiled - start,
            planner_seconds=0.0,
            improve_seconds=0.0,
            validate_seconds=time.perf_counter() - compiled,
            expansions=None,
            objects_total=len(problem.objects),
            facts_total=len(problem.init),
            message="\n".join(filter(None, (earlier.message, said))),
        )

    # ------------------------------------------------------------ updates

    def update(
        self,
        add: list[dict] = (),
        remove: list[str] = (),
        move: list[dict] = (),
        inputs: dict[str, str] | None = None,
        true: list[str] = (),
        false: list[str] = (),
        clear_feedback: bool = False,
    ) -> dict[str, int]:
        """Apply a map update and execution feedback; what changed, counted.

        - `add`: {"kind": "item"|"receptacle", "name", "class", "location", "on" (an item's
          receptacle), "size" (an item's), "openable" (a receptacle's)};
        - `remove`: names of receptacles and items;
        - `move`: {"name", "location", "on"} (an item onto a receptacle there, or none);
        - `inputs`: the domain's scene inputs chosen again (the agent's `start`);
        - `true` / `false`: ground atoms of the robot's own state ("holds(robot, item3_cup)")
          set over what the scene binds, until `clear_feedback`.
        """
        from tgc.scenes.vocabulary import pddl_name

        for what, atoms in (("true", true), ("false", false)):
            if not isinstance(atoms, (list, tuple)) or not all(isinstance(a, str) for a in atoms):
                raise TgcError(f"'{what}' is a list of atoms as text, not {_shown(atoms)}")
        if inputs is not None and (
            not isinstance(inputs, dict)
            or not all(isinstance(v, str) and isinstance(k, str) for k, v in inputs.items())
        ):
            raise TgcError(f"'inputs' maps input names to values (text), not {_shown(inputs)}")
        feedback = [(self._ground_atom(t), True) for t in true] + [(self._ground_atom(f), False) for f in false]
        self._check_entries(add, remove, move)
        changed_inputs = set(inputs or ())
        if inputs:  # chosen again first: a value that does not fit leaves the session as it was
            values, relations = dict(self._bound.values), dict(self._bound.relations)
            try:
                self._bound.values.clear()
                self._bound.bind_inputs({**self.inputs, **inputs})
            except TgcError:
                self._bound.values.clear()
                self._bound.values.update(values)
                self._bound.relations.clear()
                self._bound.relations.update(relations)
                raise
            self.inputs.update(inputs)
        delta: dict[str, tuple[set, set]] = {}
        objects_changed = False
        kb = self._bound.kb
        for entry in add:  # every entry was checked above
            kind, cls = entry.get("kind", "item"), pddl_name(entry["class"])
            attrs = {"cls": cls, "position": entry.get("position")}
            if kind == "item":
                attrs["size"] = entry.get("size") or kb.item_size.get(cls) or "small"
            else:
                attrs["openable"] = bool(entry.get("openable", cls in kb.openable))
            _merge(delta, self.scene.add_leaf(kind, entry["name"], entry["location"], entry.get("on"), **attrs))
            objects_changed = True
        for name in remove:
            _merge(delta, self.scene.remove_leaf(name))
            objects_changed = True
        for entry in move:
            _merge(delta, self.scene.move_leaf(entry["name"], entry["location"], entry.get("on")))
        if objects_changed:
            self._bound.reindex()
        for relation, (added, removed) in delta.items():
            self._bound.changed(relation, added, removed)
        rules = 0
        for rule in self._rules:
            if (rule.names | rule.reads) & changed_inputs or (objects_changed and not rule.conjunctive):
                rule.facts = self._reevaluate(rule)
            elif rule.reads & delta.keys():
                rule.facts = self._delta(rule, delta) if rule.conjunctive else self._reevaluate(rule)
            else:
                continue
            rules += 1
        if clear_feedback:
            self.feedback.clear()
        self.feedback.update(feedback)
        if remove:  # the robot's state about an object taken out goes with it
            names = {o.name for o in (*self.objects, *self.domain.constants)}
            self.feedback = {a: v for a, v in self.feedback.items() if all(t.name in names for t in a.args)}
        return {"relations": len(delta), "tuples": sum(len(a) + len(r) for a, r in delta.values()), "rules": rules}

    def _check_entries(self, add, remove, move) -> None:
        """Every entry of an update well-formed and naming what the scene has, before any is
        applied: a bad update changes nothing."""
        nodes = self.scene.graph.nodes
        removed = set()
        for what, entries in (("add", add), ("remove", remove), ("move", move)):
            if not isinstance(entries, (list, tuple)):
                raise TgcError(f"'{what}' is a list, not {_shown(entries)}")
            for entry in entries:
                if what != "remove" and not isinstance(entry, dict):
                    raise TgcError(f"an '{what}' entry is an object, not {_shown(entry)}")
        for entry in add:
            for key in ("kind", "size"):
                if entry.get(key) is not None and not isinstance(entry[key], str):
                    raise TgcError(f"an 'add' entry's '{key}' is a name, not {_shown(entry[key])}")
            if entry.get("openable") is not None and not isinstance(entry["openable"], bool):
                raise TgcError(f"an 'add' entry's 'openable' is true or false, not {_shown(entry['openable'])}")

        def require(name, kind, what):
            if not isinstance(name, str):
                raise TgcError(f"{what}: a name is text, not {_shown(name)}")
            if nodes.get(name, {}).get("kind") != kind or name in removed:
                raise TgcError(f"{what}: '{name}' is not a {kind} of the scene", hint=did_you_mean(str(name), nodes))

        for entry in add:
            name = _text(_required(entry, "name", "add"), "an added object's name")
            if entry.get("kind", "item") not in ("item", "receptacle"):
                raise TgcError(f"add '{name}': only receptacles and items are added, not a {entry.get('kind')}")
            if name in nodes:
                raise TgcError(f"add '{name}': the scene has it already", hint="move it instead")
            _text(_required(entry, "class", "add"), f"the class of '{name}'")
            require(_required(entry, "location", "add"), "location", f"add '{name}'")
            if entry.get("on") is not None:
                require(entry["on"], "receptacle", f"add '{name}'")
        for name in remove:
            kind = nodes.get(_text(name, "a removed object's name"), {}).get("kind")
            if kind not in ("item", "receptacle") or name in removed:
                raise TgcError(
                    f"remove '{name}': only receptacles and items are removed; it is {kind or 'not in the scene'}"
                )
            removed.add(name)
        for entry in move:
            name = _text(_required(entry, "name", "move"), "a moved object's name")
            if nodes.get(name, {}).get("kind") not in ("item", "receptacle") or name in removed:
                raise TgcError(f"move '{name}': it is not in the scene", hint=did_you_mean(str(name), nodes))
            require(_required(entry, "location", "move"), "location", f"move '{name}'")
            if entry.get("on") is not None:
                require(entry["on"], "receptacle", f"move '{name}'")

    def _reevaluate(self, rule: _Rule) -> set[tuple[str, ...]]:
        from tgc.passes.bind import rule_facts

        return rule_facts(self._bound, rule.rule, rule.body, rule.head_types)

    def _delta(self, rule: _Rule, delta: dict[str, tuple[set, set]]) -> set[tuple[str, ...]]:
        """The rule's facts after `delta`: a derivation through an added tuple adds its fact; a
        fact with a derivation through a removed tuple (in the relations before the change) is
        dropped unless it is derived again now."""
        query = self._bound.query
        head = [a.name for a in rule.rule.head.args]
        parts = rule.parts
        facts = set(rule.facts)
        joined = {p.predicate for p in parts if isinstance(p, ir.Atom)}
        before: dict[str, set] = {}  # the changed relations as they were, where a join reads them
        if sum(isinstance(p, ir.Atom) for p in parts) > 1:
            before = {name: (query.relations[name] - a) | r for name, (a, r) in delta.items() if name in joined}
        suspects = set()
        for index, atom in enumerate(parts):
            if not isinstance(atom, ir.Atom) or atom.predicate not in delta:
                continue
            added, removed = delta[atom.predicate]
            rest = parts[:index] + parts[index + 1 :]
            for t in removed:
                suspects |= self._pinned(rest, atom, t, head, rule.types, before, removed=True)
            for t in added:
                facts |= self._pinned(rest, atom, t, head, rule.types, {}, removed=False)
        for fact in suspects:
            binding = dict(zip(head, fact))
            if next(query.solutions(rule.body, rule.head_types, binding), None) is None:
                facts.discard(fact)
        return facts

    def _pinned(self, rest, atom: ir.Atom, values: tuple, head, types, before: dict, removed: bool) -> set:
        """The heads of the rule's solutions with `atom` the tuple `values`, the rest over the
        relations now, or for a `removed` tuple over those `before` the change (its objects
        may be gone from their types: no type check on them)."""
        from tgc.passes.bind import SceneQuery

        binding: dict[str, str] = {}
        for term, value in zip(atom.args, values):
            if isinstance(term, ir.Variable):
                if binding.setdefault(term.name, value) != value:
                    return set()
                known = removed or value in self._bound.query.domain_set(types.get(term.name, ""))
                if term.name in types and not known:  # a removed tuple's objects may be gone: no check
                    return set()
            elif self._bound.query.value(term, {}) != value:
                return set()
        query = self._bound.query
        if before:
            query = SceneQuery({**query.relations, **before}, query.domains, query.constants)
        body = ir.combine(ir.And, rest)
        return {tuple(s[h] for h in head) for s in query.solutions(body, types, binding)}

    def _ground_atom(self, text: str) -> ir.Atom:
        from tgc.loading import parse_goal

        atom = parse_goal(text, self.domain, "feedback")
        if not isinstance(atom, ir.Atom):
            raise TgcError(
                f"feedback '{text}' is not one atom", hint="give atoms such as holds(robot, item3_cup_smallitem)"
            )
        self._check(ir.Problem("feedback", self.domain.name, self.objects, ()), (atom,))
        return atom


def _is_test(f: ir.Formula) -> bool:
    """A condition that reads no relation: (in)equality of terms."""
    return isinstance(f, ir.Not) and isinstance(f.operand, ir.Equals)


def _terms(f: ir.Formula):
    for node in ir.walk(f):
        if isinstance(node, ir.Atom):
            yield from node.args
        elif isinstance(node, ir.Equals):
            yield node.left
            yield node.right


def _merge(delta: dict[str, tuple[set, set]], more: dict[str, tuple[set, set]]) -> None:
    for relation, (added, removed) in more.items():
        old_added, old_removed = delta.setdefault(relation, (set(), set()))
        for t in removed:
            if t in old_added:
                old_added.discard(t)
            else:
                old_removed.add(t)
        for t in added:
            if t in old_removed:
                old_removed.discard(t)
            else:
                old_added.add(t)


def _shown(value) -> str:
    return repr(value)[:60]


def _text(value, what: str) -> str:
    if not isinstance(value, str) or not value:
        raise TgcError(f"{what} is a name, not {_shown(value)}")
    return value


def _required(entry: dict, key: str, what: str):
    if key not in entry:
        raise TgcError(f"an '{what}' entry needs '{key}': {entry!r}"[:200])
    return entry[key]
