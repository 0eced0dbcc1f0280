"""The IR as JSON and back: data that cannot run code, for tgc's cache of compiled domains.

A node is `{"": CLASS, FIELD: VALUE, ...}` for the IR's own dataclasses only (an allowlist: any
other class name is refused), tuples are lists, a span points into a table of the sources it
came from (each source's text stored once, not once per span). Reading checks the shape as it
builds: a document of another shape raises ValueError, never builds anything else.
"""

from __future__ import annotations

import dataclasses
import json
from typing import Any

from tgc.errors import Source, Span
from tgc.ir import nodes

CLASSES = {
    cls.__name__: cls
    for cls in vars(nodes).values()
    if isinstance(cls, type) and dataclasses.is_dataclass(cls) and cls.__module__ == nodes.__name__
}


def dumps(value: Any) -> str:
    """`value` (IR nodes, tuples, strings, numbers, booleans, None) as JSON text."""
    sources: dict[int, int] = {}
    table: list[dict] = []

    def encode(v):
        if isinstance(v, Span):
            if id(v.source) not in sources:
                sources[id(v.source)] = len(table)
                table.append({"name": v.source.name, "text": v.source.text})
            return {"": "Span", "s": sources[id(v.source)], "l": v.line, "c": v.column, "n": v.length}
        if dataclasses.is_dataclass(v) and type(v).__name__ in CLASSES:
            return {"": type(v).__name__, **{f.name: encode(getattr(v, f.name)) for f in dataclasses.fields(v)}}
        if isinstance(v, (tuple, list)):
            return [encode(x) for x in v]
        if v is None or isinstance(v, (str, int, float, bool)):
            return v
        raise TypeError(f"not IR: {type(v).__name__}")

    body = encode(value)
    return json.dumps({"sources": table, "value": body}, separators=(",", ":"))


def loads(text: str) -> Any:
    """The value `dumps` wrote; ValueError where the text is not such a document."""
    try:
        document = json.loads(text)
        table = [Source(str(s["name"]), str(s["text"])) for s in document["sources"]]
        return _decode(document["value"], table)
    except (KeyError, TypeError, IndexError, AttributeError, json.JSONDecodeError) as error:
        raise ValueError(f"not a tgc IR document: {error}") from None


def _decode(v, table: list[Source]):
    if isinstance(v, list):
        return tuple(_decode(x, table) for x in v)
    if not isinstance(v, dict):
        return v
    kind = v.get("")
    if kind == "Span":
        return Span(table[v["s"]], int(v["l"]), int(v["c"]), int(v["n"]))
    cls = CLASSES.get(kind)
    if cls is None:
        raise ValueError(f"not a tgc IR class: {kind!r}")
    names = {f.name for f in dataclasses.fields(cls)}
    if set(v) - {""} - names:
        raise ValueError(f"{kind} has no field {sorted(set(v) - {''} - names)[0]!r}")
    return cls(**{k: _decode(x, table) for k, x in v.items() if k})
