"""The plannable-attribute knowledge base (specs/knowledge.yaml) as a typed object."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from tgc.dsl.yaml_source import Located, compose, fields
from tgc.errors import TgcError, read_source
from tgc.resources import specs_dir

KEYS = {
    "vocabulary": True,
    "receptacles": True,
    "openable": True,
    "item_slots": True,
    "items": True,
    "synonyms": False,
    "derive": True,
}


@dataclass(frozen=True)
class Knowledge:
    vocabulary: frozenset[str]
    receptacle_classes: tuple[str, ...]
    openable: frozenset[str]
    item_size: dict[str, str]  # item class → size class
    item_slots: dict[str, int]  # size class → bag slots
    support_radius: float
    voxel: float
    synonyms: dict[str, str] = field(default_factory=dict)  # another source's label → a class

    @property
    def item_classes(self) -> tuple[str, ...]:
        return tuple(sorted(self.item_size))

    def class_of(self, label: str) -> str | None:
        """The vocabulary's class for a label (itself, or through a synonym), or None."""
        return label if label in self.vocabulary else self.synonyms.get(label)

    def classify(self, label: str) -> str | None:
        """'receptacle', 'item', or None for a known class that is neither."""
        if label in self.receptacle_classes:
            return "receptacle"
        return "item" if label in self.item_size else None


def read_knowledge(path: Path) -> Knowledge:
    source = read_source(path)
    root = Located(source, compose(source))
    top = fields(root, "the knowledge base", KEYS)
    value = {k: v.value() for k, v in top.items()}
    derive = value["derive"] or {}
    item_size = {c: size for size, classes in value["items"].items() for c in classes}
    vocabulary = frozenset(value["vocabulary"])
    for name in (*value["receptacles"], *item_size):
        if name not in vocabulary:
            raise TgcError.in_file(path, f"class '{name}' is not in the vocabulary")
    synonyms = dict(value.get("synonyms") or {})
    for label, name in synonyms.items():
        if name not in vocabulary:
            raise TgcError.in_file(path, f"synonym '{label}' names '{name}', which is not in the vocabulary")
    for size in value["items"]:
        if size not in value["item_slots"]:
            raise TgcError.in_file(path, f"size class '{size}' has no entry in item_slots")
    return Knowledge(
        vocabulary,
        tuple(value["receptacles"]),
        frozenset(value["openable"]),
        item_size,
        dict(value["item_slots"]),
        float(derive.get("support_radius", 2.0)),
        float(derive.get("voxel", 0.1)),
        synonyms,
    )


@lru_cache(maxsize=1)
def knowledge() -> Knowledge:
    """The built-in knowledge base."""
    return read_knowledge(specs_dir() / "knowledge.yaml")
