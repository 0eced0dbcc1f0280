"""A fast reader for the usual shape of PDDL problem files: objects, init facts (and the
function values of action costs), a goal that is a conjunction of (negated) atoms and a metric
of total cost, which is every Taskography problem and most of the IPC's.

Reading a problem is most of `tgc plan`'s own work on a scrubbed problem, and thousands of init
facts are thousands of tokens through Lark's lexer and parser. This reader tokenizes with one
regular expression and builds the same IR, spans included. It declines (returns None) at
anything else, a syntax error included, and the grammar (reader.py) then reads the file, so
errors and less usual problems read exactly as before; tests check both give the same IR on
the shared problems.
"""

from __future__ import annotations

import re

from tgc import ir
from tgc.errors import Source, Span
from tgc.ir.check import PDDL_KEYWORDS
from tgc.limits import MAX_INT_DIGITS
from tgc.pddl.requirements import UNSUPPORTED_REQUIREMENTS

_TOKEN = re.compile(r";[^\n]*|[()]|[^\s();]+")
_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*")
_REQUIREMENT = re.compile(r":[A-Za-z][A-Za-z0-9_\-]*")
_WHOLE_NUMBER = re.compile(r"[0-9]+")  # ASCII, as the grammar's NUMBER (str.isdigit takes "²" and "٣")


class _Declined(Exception):
    pass


class _Tokens:
    def __init__(self, source: Source):
        self.source = source
        self.items = [(m.group(), m.start()) for m in _TOKEN.finditer(source.text) if m.group()[0] != ";"]
        self.at = 0

    def next(self) -> str:
        if self.at >= len(self.items):
            raise _Declined
        self.at += 1
        return self.items[self.at - 1][0]

    def peek(self) -> str:
        if self.at >= len(self.items):
            raise _Declined
        return self.items[self.at][0]

    def expect(self, text: str) -> None:
        if self.next().lower() != text:
            raise _Declined

    def name(self) -> tuple[str, Span]:
        """The next token as a NAME of the grammar, lower-cased, with its span."""
        token, offset = self.items[self.at] if self.at < len(self.items) else ("", 0)
        if not _NAME.fullmatch(token):
            raise _Declined
        self.at += 1
        return token.lower(), self.span(offset, len(token))

    def span(self, offset: int, length: int) -> Span:
        return Span(self.source, *self.source.position(offset), length)


def read_problem(source: Source) -> ir.Problem | None:
    """The problem `source` defines, or None where this reader declines (see the docstring)."""
    tokens = _Tokens(source)
    try:
        for word in ("(", "define", "(", "problem"):
            tokens.expect(word)
        name, span = tokens.name()
        tokens.expect(")")
        found: dict[str, object] = {}
        while tokens.peek() == "(":
            tokens.next()
            section = tokens.next().lower()
            if section in found or section not in _SECTIONS:
                raise _Declined
            found[section] = _SECTIONS[section](tokens)
            tokens.expect(")")
        tokens.expect(")")
        if tokens.at != len(tokens.items):
            raise _Declined
    except _Declined:
        return None
    facts, values = found.get(":init", ((), ()))
    return ir.Problem(
        name,
        found.get(":domain", ""),
        found.get(":objects", ()),
        facts,
        found.get(":goal", ir.TRUE),
        span,
        metric=found.get(":metric", False),
        function_values=values,
    )


def _domain(tokens: _Tokens) -> str:
    return tokens.name()[0]


def _requirements(tokens: _Tokens) -> None:
    while tokens.peek() != ")":
        token = tokens.next()
        if not _REQUIREMENT.fullmatch(token) or token.lower() in UNSUPPORTED_REQUIREMENTS:
            raise _Declined  # the grammar's reader says why


def _objects(tokens: _Tokens) -> tuple[ir.TypedName, ...]:
    """`a b - t c` → a: t, b: t, c: object."""
    out: list[ir.TypedName] = []
    pending: list[tuple[str, Span]] = []
    while tokens.peek() != ")":
        if tokens.peek() == "-":
            tokens.next()
            type_name, type_span = tokens.name()
            out += [ir.TypedName(n, type_name, s, type_span) for n, s in pending]
            pending = []
        else:
            pending.append(tokens.name())
    return tuple(out + [ir.TypedName(n, ir.OBJECT, s) for n, s in pending])


def _named(tokens: _Tokens) -> tuple[str, tuple[ir.Constant, ...], Span]:
    """`(p a b)` (an atom, or a function term) after its "(" has been read: name, args, span."""
    name, span = tokens.name()
    if name in PDDL_KEYWORDS:
        raise _Declined  # a keyword where the grammar wants a name: let it say so
    args = []
    while tokens.peek() != ")":
        args.append(ir.Constant(*tokens.name()))
    tokens.next()
    return name, tuple(args), span


def _atom(tokens: _Tokens) -> ir.Atom:
    return ir.Atom(*_named(tokens))


def _init(tokens: _Tokens) -> tuple[tuple[ir.Atom, ...], tuple[tuple[ir.FunctionTerm, int], ...]]:
    """The facts, and the function values but total-cost's (`(= (road-length a b) 5)`)."""
    facts, values = [], []
    while tokens.peek() == "(":
        tokens.next()
        if tokens.peek() != "=":
            facts.append(_atom(tokens))
            continue
        tokens.next()
        tokens.expect("(")
        term = ir.FunctionTerm(*_named(tokens))
        number = tokens.next()
        if not _WHOLE_NUMBER.fullmatch(number) or len(number.lstrip("0")) > MAX_INT_DIGITS:
            raise _Declined  # the grammar's reader says what is wrong with it
        tokens.expect(")")
        if term.function != ir.TOTAL_COST:
            values.append((term, int(number)))
    return tuple(facts), tuple(values)


def _metric(tokens: _Tokens) -> bool:
    """`minimize (total-cost)`, the one metric tgc plans with (the grammar's reader refuses others)."""
    for word in ("minimize", "(", ir.TOTAL_COST, ")"):
        tokens.expect(word)
    return True


def _goal(tokens: _Tokens) -> ir.Formula:
    tokens.expect("(")
    if tokens.peek().lower() == "and":
        tokens.next()
        parts = []
        while tokens.peek() == "(":
            tokens.next()
            parts.append(_literal(tokens))
        tokens.expect(")")
        return ir.combine(ir.And, parts)
    return _literal(tokens)


def _literal(tokens: _Tokens) -> ir.Formula:
    """An atom or a negated atom, after its "(" has been read."""
    if tokens.peek().lower() == "not":
        tokens.next()
        tokens.expect("(")
        atom = _atom(tokens)
        tokens.expect(")")
        return ir.Not(atom)
    return _atom(tokens)


_SECTIONS = {
    ":domain": _domain,
    ":requirements": _requirements,
    ":objects": _objects,
    ":init": _init,
    ":goal": _goal,
    ":metric": _metric,
}
