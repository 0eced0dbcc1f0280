"""Parsing the expression strings of a YAML spec into IR formulas, effects and parameters.

One Lark LALR grammar (expressions.lark) with a start rule per kind of string. The builder
walks the parse tree with two environments: the compile-time values of a spec family
(`n`, `max_item_slots`, ...) that fill `{...}` in names and drive `all(... for k in 1..n)`,
and the variables in scope, which decide whether a name is a variable or a constant.
"""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable, Iterator, Protocol

from lark import Lark, Token, Tree
from lark.exceptions import UnexpectedEOF, UnexpectedInput, UnexpectedToken

from tgc import ir
from tgc.errors import Source, Span, TgcError, did_you_mean
from tgc.limits import check_nesting, checked_int

KEYWORDS = ("and", "or", "not", "implies", "forall", "exists", "when", "all", "any", "for", "in", "true", "false")


@lru_cache(maxsize=1)
def _parser() -> Lark:
    grammar = (Path(__file__).with_name("expressions.lark")).read_text()
    return Lark(
        grammar,
        parser="lalr",
        lexer="basic",
        propagate_positions=True,
        start=["formula", "effect", "parameters", "foreach", "value", "name"],
        cache=True,  # the parse table, in the temp folder: start-up in milliseconds, not 0.1 s
    )


class Locator(Protocol):
    def span(self, offset: int, length: int = 1) -> Span: ...


class TextSpan:
    """Locator for a string that is a whole source of its own (a --param value, a test)."""

    def __init__(self, source: Source, base: int = 0):
        self.source, self.base = source, base

    def span(self, offset: int, length: int = 1) -> Span:
        line, column = self.source.position(self.base + offset)
        return Span(self.source, line, column, length)


class Shifted:
    """Locator for a substring that starts `shift` characters into another located string."""

    def __init__(self, outer: Locator, shift: int):
        self.outer, self.shift = outer, shift

    def span(self, offset: int, length: int = 1) -> Span:
        return self.outer.span(self.shift + offset, length)


_READABLE = {
    "LPAR": "'('",
    "RPAR": "')'",
    "COMMA": "','",
    "COLON": "':'",
    "NAME": "a name",
    "INT": "a number",
    "STRING": "a string",
    "$END": "the end",
    "LSQB": "'['",
    "RSQB": "']'",
    "__ANON_0": "'->'",
    "EQUAL": "'=='",
    "NOTEQUAL": "'!='",
}


def _describe_expected(expected: set[str]) -> str:
    names = sorted({_READABLE.get(t, f"'{t.lower()}'" if t.isalpha() else t) for t in expected})
    return ", ".join(names[:8]) + (", ..." if len(names) > 8 else "")


def _syntax_error(exc: UnexpectedInput, text: str, where: Locator, what: str) -> TgcError:
    offset = getattr(exc, "pos_in_stream", None)
    if isinstance(exc, UnexpectedToken) and exc.token.type == "$END" or isinstance(exc, UnexpectedEOF):
        offset = max(0, len(text.rstrip()) - 1)
        found = "the end of the text"
    elif isinstance(exc, UnexpectedToken):
        offset = exc.token.start_pos
        found = f"'{exc.token.value}'"
    else:
        offset = offset or 0
        found = f"character '{text[offset]}'" if offset < len(text) else "the end"
    hint = None
    near = text[offset : offset + 2]
    if near.startswith("?"):
        hint = "variables are written without '?' in YAML specs: inroom(a, r)"
    elif near.startswith("=") and not near.startswith("=="):
        hint = "equality is written '==', inequality '!='"
    elif near in ("&&", "||") or near.startswith("!"):
        hint = "use the words and, or, not"
    elif isinstance(exc, UnexpectedToken) and exc.token.value in KEYWORDS:
        hint = f"'{exc.token.value}' is a keyword and cannot be used as a name here"
    expected = getattr(exc, "expected", None) or getattr(exc, "allowed", None)
    message = f"syntax error in {what}: unexpected {found}"
    if expected:
        message += f"; expected {_describe_expected(set(expected))}"
    return TgcError(message, where.span(offset), hint or _grammar_hint(what))


def _grammar_hint(what: str) -> str:
    examples = {
        "formula": "a formula looks like: inroom(a, r) and not holdsany(a)",
        "effect": "an effect looks like: holds(a, i) and not holdsany(a)",
        "parameters": "parameters look like: a: agent, r1, r2: room",
        "foreach": "a loop looks like: for n in 1..max_item_slots",
        "value": "a value looks like: n + 1, word(n) or item_sizes[n - 1]",
        "name": "a name is letters, digits and '_' (and '-' between letters)",
    }
    return examples[what]


def parse(text: str, start: str, where: Locator) -> Tree:
    """The parse tree of `text` from rule `start`, nested at most MAX_NESTING levels (the
    builder below recurses over it)."""
    try:
        tree = _parser().parse(text, start=start)
    except UnexpectedInput as exc:
        raise _syntax_error(exc, text, where, start) from None
    check_nesting(tree, _subtrees, lambda t: where.span(t.meta.start_pos) if not t.meta.empty else None)
    return tree


def _subtrees(tree: Tree) -> list[Tree]:
    return [child for child in tree.children if isinstance(child, Tree)]


# ---------------------------------------------------------------- compile-time values


def _word(n: int) -> str:
    words = (
        "zero one two three four five six seven eight nine ten eleven twelve thirteen "
        "fourteen fifteen sixteen seventeen eighteen nineteen twenty"
    ).split()
    if not isinstance(n, int) or not 0 <= n < len(words):
        raise ValueError(f"word() knows the numbers 0..{len(words) - 1}, not {n!r}")
    return words[n]


LOOP_LIMIT = 10_000
FUNCTIONS: dict[str, Callable[[Any], Any]] = {"word": _word, "len": len, "str": str}


class Builder:
    """Turns parse trees into IR, with compile-time `env` and the variables in scope."""

    def __init__(self, where: Locator, env: dict[str, Any], variables: frozenset[str] = frozenset()):
        self.where = where
        self.env = env
        self.variables = variables

    def with_env(self, env: dict[str, Any] | None = None, variables: frozenset[str] | None = None) -> "Builder":
        return Builder(self.where, self.env if env is None else env, self.variables if variables is None else variables)

    def span(self, node: Tree | Token) -> Span | None:
        if isinstance(node, Token):
            return self.where.span(node.start_pos, len(node.value))
        meta = node.meta
        if getattr(meta, "empty", True):
            return None
        return self.where.span(meta.start_pos, meta.end_pos - meta.start_pos)

    # -------------------------------------------------------- names and values

    def name(self, token: Token) -> str:
        """The name a NAME token stands for, with its {value} parts filled in."""
        text = token.value
        if "{" not in text:
            return text.lower()
        out, index = [], 0
        for m in re.finditer(r"\{([^{}]*)\}", text):
            out.append(text[index : m.start()])
            inner = Shifted(self.where, token.start_pos + m.start() + 1)
            value = self.value(parse(m.group(1), "value", inner), inner)
            if isinstance(value, bool) or not isinstance(value, (int, str)):
                raise TgcError(
                    f"'{{{m.group(1)}}}' gives {value!r}; a name part must be a number or a string",
                    inner.span(0, len(m.group(1))),
                )
            out.append(str(value))
            index = m.end()
        out.append(text[index:])
        name = "".join(out).lower()
        if not re.fullmatch(r"[a-z_][a-z0-9_\-]*", name):
            raise TgcError(f"'{text}' gives '{name}', which is not a valid name", self.span(token))
        return name

    def value(self, tree: Tree | Token, where: Locator | None = None) -> Any:
        where = where or self.where
        kind = tree.data if isinstance(tree, Tree) else None
        ch = tree.children if isinstance(tree, Tree) else []

        def fail(message: str, hint: str | None = None) -> TgcError:
            meta = tree.meta
            return TgcError(message, where.span(meta.start_pos, meta.end_pos - meta.start_pos), hint)

        if kind == "int_value":
            return checked_int(ch[0], where.span(ch[0].start_pos, len(ch[0])))
        if kind == "str_value":
            return ch[0][1:-1]
        if kind == "ref_value":
            if ch[0].value not in self.env:
                raise fail(
                    f"unknown name '{ch[0].value}' in a compile-time value",
                    did_you_mean(ch[0].value, self.env)
                    or "declare it under 'parameters:' or loop over it with 'foreach: for NAME in A..B'",
                )
            return self.env[ch[0].value]
        if kind == "call_value":
            function = FUNCTIONS.get(ch[0].value)
            if function is None:
                raise fail(f"unknown function '{ch[0].value}'", did_you_mean(ch[0].value, FUNCTIONS))
            try:
                return function(self.value(ch[1], where))
            except (TypeError, ValueError) as exc:
                raise fail(f"{ch[0].value}(): {exc}") from None
        if kind == "index_value":
            sequence, index = self.value(ch[0], where), self.value(ch[1], where)
            if not isinstance(sequence, (list, str)) or not isinstance(index, int):
                raise fail("only a list can be indexed, and only by a number")
            if not -len(sequence) <= index < len(sequence):
                raise fail(
                    f"index {index} is out of range: the list has {len(sequence)} entries",
                    "give the list more entries, e.g. with --param NAME=[a, b, c, d]",
                )
            return sequence[index]
        if kind == "neg_value":
            return -self._number(ch[0], where, fail)
        if kind in ("add_value", "sub_value", "mul_value", "div_value"):
            a, b = self._number(ch[0], where, fail), self._number(ch[1], where, fail)
            if kind == "div_value" and b == 0:
                raise fail("division by zero")
            if kind == "add_value":
                return a + b
            if kind == "sub_value":
                return a - b
            return a * b if kind == "mul_value" else a // b
        raise fail("not a value")  # pragma: no cover - the grammar has no other value

    def _number(self, tree: Tree, where: Locator, fail: Callable[..., TgcError]) -> int:
        value = self.value(tree, where)
        if isinstance(value, bool) or not isinstance(value, int):
            raise fail(f"arithmetic needs numbers, got {value!r}")
        return value

    def loops(self, comprehension: Tree) -> Iterator[dict[str, Any]]:
        """Every compile-time environment of a `for k in a..b for ...` comprehension."""
        ch = comprehension.children
        produced = 0

        def bound(tree: Tree, env: dict[str, Any]) -> int:
            inner = self.with_env(env)
            return inner._number(tree, self.where, lambda m, h=None: TgcError(m, inner.span(tree), h))

        def expand(i: int, env: dict[str, Any]) -> Iterator[dict[str, Any]]:
            nonlocal produced
            if i == len(ch):
                produced += 1
                if produced > LOOP_LIMIT:
                    raise TgcError(
                        f"this loop makes more than {LOOP_LIMIT} copies",
                        self.span(comprehension),
                        "compile-time loops are for small families; check the ranges",
                    )
                yield env
                return
            var, rng = ch[i], ch[i + 1]
            low, high = (bound(v, env) for v in rng.children)
            for k in range(low, min(high, low + LOOP_LIMIT) + 1):
                yield from expand(i + 2, {**env, var.value: k})

        yield from expand(0, self.env)

    def foreach(self, tree: Tree) -> list[dict[str, Any]]:
        return list(self.loops(tree.children[0]))

    # -------------------------------------------------------- terms and formulas

    def term(self, tree: Tree):
        token = tree.children[0]
        name, span = self.name(token), self.span(token)
        return ir.Variable(name, span) if name in self.variables else ir.Constant(name, span)

    def atom(self, tree: Tree) -> ir.Atom:
        head, *args = tree.children
        return ir.Atom(self.name(head), tuple(self.term(a) for a in args if a is not None), self.span(tree))

    def binders(self, tree: Tree) -> tuple[ir.TypedName, ...]:
        out = []
        for group in tree.children:
            names, type_token = group.children
            type_name = self.name(type_token)
            out += [ir.TypedName(self.name(n), type_name, self.span(n), self.span(type_token)) for n in names.children]
        return tuple(out)

    def formula(self, tree: Tree | Token) -> ir.Formula:
        kind, ch, span = tree.data, tree.children, self.span(tree)
        if kind in ("atom", "bare_atom"):
            return self.atom(tree)
        if kind == "conjunction":
            return ir.combine(ir.And, [self.formula(c) for c in ch], span)
        if kind == "disjunction":
            return ir.combine(ir.Or, [self.formula(c) for c in ch], span)
        if kind == "negation":
            return ir.Not(self.formula(ch[0]), span)
        if kind == "imply":
            return ir.Imply(self.formula(ch[0]), self.formula(ch[1]), span)
        if kind == "equals":
            return ir.Equals(self.term(ch[0]), self.term(ch[1]), span)
        if kind == "not_equals":
            return ir.Not(ir.Equals(self.term(ch[0]), self.term(ch[1]), span), span)
        if kind == "true":
            return ir.TRUE
        if kind == "false":
            return ir.FALSE
        if kind in ("forall", "exists"):
            bound = self.binders(ch[0])
            body = self.with_env(variables=self.variables | {b.name for b in bound}).formula(ch[1])
            return (ir.Forall if kind == "forall" else ir.Exists)(bound, body, span)
        if kind in ("repeat_all", "repeat_any"):
            parts = [self.with_env(env).formula(ch[0]) for env in self.loops(ch[1])]
            return ir.combine(ir.And if kind == "repeat_all" else ir.Or, parts, span)
        raise TgcError(f"'{kind}' is not a formula", span)  # pragma: no cover

    # -------------------------------------------------------- effects and parameters

    def effects(self, tree: Tree) -> tuple[ir.Effect, ...]:
        kind, ch, span = tree.data, tree.children, self.span(tree)
        if kind == "effect":
            return tuple(e for c in ch for e in self.effects(c))
        if kind == "add":
            return (ir.Literal(self.atom(ch[0]), False, span),)
        if kind == "delete":
            return (ir.Literal(self.atom(ch[0]), True, span),)
        if kind == "when":
            return (ir.When(self.formula(ch[0]), self.effects(ch[1]), span),)
        if kind == "forall_effect":
            bound = self.binders(ch[0])
            inner = self.with_env(variables=self.variables | {b.name for b in bound})
            return (ir.ForallEffect(bound, inner.effects(ch[1]), span),)
        if kind == "repeat_effect":
            return tuple(e for env in self.loops(ch[1]) for e in self.with_env(env).effects(ch[0]))
        raise TgcError(f"'{kind}' is not an effect", span)  # pragma: no cover

    def parameters(self, tree: Tree) -> tuple[ir.TypedName, ...]:
        out: list[ir.TypedName] = []
        for group in tree.children:
            if group is None:
                continue
            names, type_token, *loop = group.children
            envs = self.loops(loop[0]) if loop else [self.env]
            for env in envs:
                inner = self.with_env(env)
                type_name = inner.name(type_token)
                out += [
                    ir.TypedName(inner.name(n), type_name, inner.span(n), inner.span(type_token))
                    for n in names.children
                ]
        return tuple(out)
