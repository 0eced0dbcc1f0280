"""The budgets every reader of untrusted input keeps, in one place.

Each is sized far above any real input (the deepest formula of the Taskography domains nests 6
levels, the largest Gibson 3DSG archive inflates to a few MB) and far below what would exhaust
Python's stack or the machine's memory, so hostile input ends fast with exit 2 and a message
naming the limit. docs/input.md lists them.
"""

from __future__ import annotations

import json
import os
import re
from typing import Any, Callable, Iterable, TypeVar

from tgc.errors import Source, Span, TgcError

MAX_NESTING = 100  # formulas, expressions, YAML collections and JSON values inside one another
MAX_INT_DIGITS = 30  # an integer literal: Spark-DSG node ids need 20 digits, Python refuses past 4,300
MAX_INFLATED_BYTES = 256 * 1024 * 1024  # what one archive member (a Gibson .npz array) may inflate to
MAX_BUILT_ELEMENTS = 10_000_000  # items one unpickling step may build (a Gibson dict holds ~10^4)
MAX_HORIZON = 10_000  # steps a SAT encoding may be asked for (the benchmark's plans take at most a few hundred)
MAX_COORDINATE = 1e6  # metres from the origin a scene position may lie (a building spans ~10^2)
MAX_INPUT_MB = 2048  # an input file (a 100,000-object scene's problem is ~200 MB); TGC_MAX_INPUT_MB overrides
MAX_ALIAS_EXPANSIONS = 100_000  # YAML nodes reached again through aliases (a billion laughs expands without bound)


def max_input_bytes() -> int:
    """MAX_INPUT_MB, or TGC_MAX_INPUT_MB where it is set to a positive number."""
    return megabytes_setting("TGC_MAX_INPUT_MB", MAX_INPUT_MB)


def megabytes_setting(variable: str, default: float) -> int:
    """Bytes: `default` megabytes, or the positive number of megabytes the environment `variable` sets."""
    value = os.environ.get(variable, "")
    try:
        megabytes = float(value) if value else default
    except ValueError:
        raise TgcError(f"{variable}={value!r} is not a number of megabytes") from None
    if not megabytes > 0 or megabytes == float("inf"):
        raise TgcError(f"{variable}={value!r} must be a positive number of megabytes")
    return int(megabytes * 2**20)


Node = TypeVar("Node")


class BudgetError(TgcError):
    """Input past one of the budgets: never read another way instead."""


def check_nesting(
    root: Node,
    children: Callable[[Node], Iterable[Node]],
    span_of: Callable[[Node], Span | None],
    where: str = "",
    around: Span | None = None,
) -> None:
    """A `TgcError` at the first node nested deeper than MAX_NESTING (at the nearest of its
    ancestors that has a span, or `around`), found without recursion: the tree may be hostile."""
    stack = [(root, 1, span_of(root) or around)]
    while stack:
        node, depth, span = stack.pop()
        if depth > MAX_NESTING:
            raise nesting_error(span, where or None)
        for child in children(node):
            stack.append((child, depth + 1, span_of(child) or span))


_PARENTHESIS = re.compile(r";[^\n]*|[()]")


def check_parentheses(source: Source) -> None:
    """A `TgcError` at the first '(' of a PDDL text nested deeper than MAX_NESTING: found
    before the parser builds the nesting (comments skipped)."""
    depth = 0
    for match in _PARENTHESIS.finditer(source.text):
        token = match.group()
        if token == "(":
            depth += 1
            if depth > MAX_NESTING:
                raise nesting_error(Span(source, *source.position(match.start())))
        elif token == ")":
            depth -= 1


def nesting_error(span: Span | None, where: str | None = None) -> TgcError:
    return BudgetError(
        f"nested deeper than {MAX_NESTING} levels",
        span,
        "tgc reads at most that many levels of formulas, expressions and lists inside one another",
        where,
    )


def checked_int(digits: str, span: Span | None = None, where: str | None = None) -> int:
    """A decimal integer literal within MAX_INT_DIGITS."""
    check_int_size(digits, span, where)
    return int(digits)


def check_int_size(digits: str, span: Span | None = None, where: str | None = None) -> None:
    """A `TgcError` for an integer literal (in any base) longer than MAX_INT_DIGITS."""
    if len(digits.lstrip("+-").lstrip("0")) > MAX_INT_DIGITS:
        raise BudgetError(
            f"an integer of {len(digits)} digits; tgc reads at most {MAX_INT_DIGITS}",
            span,
            "no count, id or bound in a domain, scene or task needs more",
            where,
        )


def read_json(source: Source) -> Any:
    """JSON, with the syntax error's line and column, integers and nesting within the budgets."""

    def integer(digits: str) -> int:
        return int(digits) if len(digits) <= MAX_INT_DIGITS else checked_int(digits, where=source.name)

    try:
        data = json.loads(source.text, parse_int=integer)
    except json.JSONDecodeError as exc:
        raise TgcError(f"not valid JSON: {exc.msg}", Span(source, exc.lineno, exc.colno)) from None
    except RecursionError:
        raise nesting_error(None, source.name) from None
    _check_json_nesting(source.text, source.name)
    return data


_JSON_STRING = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"')
_UNESCAPED_STRING = re.compile(r'"[^"]*"')
_NOT_A_BRACKET = re.compile(r"[^\[\]{}]+")
_INNERMOST = re.compile(r"\[\]|\{\}")
_QUOTES_AND_BRACKETS = str.maketrans("", "", "".join(chr(c) for c in range(128) if chr(c) not in '"[]{}'))


def _check_json_nesting(text: str, where: str) -> None:
    """check_nesting for a JSON text json.loads has read, at the speed of regular expressions:
    its brackets outside strings, the innermost pairs removed once per level (a scene's
    millions of numbers and strings are never visited one by one). A text without escapes
    (scenes, as a rule) is cut to its quotes and brackets first, by str.translate: a string is
    then two quotes with brackets or nothing between them (a 17 MB scene: 0.5 -> 0.1 s)."""
    if "\\" in text:
        skeleton = _NOT_A_BRACKET.sub("", _JSON_STRING.sub("", text))
    else:
        skeleton = _NOT_A_BRACKET.sub("", _UNESCAPED_STRING.sub("", text.translate(_QUOTES_AND_BRACKETS)))
    for _ in range(MAX_NESTING):
        if not skeleton:
            return
        skeleton = _INNERMOST.sub("", skeleton)
    if skeleton:
        raise nesting_error(None, where)
