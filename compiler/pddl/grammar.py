"""The PDDL grammar (pddl.lark) and its transformer to the IR, for domains and for problems
the fast reader (problems.py) declines.

The grammar is parsed LALR with the transformer applied during parsing, so no parse tree is
built. Names are lower-cased, since PDDL is case-insensitive.
"""

from __future__ import annotations

import dataclasses
import threading
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from lark import Lark, Token, Transformer
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from tgc import ir
from tgc.errors import Source, Span, TgcError, warn
from tgc.limits import check_int_size, check_parentheses
from tgc.pddl.either import compile_either, either_name
from tgc.pddl.requirements import UNSUPPORTED_REQUIREMENTS

CLASSICAL = "tgc plans classical problems: STRIPS/ADL, derived predicates and action costs (:action-costs)"


@dataclass(frozen=True)
class _Increase:
    """`(increase (total-cost) cost)` while effects are read; the action keeps it as its cost."""

    cost: ir.Cost
    span: Span


def _merged_rules(rules: list[ir.DerivedPredicate]) -> list[ir.DerivedPredicate]:
    """Several `:derived` rules for one predicate (PDDL 2.2 allows it) as one: the disjunction of
    their bodies, over parameters named afresh so no rule's quantifier captures another's."""
    by_name: dict[str, list[ir.DerivedPredicate]] = {}
    for rule in rules:
        by_name.setdefault(rule.predicate.name, []).append(rule)
    out = []
    for name, group in by_name.items():
        first = group[0]
        if len(group) == 1:
            out.append(first)
            continue
        arity = len(first.predicate.parameters)
        for rule in group[1:]:
            if len(rule.predicate.parameters) != arity:
                raise TgcError(
                    f"derived predicate '{name}' has {arity} parameter(s) in its first rule, "
                    f"{len(rule.predicate.parameters)} here",
                    rule.span,
                )
        fresh = [f"tgc-derived-{i}" for i in range(arity)]
        bodies = []
        for rule in group:
            mapping = {p.name: n for p, n in zip(rule.predicate.parameters, fresh)}
            bodies.append(
                ir.map_terms(
                    rule.body,
                    lambda t, m=mapping: (
                        ir.Variable(m[t.name], t.span) if isinstance(t, ir.Variable) and t.name in m else t
                    ),
                )
            )
        parameters = tuple(dataclasses.replace(p, name=n) for p, n in zip(first.predicate.parameters, fresh))
        predicate = dataclasses.replace(first.predicate, parameters=parameters)
        out.append(ir.DerivedPredicate(predicate, ir.combine(ir.Or, bodies), first.span))
    return out


class _ToIR(Transformer):
    """Callbacks run by the LALR parser as it reduces each rule."""

    def __init__(self, source: Source):
        super().__init__(visit_tokens=False)
        self.source = source
        self.eithers: dict[str, tuple[str, ...]] = {}

    def _span(self, token: Token) -> Span:
        return Span(self.source, token.line, token.column, len(token.value))

    def _typed(self, items: list) -> list[ir.TypedName]:
        """`a b - t c` → a: t, b: t, c: object."""
        out: list[ir.TypedName] = []
        pending: list[Token] = []
        for item in items:
            if isinstance(item, Token):
                pending.append(item)
            else:
                type_name, type_span = item
                out += [ir.TypedName(t.value.lower().lstrip("?"), type_name, self._span(t), type_span) for t in pending]
                pending = []
        return out + [ir.TypedName(t.value.lower().lstrip("?"), ir.OBJECT, self._span(t)) for t in pending]

    # declarations
    def type(self, children):
        return children[0].value.lower(), self._span(children[0])

    def either(self, children):
        """`(either a b)`: a name of its own for now, compiled away with the domain (pddl/either.py)."""
        members = [c.value.lower() for c in children]
        name = either_name(members)
        self.eithers[name] = tuple(dict.fromkeys(members))
        return name, self._span(children[0])

    typed_variables = _typed

    def typed_list(self, children):
        """Objects, constants and types: of one type each, never `(either ...)`."""
        listed = self._typed(children)
        for item in listed:
            if item.type in self.eithers:
                raise TgcError(
                    f"'{item.name}' is declared of an (either ...) type",
                    item.type_span or item.span,
                    "(either ...) types parameters and variables; an object, constant or type has one type",
                )
        return listed

    def predicate_decl(self, children):
        """A predicate's declaration: it names arity and types only, so a parameter name it repeats
        (`(in ?obj ?obj)`, as logistics00 writes it) is renamed, with a warning."""
        name, params = children
        seen: set[str] = set()
        renamed = []
        for p in params:
            if p.name in seen:
                new = next(f"{p.name}-{k}" for k in range(2, len(params) + 2) if f"{p.name}-{k}" not in seen)
                warn(f"predicate '{name.value}' repeats parameter ?{p.name}", p.span, f"read as ?{new}: rename it")
                p = dataclasses.replace(p, name=new)
            seen.add(p.name)
            renamed.append(p)
        return ir.Predicate(name.value.lower(), tuple(renamed), self._span(name))

    def requirements(self, children):
        for token in children:
            what = UNSUPPORTED_REQUIREMENTS.get(token.value.lower())
            if what:
                raise TgcError(f"requirement {token.value} ({what}) is not supported", self._span(token), CLASSICAL)
        return ("requirements", [c.value.lower() for c in children])

    def function_decl(self, children):
        declared, *result = children
        if result and result[0].value.lower() != "number":
            raise TgcError(
                f"function '{declared.name}' has type '{result[0].value}'; only numeric functions are supported",
                self._span(result[0]),
                CLASSICAL,
            )
        return declared

    def functions(self, children):
        return ("functions", children)

    def types(self, children):
        return ("types", [ir.Type(t.name, t.type, t.type_span or t.span) for t in children[0]])

    def constants(self, children):
        return ("constants", children[0])

    def predicates(self, children):
        return ("predicates", children)

    def parameters(self, children):
        return ("parameters", tuple(children[0]))

    def precondition(self, children):
        return ("precondition", children[0])

    def effect(self, children):
        return ("effect", children[0])

    def action(self, children):
        name, *parts = children
        found = dict(parts)
        effects = found.get("effect", ())
        costs = [e for e in effects if isinstance(e, _Increase)]
        if len(costs) > 1:
            raise TgcError(f"action '{name.value}' increases total-cost twice", costs[1].span, "give it one cost")
        return (
            "actions",
            ir.Action(
                name.value.lower(),
                found.get("parameters", ()),
                found.get("precondition", ir.TRUE),
                tuple(e for e in effects if not isinstance(e, _Increase)),
                self._span(name),
                costs[0].cost if costs else None,
            ),
        )

    def derived(self, children):
        name, params, body = children
        return (
            "derived",
            ir.DerivedPredicate(
                ir.Predicate(name.value.lower(), tuple(params), self._span(name)), body, self._span(name)
            ),
        )

    def _domain_ir(self, **fields) -> ir.Domain:
        """The domain, its `(either ...)` types compiled away (they were the reader's own names)."""
        eithers, self.eithers = self.eithers, {}
        return compile_either(ir.Domain(**fields), eithers)

    def domain(self, children):
        name, *parts = children
        found: dict[str, list] = {
            "types": [],
            "constants": [],
            "predicates": [],
            "functions": [],
            "actions": [],
            "derived": [],
        }
        for key, value in parts:
            if key == "requirements":
                continue
            found[key] += value if isinstance(value, list) else [value]
        found["derived"] = _merged_rules(found["derived"])
        derived_names = {d.predicate.name for d in found["derived"]}
        return self._domain_ir(
            name=name.value.lower(),
            types=tuple(t for t in found["types"] if t.name != ir.OBJECT),
            constants=tuple(found["constants"]),
            predicates=tuple(p for p in found["predicates"] if p.name not in derived_names),
            actions=tuple(found["actions"]),
            derived=tuple(found["derived"]),
            span=self._span(name),
            functions=tuple(f for f in found["functions"] if f.name != ir.TOTAL_COST),
        )

    # formulas
    def constant(self, children):
        t = children[0]
        return ir.Constant(t.value.lower(), self._span(t))

    def variable(self, children):
        t = children[0]
        return ir.Variable(t.value[1:].lower(), self._span(t))

    def atomic_formula(self, children):
        name, *args = children
        return ir.Atom(name.value.lower(), tuple(args), self._span(name))

    def empty_and(self, _):
        return ir.TRUE

    def and_(self, children):
        return ir.combine(ir.And, children)

    def or_(self, children):
        return ir.combine(ir.Or, children)

    def not_(self, children):
        return ir.Not(children[0])

    def imply(self, children):
        return ir.Imply(children[0], children[1])

    def exists(self, children):
        return ir.Exists(tuple(children[0]), children[1])

    def forall(self, children):
        return ir.Forall(tuple(children[0]), children[1])

    def equals(self, children):
        return ir.Equals(children[0], children[1])

    # effects (each callback gives a tuple of effects)
    def empty_effect(self, _):
        return ()

    def and_effect(self, children):
        return tuple(e for c in children for e in c)

    def add(self, children):
        return (ir.Literal(children[0], False, children[0].span),)

    def delete(self, children):
        return (ir.Literal(children[0], True, children[0].span),)

    def forall_effect(self, children):
        return (ir.ForallEffect(tuple(children[0]), self._unconditional_cost(children[1])),)

    def when(self, children):
        return (ir.When(children[0], self._unconditional_cost(children[1])),)

    def _unconditional_cost(self, effects: tuple) -> tuple:
        for e in effects:
            if isinstance(e, _Increase):
                raise TgcError(
                    "total-cost is increased inside a conditional or universal effect",
                    e.span,
                    "an action's cost must be one unconditional (increase (total-cost) ...)",
                )
        return effects

    # action costs
    def number(self, children):
        token = children[0]
        if not token.value.isdigit():
            raise TgcError(
                f"the number {token.value} is not a whole number of 0 or more",
                self._span(token),
                "action costs and function values are non-negative integers (as Fast Downward takes them)",
            )
        check_int_size(token.value, self._span(token))
        return int(token.value), self._span(token)

    def function_term(self, children):
        name, *args = children
        return ir.FunctionTerm(name.value.lower(), tuple(args), self._span(name))

    def arithmetic(self, children):
        raise TgcError("numeric expressions are not supported", self._numeric_span(children[0]), CLASSICAL)

    def numeric_condition(self, children):
        raise TgcError(
            f"numeric condition ({children[0].value} ...): numeric fluents are not supported",
            self._span(children[0]),
            CLASSICAL,
        )

    def numeric_effect(self, children):
        raise TgcError(
            f"numeric effect ({children[0].value} ...): numeric fluents are not supported",
            self._span(children[0]),
            CLASSICAL,
        )

    def _numeric_span(self, value) -> Span | None:
        return value[1] if isinstance(value, tuple) else getattr(value, "span", None)

    def increase(self, children):
        target, value = children
        if target.function != ir.TOTAL_COST or target.args:
            raise TgcError(
                f"({target.function} ...) is increased: numeric fluents other than total-cost are not supported",
                target.span,
                CLASSICAL,
            )
        cost = value[0] if isinstance(value, tuple) else value
        return (_Increase(cost, target.span),)

    def function_value(self, children):
        term, token = children
        value, _ = self.number([token])
        if any(isinstance(a, ir.Variable) for a in term.args):
            raise TgcError("initial function values take objects, not variables", term.span)
        return ("value", term, value)

    def metric(self, children):
        direction, term = children
        if direction.value.lower() != "minimize" or term.function != ir.TOTAL_COST or term.args:
            raise TgcError(
                f"metric {direction.value} ({term.function}) is not supported",
                self._span(direction),
                "tgc minimises total-cost: (:metric minimize (total-cost))",
            )
        return ("metric", True)

    # problems
    def problem_domain(self, children):
        return ("domain", children[0].value.lower())

    def objects(self, children):
        return ("objects", tuple(children[0]))

    def init(self, children):
        facts = tuple(c for c in children if isinstance(c, ir.Atom))
        values = tuple((c[1], c[2]) for c in children if isinstance(c, tuple) and c[1].function != ir.TOTAL_COST)
        return ("init", (facts, values))

    def goal(self, children):
        return ("goal", children[0])

    def problem(self, children):
        name, *parts = children
        found = dict(p for p in parts if p[0] != "requirements")
        return ir.Problem(
            name.value.lower(),
            found.get("domain", ""),
            found.get("objects", ()),
            found.get("init", ((), ()))[0],
            found.get("goal", ir.TRUE),
            self._span(name),
            metric=found.get("metric", False),
            function_values=found.get("init", ((), ()))[1],
        )

    def start(self, children):
        return children[0]


@lru_cache(maxsize=1)
def _parser() -> tuple[Lark, _ToIR]:
    """One parser for the process; its transformer is pointed at each source in turn."""
    transformer = _ToIR(Source("", ""))
    grammar = Path(__file__).with_name("pddl.lark").read_text()
    return Lark(grammar, parser="lalr", lexer="basic", transformer=transformer, cache=True), transformer


_parse_lock = threading.Lock()


def parse(source: Source):
    check_parentheses(source)
    parser, transformer = _parser()
    with _parse_lock:
        transformer.source = source
        try:
            return parser.parse(source.text)
        except UnexpectedInput as exc:
            raise _syntax_error(exc, source) from None


def _syntax_error(exc: UnexpectedInput, source: Source) -> TgcError:
    if isinstance(exc, UnexpectedToken) and exc.token.type != "$END":
        span = Span(source, exc.token.line, exc.token.column, len(exc.token.value))
        found = f"'{exc.token.value}'"
    elif isinstance(exc, UnexpectedCharacters):
        span = Span(source, exc.line, exc.column)
        found = f"character '{source.text[exc.pos_in_stream]}'"
    else:
        lines = source.text.rstrip().splitlines() or [""]
        span = Span(source, len(lines), max(1, len(lines[-1])))
        found = "end of file"
    expected = sorted(getattr(exc, "expected", None) or getattr(exc, "allowed", None) or [])
    readable = [e.strip('"') for e in expected if not e.startswith("__")][:8]
    message = f"PDDL syntax error: unexpected {found}"
    if readable:
        message += "; expected " + ", ".join(readable)
    section = isinstance(exc, UnexpectedToken) and exc.token.value.startswith(":")
    if section and exc.token.value.lower() == ":durative-action":
        return TgcError("durative actions (:durative-actions) are not supported", span, CLASSICAL)
    hint = (
        "is a parenthesis missing or extra?"
        if section or found in ("end of file", "')'", "'('")
        else (
            "tgc reads STRIPS/ADL PDDL with typing, quantifiers, conditional effects, derived "
            "predicates and action costs; other numeric fluents and durative actions are not supported"
        )
    )
    if isinstance(exc, UnexpectedEOF):
        hint = "a parenthesis is not closed"
    return TgcError(message, span, hint)
