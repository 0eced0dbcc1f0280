"""The scene model's vocabulary: entity kinds, the relations binding rules may use, and the one
naming rule for PDDL identifiers. Kept free of networkx so specs load without it."""

from __future__ import annotations

import functools
import re
import unicodedata

LEVELS = ("building", "floor", "room", "place", "location")
KINDS = LEVELS + ("receptacle", "item")
PARENT_KIND = {
    "floor": "building",
    "room": "floor",
    "place": "room",
    "location": "place",
    "receptacle": "location",
    "item": "location",
}


# the kinds each scene relation's arguments are entities of (None: any entity; "class": a class
# object, iclass or rclass; "size": a size name): a rule that puts a variable of another kind there
# binds nothing, so binding checks it (parent and within also need the two kinds to be a pair)
RELATION_KINDS = {
    "parent": (None, None),
    "within": (None, None),
    "door": ("place", "room"),
    "center": ("location", "place"),
    "connected": ("room", "room"),
    "supports": ("receptacle", "item"),
    "openable": ("receptacle",),
    "sized": ("item", "size"),
    "classof": (("receptacle", "item"), ("iclass", "rclass")),
}


def ancestor_kinds(kind: str) -> list[str]:
    """The kinds above `kind` in the hierarchy, nearest first."""
    out = []
    while kind in PARENT_KIND:
        kind = PARENT_KIND[kind]
        out.append(kind)
    return out


# name → (arity, meaning): what a binding rule's body may ask of a scene
SCENE_RELATIONS = {
    "parent": (2, "parent(x, y): y is x's parent in the hierarchy"),
    "within": (2, "within(x, y): y is x's parent, grandparent, ... (x lies within y)"),
    "door": (2, "door(p, r): place p is room r's door"),
    "center": (2, "center(l, p): location l is place p's centre"),
    "connected": (2, "connected(r1, r2): a door leads from room r1 to room r2"),
    "supports": (2, "supports(r, i): receptacle r holds item i"),
    "openable": (1, "openable(r): receptacle r must be opened before use"),
    "sized": (2, "sized(i, s): item i has size class s (small, medium, large)"),
    "classof": (2, "classof(x, c): receptacle or item x has class c (a class object's name)"),
}


@functools.lru_cache(maxsize=1 << 16)  # a scene's labels repeat: 'cup' on thousands of objects
def pddl_name(label: str) -> str:
    """The one rule that turns a scene label into a PDDL identifier: Unicode NFC (a composed
    'é' and 'e' with a combining accent are one label), lower case, runs of anything but letters
    and digits become one '_'. 'dining table' → 'dining_table'."""
    name = re.sub(r"[^a-z0-9]+", "_", unicodedata.normalize("NFC", str(label)).strip().lower()).strip("_")
    return name if name and name[0].isalpha() else f"x{name}"


def class_object(label: str) -> str:
    """The name of a class object in lifted domains: 'potted_plant' → 'pottedplant'."""
    return pddl_name(label).replace("_", "")


def cell_name(value: int) -> str:
    return f"pos{value}" if value >= 0 else f"neg{-value}"


_DIGITS = re.compile(r"([0-9]+)")


@functools.lru_cache(maxsize=1 << 18)
def natural_key(name: str) -> tuple:
    """room2 before room10: numbers inside names compare as numbers (by length, then digits:
    no conversion, so a name of 5,000 digits sorts too). Cached: a scene's names are sorted
    many times over."""
    parts = _DIGITS.split(name)
    return tuple((len(part.lstrip("0")), part.lstrip("0")) if i % 2 else part for i, part in enumerate(parts))
