"""Well-formedness checks on the IR, shared by every frontend.

The YAML DSL and the PDDL reader both build IR and then call `check_domain` /
`check_problem`, so an unknown predicate, a wrong arity or a mistyped argument is reported
the same way, at the span of the offending node, whatever the input language was.
"""

from __future__ import annotations

import re
from typing import Iterable

from tgc.errors import Span, TgcError, did_you_mean
from tgc.ir import nodes as ir
from tgc.limits import check_nesting

RESERVED_TYPES = frozenset({"number"})  # PDDL 2.1's own type: the PDDL writer renames it
NAME = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*\Z")  # PDDL's, and so every backend's
# the words of PDDL itself (pddl.lark's keywords): a name that is one cannot be read back
PDDL_KEYWORDS = frozenset(
    (
        *("define", "domain", "problem", "either", "and", "or", "not", "imply", "exists", "forall", "when"),
        *("increase", "decrease", "assign", "scale-up", "scale-down"),
    )
)


def check_name(name: str, span: Span | None, what: str, variable: bool = False) -> None:
    """A `TgcError` unless `name` is legal in every target: a PDDL name that is no PDDL keyword
    (a variable's may be one: it is written ?and)."""
    if not isinstance(name, str) or not NAME.match(name):
        raise TgcError(
            f"{what} {name!r} is not a legal name",
            span,
            "a name is a letter, then letters, digits, '_' and '-' (names from file names and scene "
            "labels are made legal by tgc; names written in a spec or PDDL file must already be)",
        )
    if not variable and name.lower() in PDDL_KEYWORDS:
        raise TgcError(f"{what} '{name}' is a word of PDDL itself", span, "PDDL reads it as a keyword: rename it")


def _check_names(names: Iterable[ir.TypedName], what: str) -> None:
    for n in names:
        check_name(n.name, n.span, what)


def _parts(node) -> tuple:
    """The formulas and effects directly inside a formula or effect."""
    if isinstance(node, ir.When):
        return (node.condition, *node.effects)
    if isinstance(node, ir.ForallEffect):
        return node.effects
    if isinstance(node, ir.Literal):
        return ()
    return ir.subformulas(node)


def _check_depth(around: Span | None, *roots) -> None:
    for root in roots:
        check_nesting(root, _parts, lambda node: getattr(node, "span", None), around=around)


class TypeHierarchy:
    """Supertype chains of a domain's types, with `object` at the root."""

    def __init__(self, domain: ir.Domain):
        self.parent: dict[str, str | None] = {ir.OBJECT: None}
        self._chains: dict[str, tuple[str, ...]] = {}
        for t in domain.types:
            if t.name in self.parent and t.name != ir.OBJECT:
                raise TgcError(f"type '{t.name}' is declared twice", t.span)
            self.parent[t.name] = None if t.name == ir.OBJECT else (t.parent or ir.OBJECT)
        for t in domain.types:
            if t.parent and t.parent not in self.parent:
                raise TgcError(
                    f"unknown supertype '{t.parent}' of type '{t.name}'", t.span, did_you_mean(t.parent, self.parent)
                )
        for t in domain.types:
            seen = {t.name}
            up = self.parent[t.name]
            while up is not None:
                if up in seen:
                    raise TgcError(f"type '{t.name}' is its own supertype (cycle through '{up}')", t.span)
                seen.add(up)
                up = self.parent[up]

    def require(self, name: str, span: Span | None) -> None:
        if name not in self.parent:
            raise TgcError(f"unknown type '{name}'", span, did_you_mean(name, self.parent))

    def ancestors(self, name: str) -> tuple[str, ...]:
        """`name` and all its supertypes, nearest first (worked out once a type: every object
        of a large problem asks for its type's)."""
        chain = self._chains.get(name)
        if chain is None:
            found = []
            current: str | None = name
            while current is not None:
                found.append(current)
                current = self.parent.get(current)
            chain = self._chains[name] = tuple(found)
        return chain

    def is_subtype(self, name: str, of: str) -> bool:
        return of in self.ancestors(name)


class _Scope:
    """Names a formula may use: bound variables and typed constants/objects."""

    def __init__(self, domain: ir.Domain, types: TypeHierarchy, objects: dict[str, str]):
        self.domain = domain
        self.types = types
        self.objects = objects
        self.variables: dict[str, str] = {}

    def bind(self, params: Iterable[ir.TypedName], what: str) -> "_Scope":
        inner = _Scope(self.domain, self.types, self.objects)
        inner.variables = dict(self.variables)
        seen: set[str] = set()
        for p in params:
            check_name(p.name, p.span, what, variable=True)
            self.types.require(p.type, p.type_span or p.span)
            if p.name in seen:
                raise TgcError(f"{what} '{p.name}' is declared twice", p.span)
            seen.add(p.name)
            inner.variables[p.name] = p.type
        return inner

    def type_of(self, term: ir.Term) -> str:
        if isinstance(term, ir.Variable):
            if term.name not in self.variables:
                raise TgcError(f"unknown variable '{term.name}'", term.span, did_you_mean(term.name, self.variables))
            return self.variables[term.name]
        if term.name not in self.objects:
            what = "variable or constant" if self.variables else "object or constant"
            raise TgcError(
                f"unknown {what} '{term.name}'", term.span, did_you_mean(term.name, [*self.objects, *self.variables])
            )
        return self.objects[term.name]

    def atom(self, atom: ir.Atom) -> None:
        self.call("predicate", atom.predicate, atom.args, atom.span, self.domain.predicate(atom.predicate))

    def function_term(self, term: ir.FunctionTerm) -> None:
        self.call("function", term.function, term.args, term.span, self.domain.function(term.function))

    def call(self, what: str, name: str, args, span, declared: ir.Predicate | None) -> None:
        """`name(args)` against its declaration: it exists, and its arity and argument types fit."""
        if declared is None:
            if what == "function":
                declare, known = "(:functions ...)", [f.name for f in self.domain.functions]
            else:
                declare = "(:predicates ...)"
                known = [p.name for p in self.domain.predicates] + [d.predicate.name for d in self.domain.derived]
            raise TgcError(f"unknown {what} '{name}'", span, did_you_mean(name, known) or f"declare it in {declare}")
        if len(args) != declared.arity:
            signature = ", ".join(f"{p.name}: {p.type}" for p in declared.parameters)
            raise TgcError(
                f"{what} '{name}' takes {declared.arity} argument(s), got {len(args)}",
                span,
                f"it is declared as {name}({signature})",
            )
        for arg, param in zip(args, declared.parameters):
            arg_type = self.type_of(arg)
            if not self.types.is_subtype(arg_type, param.type):
                raise TgcError(
                    f"argument '{arg.name}' of '{name}' has type '{arg_type}', expected '{param.type}'",
                    arg.span or span,
                    f"'{param.name}' of {name} takes a {param.type}",
                )

    def formula(self, f: ir.Formula) -> None:
        if isinstance(f, ir.Atom):
            self.atom(f)
        elif isinstance(f, ir.Equals):
            self.type_of(f.left)
            self.type_of(f.right)
        elif isinstance(f, ir.Not):
            self.formula(f.operand)
        elif isinstance(f, (ir.And, ir.Or)):
            for operand in f.operands:
                self.formula(operand)
        elif isinstance(f, ir.Imply):
            self.formula(f.condition)
            self.formula(f.consequence)
        elif isinstance(f, (ir.Exists, ir.Forall)):
            self.bind(f.variables, "quantified variable").formula(f.body)
        else:  # pragma: no cover - the IR has no other node
            raise TypeError(f"not a formula: {f!r}")

    def effect(self, e: ir.Effect) -> None:
        if isinstance(e, ir.Literal):
            self.atom(e.atom)
            if any(d.predicate.name == e.atom.predicate for d in self.domain.derived):
                raise TgcError(
                    f"derived predicate '{e.atom.predicate}' cannot be changed by an effect",
                    e.span or e.atom.span,
                    "derived predicates follow from their definition; change the facts they are defined by",
                )
        elif isinstance(e, ir.When):
            self.formula(e.condition)
            for inner in e.effects:
                self.effect(inner)
        elif isinstance(e, ir.ForallEffect):
            scope = self.bind(e.variables, "quantified variable")
            for inner in e.effects:
                scope.effect(inner)
        else:  # pragma: no cover
            raise TypeError(f"not an effect: {e!r}")


def _declare(names: Iterable[ir.TypedName], what: str, types: TypeHierarchy, into: dict[str, str]) -> dict[str, str]:
    for n in names:
        types.require(n.type, n.type_span or n.span)
        if n.name in into:
            raise TgcError(f"{what} '{n.name}' is declared twice (or clashes with a constant)", n.span)
        into[n.name] = n.type
    return into


def check_domain(domain: ir.Domain) -> TypeHierarchy:
    """Raise a `TgcError` at the first ill-formed declaration of `domain`."""
    check_name(domain.name, domain.span, "domain")
    names = {t.name.lower() for t in domain.types}
    for t in domain.types:
        check_name(t.name, t.span, "type")
        if t.name.lower() in RESERVED_TYPES and t.name.lower() + "_" in names:
            raise TgcError(
                f"type '{t.name}' is written '{t.name}_' in PDDL (other readers reserve '{t.name}'), "
                f"and the domain has a type '{t.name}_' too",
                t.span,
                "rename one of them",
            )
    _check_names(domain.constants, "constant")
    for p in [*domain.predicates, *(d.predicate for d in domain.derived)]:
        check_name(p.name, p.span, "predicate")
    for axiom in domain.derived:
        _check_depth(axiom.span, axiom.body)
    for action in domain.actions:
        check_name(action.name, action.span, "action")
        _check_depth(action.span, action.precondition, *action.effects)
    types = TypeHierarchy(domain)
    constants = _declare(domain.constants, "constant", types, {})
    scope = _Scope(domain, types, constants)
    seen: set[str] = set()
    for p in [*domain.predicates, *(d.predicate for d in domain.derived), *domain.functions]:
        check_name(p.name, p.span, "function" if p in domain.functions else "predicate")
        if p.name in seen:
            raise TgcError(f"predicate or function '{p.name}' is declared twice", p.span)
        seen.add(p.name)
        scope.bind(p.parameters, f"parameter of '{p.name}'")
    for axiom in domain.derived:
        scope.bind(axiom.predicate.parameters, "parameter").formula(axiom.body)
    action_names: set[str] = set()
    for action in domain.actions:
        _check_action(action, scope, action_names)
    return types


def _check_action(action: ir.Action, scope: _Scope, seen: set[str]) -> None:
    if action.name in seen:
        raise TgcError(f"action '{action.name}' is declared twice", action.span)
    seen.add(action.name)
    inner = scope.bind(action.parameters, f"parameter of '{action.name}'")
    inner.formula(action.precondition)
    for e in action.effects:
        inner.effect(e)
    if isinstance(action.cost, ir.FunctionTerm):
        inner.function_term(action.cost)
    elif action.cost is not None and not (isinstance(action.cost, int) and action.cost >= 0):
        raise TgcError(f"action '{action.name}' costs {action.cost!r}", action.span, "a cost is an integer, 0 or more")


def _signature(fact: ir.Atom, objects: dict[str, str]) -> tuple[str, ...] | None:
    """The fact's predicate and its arguments' types, where every argument is a known object."""
    types = [fact.predicate]
    for term in fact.args:
        if type(term) is not ir.Constant or term.name not in objects:
            return None
        types.append(objects[term.name])
    return tuple(types)


def check_problem(problem: ir.Problem, domain: ir.Domain) -> None:
    """Raise a `TgcError` at the first object, fact or goal of `problem` that `domain` rejects."""
    check_name(problem.name, problem.span, "problem")
    _check_names(problem.objects, "object")
    _check_depth(problem.span, problem.goal)
    types = TypeHierarchy(domain)
    objects = _declare(domain.constants, "constant", types, {})
    _declare(problem.objects, "object", types, objects)
    scope = _Scope(domain, types, objects)
    derived = {d.predicate.name for d in domain.derived}
    passed: set[tuple[str, ...]] = set()  # predicates with argument types a fact has passed with
    for fact in problem.init:
        if fact.predicate in derived:
            raise TgcError(f"derived predicate '{fact.predicate}' cannot be set in the initial state", fact.span)
        signature = _signature(fact, objects)
        if signature is not None and signature in passed:
            continue  # a fact like one checked already: a bound scene's 60,000 are of a few dozen kinds
        scope.atom(fact)
        if any(isinstance(a, ir.Variable) for a in fact.args):
            raise TgcError("initial facts take objects, not variables", fact.span)
        if signature is not None:
            passed.add(signature)
    given: set[tuple] = set()
    for term, value in problem.function_values:
        scope.function_term(term)
        key = (term.function, *(a.name for a in term.args))
        if key in given:
            raise TgcError(f"({' '.join(key)}) is given two values", term.span)
        given.add(key)
        if not isinstance(value, int) or value < 0:
            raise TgcError(f"({' '.join(key)}) = {value!r}", term.span, "a function value is an integer, 0 or more")
    scope.formula(problem.goal)
