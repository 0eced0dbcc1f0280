"""The YAML domain DSL: a spec file → an IR `Domain`.

A spec declares types, constants, predicates, derived predicates and actions; expressions are
strings in tgc's expression language (expressions.lark). `parameters` make a spec a family:
`--param max_item_slots=5` changes the compiled domain, and an entry with `foreach` is
repeated for every value of its loop, its `{...}` name parts filled in.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path
from typing import Any

import yaml

from tgc import ir
from tgc.dsl.expressions import Builder, TextSpan, parse
from tgc.dsl.yaml_source import Located, compose, fields, plain
from tgc.errors import Source, TgcError, did_you_mean, read_source
from tgc.limits import BudgetError
from tgc.passes.bind import check_binding
from tgc.passes.scrub import check_scrub_relations
from tgc.resources import builtin_domains

SPEC_KEYS = {
    "domain": True,
    "description": False,
    "extends": False,
    "parameters": False,
    "types": False,
    "constants": False,
    "predicates": False,
    "derived": False,
    "actions": False,
    "scene": False,
    "scrub": False,
}
SCENE_KEYS = {"inputs": False, "objects": False, "facts": False}
SCRUB_KEYS = {
    "keep": False,
    "follow": False,
    "follow_back": False,
    "connectivity": False,
    "instances": False,
    "complete": False,
    "optimal": False,
}
SECTIONS = (
    ("parameters", "types", "constants", "predicates", "derived", "actions")
    + tuple(f"scene.{key}" for key in SCENE_KEYS)
    + tuple(f"scrub.{key}" for key in SCRUB_KEYS)
)
Entries = list[tuple[Located, Located | None]]


def load_domain_spec(path: str | Path, params: dict[str, str] | None = None) -> ir.Domain:
    return read_domain_spec(read_source(path), params or {})


def read_domain_spec(source: Source, params: dict[str, str]) -> ir.Domain:
    root = Located(source, compose(source))
    top = fields(root, "a domain spec", SPEC_KEYS)
    sections = _merged_sections(root, top, (source.name,))
    env = read_parameters(sections["parameters"], params)
    reader = _SpecReader(env)
    domain = ir.Domain(
        name=reader.name(top["domain"], "the domain name"),
        types=tuple(reader.types(sections["types"])),
        constants=tuple(reader.constants(sections["constants"])),
        predicates=tuple(reader.predicates(sections["predicates"])),
        derived=tuple(reader.derived(sections["derived"])),
        actions=tuple(reader.actions(sections["actions"])),
        span=root.span,
    )
    ir.check_domain(domain)
    return _with_sections(domain, sections, reader)


def _with_sections(domain: ir.Domain, sections: dict[str, Entries], reader: "_SpecReader") -> ir.Domain:
    """`domain` with the scene binding and SCRUB relations its sections declare, checked."""
    if any(sections[f"scene.{key}"] for key in SCENE_KEYS):
        binding = ir.SceneBinding(
            inputs=tuple(reader.scene_inputs(sections["scene.inputs"])),
            objects=tuple(reader.scene_objects(sections["scene.objects"])),
            facts=tuple(reader.scene_facts(sections["scene.facts"])),
        )
        domain = dataclasses.replace(domain, scene=binding)
        check_binding(domain)
    if any(sections[f"scrub.{key}"] for key in SCRUB_KEYS):
        names = {key: tuple(reader.name(k, "a name") for k, _ in sections[f"scrub.{key}"]) for key in SCRUB_KEYS}
        relations = ir.ScrubRelations(**names)
        domain = dataclasses.replace(domain, relations=relations)
        check_scrub_relations(domain, {key: sections[f"scrub.{key}"] for key in SCRUB_KEYS})
    return domain


RELATIONS_KEYS = {"scene": False, "scrub": False}


def read_relations(source: Source, domain: ir.Domain) -> ir.Domain:
    """`domain` with the `scene:` and `scrub:` sections of a relations file (a spec's sections
    for a domain that has none of its own, a PDDL file's say), in place of any it has."""
    root = Located(source, compose(source))
    top = fields(root, "a relations file (scene: and scrub: sections)", RELATIONS_KEYS)
    if not top:
        raise root.error(
            "a relations file needs a 'scene:' or a 'scrub:' section",
            "see docs/scenes.md, 'Binding a scene to a domain'",
        )
    sections = {section: _section_entries(top, section) for section in SECTIONS}
    bare = dataclasses.replace(domain, scene=None, relations=None)
    with_sections = _with_sections(bare, sections, _SpecReader({}))
    return dataclasses.replace(
        domain,
        scene=with_sections.scene if "scene" in top else domain.scene,
        relations=with_sections.relations if "scrub" in top else domain.relations,
    )


# ---------------------------------------------------------------- extends


def _section_entries(top: dict[str, Located], section: str) -> Entries:
    group, _, key = section.partition(".")
    if key:
        holder = top.get(group)
        keys = SCENE_KEYS if group == "scene" else SCRUB_KEYS
        node = fields(holder, f"the {group} section", keys).get(key) if holder else None
    else:
        node = top.get(section)
    if node is None:
        return []
    if (section == "types" or group == "scrub") and node.kind == "list":
        return [(item, None) for item in node.items(section)]
    return node.mapping(section)


def _merged_sections(root: Located, top: dict[str, Located], chain: tuple[str, ...]) -> dict[str, Entries]:
    """The spec's sections after `extends`: parents' entries first, an entry of the same
    name replaced in place by the later one, so a child overrides what it redefines."""
    merged: dict[str, dict[str, tuple[Located, Located | None]]] = {s: {} for s in SECTIONS}
    for ref in _extends(top):
        parent_path = _resolve_parent(ref, root.source)
        if str(parent_path) in chain:
            raise ref.error("a spec cannot extend itself", "extends chain: " + " -> ".join(chain + (str(parent_path),)))
        parent_source = read_source(parent_path)
        parent_root = Located(parent_source, compose(parent_source))
        parent_top = fields(parent_root, "a domain spec", SPEC_KEYS)
        for section, entries in _merged_sections(parent_root, parent_top, chain + (str(parent_path),)).items():
            merged[section].update((k.text("a name"), (k, v)) for k, v in entries)
    for section in SECTIONS:
        merged[section].update((k.text("a name"), (k, v)) for k, v in _section_entries(top, section))
    return {section: list(entries.values()) for section, entries in merged.items()}


def spec_files(path: Path) -> list[Path]:
    """A spec file and every file it extends, transitively (built-ins named by name excluded):
    what a copy of the spec needs beside it."""
    out, todo = [], [path.resolve()]
    while todo:
        current = todo.pop()
        if current in out:
            continue
        out.append(current)
        source = read_source(current)
        top = fields(Located(source, compose(source)), "a domain spec", SPEC_KEYS)
        for ref in _extends(top):
            if ref.text("extends") not in builtin_domains():
                todo.append(_resolve_parent(ref, source).resolve())
    return out


def _extends(top: dict[str, Located]) -> list[Located]:
    """The specs a spec's `extends:` names: one, or a list."""
    parents = top.get("extends")
    if parents is None:
        return []
    return parents.items("extends") if parents.kind == "list" else [parents]


def file_beside(name: str, beside: str | Path) -> Path | None:
    """The file `name` relative to the folder of the file `beside` (how specs and samplers name
    other files), or None where there is none."""
    path = Path(beside).parent / name
    try:
        return path if path.is_file() else None
    except OSError:  # a name no file system takes (too long, say): not found either
        return None


def referenced_file(ref: Located, path: Path, pddl: bool = False) -> Path:
    """`path`, which `ref` names, where it is a tgc spec (a YAML mapping with a `domain:` key) or,
    with `pddl`, a PDDL domain; else an error at `ref` that shows nothing of the file: a spec
    naming `../../etc/shadow` must not echo its first line."""
    try:
        source = read_source(path)
    except TgcError as error:
        raise ref.error(f"cannot read '{ref.text('a file')}': {error.message}") from None
    if pddl and re.match(r"\s*(;[^\n]*\n\s*)*\(\s*define\s*\(\s*domain\b", source.text, re.IGNORECASE):
        return path
    try:
        top = compose(source)
    except TgcError:
        top = None
    if not (isinstance(top, yaml.MappingNode) and any(getattr(k, "value", None) == "domain" for k, _ in top.value)):
        raise ref.error(
            f"'{ref.text('a file')}' is not a tgc spec (a YAML mapping with a 'domain:' key)"
            + (" nor a PDDL domain" if pddl else ""),
            "name a built-in domain, or a spec file beside this one",
        )
    return path


def _resolve_parent(ref: Located, child: Source) -> Path:
    name = ref.text("extends")
    builtins = builtin_domains()
    if name in builtins:
        return builtins[name]
    path = file_beside(name, child.name)
    if path is not None:
        return referenced_file(ref, path)
    raise ref.error(
        f"cannot find the spec '{name}' to extend",
        did_you_mean(name, builtins) or "give a built-in domain name or a path relative to this file",
    )


# ---------------------------------------------------------------- family parameters


def read_parameters(entries: Entries, overrides: dict[str, str]) -> dict[str, Any]:
    declared: dict[str, dict[str, Any]] = {}
    for key, value in entries:
        name = key.text("a parameter name")
        if value.kind == "mapping":
            spec = {
                k: v.value()
                for k, v in fields(
                    value, f"parameter '{name}'", {"default": True, "min": False, "max": False, "doc": False}
                ).items()
            }
        else:
            spec = {"default": value.value()}
        for bound in ("min", "max"):
            if spec.get(bound) is not None and not _is_int(spec[bound]):
                raise TgcError(f"parameter '{name}': {bound} must be an integer, not {spec[bound]!r}", value.span)
            if spec.get(bound) is not None and not _is_int(spec["default"]):
                raise TgcError(f"parameter '{name}' has a {bound}, so its default must be an integer", value.span)
        spec["span"] = key.span
        declared[name] = spec
    env = {name: spec["default"] for name, spec in declared.items()}
    for name, text in overrides.items():
        where = Source(f"--param {name}", f"{name}={text}")
        if name not in declared:
            hint = did_you_mean(name, declared) if declared else "this spec declares no parameters"
            raise TgcError(f"this spec has no parameter '{name}'", TextSpan(where).span(0, len(name)), hint)
        env[name] = _override(name, text, declared[name], where)
    for name, spec in declared.items():
        value = env[name]
        if _is_int(value):
            low, high = spec.get("min"), spec.get("max")
            if (low is not None and value < low) or (high is not None and value > high):
                raise TgcError(f"parameter '{name}' = {value} is outside {low}..{high}", spec["span"])
    return env


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _override(name: str, text: str, spec: dict[str, Any], where: Source) -> Any:
    """The --param value: read as YAML (with the spec's own limits), or as a string where it
    is no YAML value."""
    try:
        value = plain(compose(Source(where.name, text)))
    except BudgetError:
        raise
    except TgcError:
        value = text
    default = spec["default"]
    expected = type(default)
    ok = isinstance(value, expected) and isinstance(value, bool) == isinstance(default, bool)
    if isinstance(default, list):
        ok = isinstance(value, list) and all(isinstance(v, (str, int)) for v in value)
    elif isinstance(default, str):
        ok, value = True, str(value)
    if not ok:
        raise TgcError(
            f"parameter '{name}' takes a {expected.__name__} like {default!r}, not {text[:40]!r}",
            TextSpan(where).span(len(name) + 1, max(1, len(text))),
        )
    return value


# ---------------------------------------------------------------- sections


class _SpecReader:
    def __init__(self, env: dict[str, Any]):
        self.env = env

    def _builder(self, node: Located, env: dict[str, Any], variables: frozenset[str] = frozenset()) -> Builder:
        return Builder(node.locator(), env, variables)

    def name(self, node: Located, what: str, env: dict[str, Any] | None = None) -> str:
        env = self.env if env is None else env
        text = node.text(what)
        builder = self._builder(node, env)
        return builder.name(parse(text, "name", builder.where).children[0])

    def _entries(self, entries: Entries, what: str, keys: dict[str, bool], shorthand: str | None):
        """(key node, fields, env) for each entry of a section, repeated over its `foreach`."""
        for key, value in entries:
            if value.kind == "mapping":
                entry = fields(value, f"'{key.text('a name')}' in {what}", keys)
            elif shorthand is not None:
                entry = {shorthand: value}
            else:
                raise value.error(
                    f"'{key.text('a name')}' in {what} must be a mapping", "known keys: " + ", ".join(keys)
                )
            loop = entry.pop("foreach", None)
            if loop is None:
                yield key, entry, self.env
                continue
            builder = self._builder(loop, self.env)
            for env in builder.foreach(parse(loop.text("foreach"), "foreach", builder.where)):
                yield key, entry, env

    def _params(self, node: Located | None, env: dict[str, Any]) -> tuple[ir.TypedName, ...]:
        if node is None or node.kind == "null":
            return ()
        builder = self._builder(node, env)
        return builder.parameters(parse(node.text("parameters"), "parameters", builder.where))

    def _formula(self, node: Located | None, env: dict[str, Any], variables: frozenset[str]) -> ir.Formula:
        if node is None or node.kind == "null":
            return ir.TRUE
        parts = []
        for part in node.items("a formula list") if node.kind == "list" else [node]:
            builder = self._builder(part, env, variables)
            parts.append(builder.formula(parse(part.text("a formula"), "formula", builder.where)))
        return ir.combine(ir.And, parts, node.span)

    def _effects(self, node: Located | None, env: dict[str, Any], variables: frozenset[str]) -> tuple[ir.Effect, ...]:
        if node is None or node.kind == "null":
            return ()
        out: list[ir.Effect] = []
        for part in node.items("an effect list") if node.kind == "list" else [node]:
            builder = self._builder(part, env, variables)
            out += builder.effects(parse(part.text("an effect"), "effect", builder.where))
        return tuple(out)

    def types(self, entries: Entries):
        for key, value in entries:
            parent = ir.OBJECT if value is None or value.kind == "null" else self.name(value, "a supertype")
            yield ir.Type(self.name(key, "a type name"), parent, key.span)

    def constants(self, entries: Entries):
        for key, value in entries:
            yield ir.TypedName(self.name(key, "a constant"), self.name(value, "a type"), key.span)

    def predicates(self, entries: Entries):
        keys = {"parameters": False, "foreach": False, "doc": False}
        for key, entry, env in self._entries(entries, "predicates", keys, "parameters"):
            yield ir.Predicate(
                self.name(key, "a predicate name", env), self._params(entry.get("parameters"), env), key.span
            )

    def derived(self, entries: Entries):
        keys = {"parameters": False, "body": True, "foreach": False, "doc": False}
        for key, entry, env in self._entries(entries, "derived", keys, None):
            params = self._params(entry.get("parameters"), env)
            predicate = ir.Predicate(self.name(key, "a predicate name", env), params, key.span)
            body = self._formula(entry["body"], env, frozenset(p.name for p in params))
            yield ir.DerivedPredicate(predicate, body, key.span)

    def actions(self, entries: Entries):
        keys = {
            "parameters": False,
            "precondition": False,
            "effect": True,
            "cost": False,
            "foreach": False,
            "doc": False,
        }
        for key, entry, env in self._entries(entries, "actions", keys, None):
            params = self._params(entry.get("parameters"), env)
            variables = frozenset(p.name for p in params)
            yield ir.Action(
                name=self.name(key, "an action name", env),
                parameters=params,
                precondition=self._formula(entry.get("precondition"), env, variables),
                effects=self._effects(entry["effect"], env, variables),
                span=key.span,
                cost=self._cost(entry.get("cost"), env),
            )

    def _cost(self, node: Located | None, env: dict[str, Any]) -> int | None:
        """An action's `cost:`, a whole number or a compile-time value (`2 * k`), 0 or more."""
        if node is None or node.kind == "null":
            return None
        value = node.value()
        if not isinstance(value, int) or isinstance(value, bool):
            builder = self._builder(node, env)
            value = builder.value(parse(node.text("a cost"), "value", builder.where))
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise node.error(f"an action's cost is a whole number, 0 or more, not {value!r}", "e.g. cost: 3")
        return value

    # ------------------------------------------------------------ scene binding

    def scene_inputs(self, entries: Entries):
        keys = {"kind": False, "parameters": False, "each": False, "where": False, "doc": False}
        for key, entry, env in self._entries(entries, "scene.inputs", keys, None):
            name = self.name(key, "an input name", env)
            if ("kind" in entry) == ("parameters" in entry):
                raise key.error(
                    f"scene input '{name}' takes a kind (one entity) or parameters (a set of tuples)",
                    'kind: place, or parameters: "k: key, x, y: room"',
                )
            if "kind" in entry:
                if "each" in entry:
                    raise entry["each"].error("each: applies to an input with parameters (a set of tuples)")
                where = self._formula(entry.get("where"), env, frozenset({name}))
                yield ir.SceneInput(name, self.name(entry["kind"], "a scene kind", env), where, key.span)
                continue
            parameters = self._params(entry["parameters"], env)
            each = self.name(entry["each"], "a parameter name", env) if "each" in entry else None
            if each is not None and each not in {p.name for p in parameters}:
                raise entry["each"].error(
                    f"each: '{each}' is not a parameter of input '{name}'",
                    did_you_mean(each, [p.name for p in parameters]),
                )
            where = self._formula(entry.get("where"), env, frozenset(p.name for p in parameters))
            yield ir.SceneInput(name, where=where, span=key.span, parameters=parameters, each=each)

    def scene_objects(self, entries: Entries):
        keys = {"kind": False, "names": False, "vocabulary": False, "foreach": False, "doc": False}
        for key, value in entries:
            type_name = self.name(key, "a type name")
            if value.kind == "scalar":
                yield ir.ObjectRule(type_name, kind=self.name(value, "a scene kind"), span=key.span)
            elif value.kind == "list":
                names = tuple(self.name(v, "an object name") for v in value.items("objects"))
                yield ir.ObjectRule(type_name, names=names, span=key.span)
            else:
                entry = fields(value, f"'{type_name}' in scene.objects", keys)
                if "names" in entry:
                    loop = entry.get("foreach")
                    envs = [self.env]
                    if loop is not None:
                        builder = self._builder(loop, self.env)
                        envs = builder.foreach(parse(loop.text("foreach"), "foreach", builder.where))
                    names = tuple(self.name(entry["names"], "an object name", env) for env in envs)
                    yield ir.ObjectRule(type_name, names=names, span=key.span)
                elif "vocabulary" in entry:
                    yield ir.ObjectRule(type_name, vocabulary=entry["vocabulary"].text("a vocabulary"), span=key.span)
                else:
                    kind = entry.get("kind")
                    if kind is None:
                        raise value.error(f"'{type_name}' in scene.objects needs kind, names or vocabulary")
                    yield ir.ObjectRule(type_name, kind=self.name(kind, "a scene kind"), span=key.span)

    def scene_facts(self, entries: Entries):
        keys = {"body": True, "foreach": False, "doc": False}
        for key, entry, env in self._entries(entries, "scene.facts", keys, "body"):
            builder = self._builder(key, env)
            head = builder.formula(parse(key.text("a fact head"), "formula", builder.where))
            if not isinstance(head, ir.Atom):
                raise key.error("a fact rule's head is one atom, like placeinroom(p, r)")
            variables = frozenset(a.name for a in head.args)
            head = ir.Atom(head.predicate, tuple(ir.Variable(a.name, a.span) for a in head.args), head.span)
            yield ir.FactRule(head, self._formula(entry["body"], env, variables), key.span)
