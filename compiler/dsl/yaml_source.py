"""Reading YAML safely while keeping where every value came from.

Specs are composed into PyYAML's node graph (marks included) with the safe loader, never
constructed as arbitrary Python objects; scalars are converted with the safe constructor.
`TextLocator` maps a character offset inside a scalar string back to the file's line and
column, so an error in an expression points into the YAML file, not into the string.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import yaml

from tgc.errors import Source, Span, TgcError, did_you_mean
from tgc.limits import MAX_ALIAS_EXPANSIONS, MAX_NESTING, BudgetError, check_int_size, nesting_error

_STANDARD_TAGS = {"tag:yaml.org,2002:" + t for t in ("str", "int", "float", "bool", "null", "seq", "map")}
_INT_TAG = "tag:yaml.org,2002:int"


class _Loader(yaml.SafeLoader):
    """The safe loader, refusing collections nested deeper than MAX_NESTING before PyYAML's
    recursive composer can run out of stack."""

    def __init__(self, source: Source):
        super().__init__(source.text)
        self.source = source
        self.depth = 0

    def compose_node(self, parent, index):
        self.depth += 1
        try:
            if self.depth > MAX_NESTING:
                mark = self.peek_event().start_mark
                raise nesting_error(Span(self.source, mark.line + 1, mark.column + 1))
            return super().compose_node(parent, index)
        finally:
            self.depth -= 1


def compose(source: Source) -> yaml.Node:
    """The node graph of `source`; YAML errors become `TgcError`s at their mark."""
    loader = None
    try:
        loader = _Loader(source)  # its reader refuses unprintable characters here already
        node = loader.get_single_node()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        span = Span(source, mark.line + 1, mark.column + 1) if mark else None
        problem = exc.problem or exc.context or ""
        hint = (
            "an expression with ': ' in it (typed variables, quantifiers, when) must be quoted "
            "or written as a block scalar (key: |, then the expression on the next lines)"
            if "mapping values are not allowed" in problem
            else "check the indentation and quoting near this point; strings that start with '{' "
            "or hold ': ' or ' #' need quotes"
        )
        raise TgcError(f"YAML syntax error: {problem}", span, hint) from None
    except yaml.YAMLError as exc:
        raise TgcError(f"cannot read YAML: {exc}", Span(source, 1, 1)) from None
    finally:
        if loader is not None:
            loader.dispose()
    if node is None:
        raise TgcError("the file is empty", Span(source, 1, 1))
    _check_tags(source, node)
    return node


def _check_tags(source: Source, root: yaml.Node) -> None:
    """Standard tags only, integers within MAX_INT_DIGITS, and aliases that expand within
    MAX_ALIAS_EXPANSIONS (a large document without them is fine: its nodes are its text)."""
    _check_aliases(source, root)
    stack, seen = [root], set()
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue  # an alias of a node checked already
        seen.add(id(node))
        if node.tag not in _STANDARD_TAGS:
            raise TgcError(
                f"YAML tag '{node.tag}' is not allowed in a spec",
                span_of(source, node),
                "specs hold plain mappings, lists and scalars only",
            )
        if node.tag == _INT_TAG:
            check_int_size(node.value.replace("_", ""), span_of(source, node))
        if isinstance(node, yaml.MappingNode):
            for key, value in node.value:
                if not isinstance(key, yaml.ScalarNode):
                    raise TgcError("a mapping key must be a plain value, not a list or mapping", span_of(source, key))
                stack += [key, value]
        elif isinstance(node, yaml.SequenceNode):
            stack += node.value


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    return node.value if isinstance(node, yaml.SequenceNode) else []


def _check_aliases(source: Source, root: yaml.Node) -> None:
    """A BudgetError where aliases would make the document, expanded as its readers walk it,
    larger than its own nodes by more than MAX_ALIAS_EXPANSIONS (computed without expanding)."""
    order, seen, stack = [], set(), [root]
    while stack:  # every distinct node, parents before their children
        node = stack.pop()
        if id(node) not in seen:
            seen.add(id(node))
            order.append(node)
            stack += _children(node)
    size: dict[int, int] = {}
    for node in reversed(order):  # children first
        size[id(node)] = 1 + sum(size.get(id(c), 1) for c in _children(node))
    if size[id(root)] - len(order) > MAX_ALIAS_EXPANSIONS:
        raise BudgetError(
            f"the YAML document's aliases expand it by more than {MAX_ALIAS_EXPANSIONS:,} nodes",
            span_of(source, root),
            "an anchor used many times over, nested (a 'billion laughs'): tgc expands aliases that far only",
        )


def span_of(source: Source, node: yaml.Node) -> Span:
    start, end = node.start_mark, node.end_mark
    length = end.column - start.column if end.line == start.line else 1
    return Span(source, start.line + 1, start.column + 1, max(1, length))


_constructor = yaml.constructor.SafeConstructor()


def plain(node: yaml.Node) -> Any:
    """The Python value of a node (safe types only)."""
    return _constructor.construct_object(node, deep=True)


@dataclass
class Located:
    """A YAML node with the source it came from: the unit the spec reader walks."""

    source: Source
    node: yaml.Node

    @property
    def span(self) -> Span:
        return span_of(self.source, self.node)

    @property
    def kind(self) -> str:
        if isinstance(self.node, yaml.MappingNode):
            return "mapping"
        if isinstance(self.node, yaml.SequenceNode):
            return "list"
        return "null" if self.node.tag.endswith(":null") else "scalar"

    def error(self, message: str, hint: str | None = None) -> TgcError:
        return TgcError(message, self.span, hint)

    def mapping(self, what: str) -> list[tuple["Located", "Located"]]:
        """Key/value pairs in file order; duplicate keys are an error, not a silent override."""
        if self.kind == "null":
            return []
        if self.kind != "mapping":
            raise self.error(f"{what} must be a mapping (name: value lines), not a {self.kind}")
        pairs, seen = [], {}
        for key, value in self.node.value:
            k = Located(self.source, key)
            name = k.text("a key")
            if name in seen:
                raise k.error(f"'{name}' appears twice in {what}", f"the first is at line {seen[name]}")
            seen[name] = key.start_mark.line + 1
            pairs.append((k, Located(self.source, value)))
        return pairs

    def items(self, what: str) -> list["Located"]:
        if self.kind == "null":
            return []
        if self.kind != "list":
            raise self.error(f"{what} must be a list, not a {self.kind}")
        return [Located(self.source, n) for n in self.node.value]

    def text(self, what: str) -> str:
        if self.kind != "scalar":
            raise self.error(f"{what} must be a string, not a {self.kind}")
        return str(self.node.value)

    def value(self) -> Any:
        return plain(self.node)

    def locator(self) -> "TextLocator":
        return TextLocator(self.source, self.node)


def fields(node: Located, what: str, allowed: dict[str, bool]) -> dict[str, Located]:
    """The keys of a mapping, checked against `allowed` (name → required)."""
    pairs = node.mapping(what)
    found = {k.text("a key"): v for k, v in pairs}
    keys = {k.text("a key"): k for k, _ in pairs}
    for name, key in keys.items():
        if name not in allowed:
            raise key.error(f"unknown key '{name}' in {what}", did_you_mean(name, allowed))
    for name, required in allowed.items():
        if required and name not in found:
            raise node.error(f"{what} needs a '{name}' key", "known keys: " + ", ".join(allowed))
    return found


class TextLocator:
    """Maps offsets in a scalar's value to positions in the YAML file.

    A value's non-blank characters appear in the file in the same order whatever the scalar
    style (plain, quoted, literal `|` or folded `>`), so counting them maps an offset back.
    """

    def __init__(self, source: Source, node: yaml.Node):
        self.source = source
        text = source.text
        start, end = node.start_mark.index, node.end_mark.index
        style = getattr(node, "style", None)
        if style in ("|", ">"):
            newline = text.find("\n", start)
            start = end if newline < 0 else newline + 1
        elif style in ("'", '"'):
            start += 1
        self.value = str(node.value)
        self.file_positions = [i for i in range(start, min(end, len(text))) if not text[i].isspace()]
        self.fallback = node.start_mark.index

    def offset_to_index(self, offset: int) -> int:
        nonblank_before = sum(1 for c in self.value[:offset] if not c.isspace())
        if nonblank_before < len(self.file_positions):
            return self.file_positions[nonblank_before]
        return self.file_positions[-1] if self.file_positions else self.fallback

    def span(self, offset: int, length: int = 1) -> Span:
        line, column = self.source.position(self.offset_to_index(offset))
        return Span(self.source, line, column, max(1, length))
