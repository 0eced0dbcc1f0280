"""Task sampler specs (specs/samplers/*.yaml): how a scene becomes a task, declared in YAML.

A sampler names the domain its tasks are for, its parameters (k, n, ...), how the agent's
start is drawn and a goal template: `count` literals `literal(v1, ...)` whose variables are
chosen among scene entities (or the classes present) that satisfy `where`, each `distinct`
variable at most once, with an optional `weight`. See docs/samplers.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tgc import ir
from tgc.dsl.expressions import Builder, parse
from tgc.dsl.spec import file_beside, read_parameters, referenced_file
from tgc.dsl.yaml_source import Located, compose, fields
from tgc.errors import Span, TgcError, did_you_mean, read_source
from tgc.passes.bind import check_scene_formula
from tgc.resources import specs_dir

SAMPLER_KEYS = {
    "sampler": True,
    "description": False,
    "domain": True,
    "parameters": False,
    "domain_parameters": False,
    "start": True,
    "goal": True,
    "split": True,
    "suite": False,
}
SIZE_KEYS = {"problems": False, "scenes": False}
CHOOSABLE = ("room", "place", "location", "receptacle", "item", "iclass", "rclass")


@dataclass(frozen=True)
class Weight:
    expression: Any  # a parsed compile-time value (lark tree) over `counts` and the parameters
    counts: dict[str, tuple[tuple[ir.TypedName, ...], ir.Formula]]  # name → (counted variables, condition)
    builder: Builder


@dataclass(frozen=True)
class Sampler:
    name: str
    domain: str
    params: dict[str, Any]
    domain_params: dict[str, str]  # the domain spec's parameters this sampler sets (courier's bag_slots = n)
    start_input: str
    start_where: ir.Formula
    literal: ir.Atom
    choose: dict[str, str]  # variable → what it ranges over
    count: int
    distinct: dict[str, str | None]  # variable → at most once (None), or as often as a count of `weight` says
    where: ir.Formula
    weight: Weight | None
    split: str  # 'grounded' or 'lifted': which scene lists of a suite's split apply
    where_text: str = "true"  # as written, for messages
    span: Span | None = None
    domain_span: Span | None = None
    start_span: Span | None = None
    sizes: dict[str, dict[str, int]] = field(default_factory=dict)  # suite: {train: {problems, scenes}, test: ...}


def builtin_samplers() -> dict[str, Path]:
    return {p.stem: p for p in sorted((specs_dir() / "samplers").glob("*.yaml"))}


def load_sampler(ref: str, overrides: dict[str, str] | None = None) -> Sampler:
    samplers = builtin_samplers()
    path = samplers.get(ref, Path(ref))
    if not path.is_file():
        raise TgcError(
            f"'{ref}' is neither a built-in sampler, a suite nor a file",
            hint=did_you_mean(ref, samplers) or "built-in samplers: " + ", ".join(samplers),
        )
    source = read_source(path)
    root = Located(source, compose(source))
    top = fields(root, "a sampler spec", SAMPLER_KEYS)
    params = read_parameters(top["parameters"].mapping("parameters") if "parameters" in top else [], overrides or {})

    def formula(node: Located | None, variables, over_scene: bool = True) -> ir.Formula:
        """A formula of the sampler; over the scene's relations (checked now) but for the literal."""
        if node is None:
            return ir.TRUE
        builder = Builder(node.locator(), params, frozenset(variables))
        parsed = builder.formula(parse(node.text("a formula"), "formula", builder.where))
        if over_scene:
            check_scene_formula(parsed)
        return parsed

    def value(node: Located) -> Any:
        builder = Builder(node.locator(), params)
        raw = node.value()
        return raw if not isinstance(raw, str) else builder.value(parse(raw, "value", builder.where))

    start = fields(top["start"], "start", {"input": True, "where": False})
    start_input = start["input"].text("an input name")
    goal = fields(
        top["goal"],
        "goal",
        {"literal": True, "choose": True, "count": True, "distinct": False, "where": False, "weight": False},
    )
    choose = {}
    for key, kind in goal["choose"].mapping("choose"):
        name, what = key.text("a variable"), kind.text("a kind")
        if what not in CHOOSABLE:
            raise kind.error(f"cannot choose among '{what}'", did_you_mean(what, CHOOSABLE) or ", ".join(CHOOSABLE))
        choose[name] = what
    literal = formula(goal["literal"], choose, over_scene=False)
    if not isinstance(literal, ir.Atom) or any(not isinstance(a, ir.Variable) for a in literal.args):
        raise goal["literal"].error("the goal literal is one atom over the chosen variables, like inreceptacle(i, r)")
    count = value(goal["count"])
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise goal["count"].error(f"count must be a positive number, not {count!r}")
    distinct: dict[str, str | None] = {}
    limits = []  # (count name, where it is written), checked against the weight's counts below
    if "distinct" in goal:
        entry = goal["distinct"]
        pairs = entry.mapping("distinct") if entry.kind == "mapping" else [(d, None) for d in entry.items("distinct")]
        for key, limit in pairs:
            name = key.text("a variable")
            if name not in choose:
                raise key.error(f"'{name}' is not a chosen variable", did_you_mean(name, choose))
            distinct[name] = limit.text("a count name") if limit is not None else None
            if limit is not None:
                limits.append((distinct[name], limit))
    weight = None
    if "weight" in goal:
        w = fields(goal["weight"], "weight", {"expression": True, "counts": False})
        counts = {}
        for key, entry in w["counts"].mapping("counts") if "counts" in w else []:
            spec = fields(entry, f"count '{key.text('a name')}'", {"of": True, "where": True})
            builder = Builder(spec["of"].locator(), params)
            counted = builder.parameters(parse(spec["of"].text("variables"), "parameters", builder.where))
            counts[key.text("a name")] = (counted, formula(spec["where"], {*choose, *(c.name for c in counted)}))
        builder = Builder(w["expression"].locator(), {**params, **{k: 0 for k in counts}})
        expression = parse(w["expression"].text("an expression"), "value", builder.where)
        weight = Weight(expression, counts, builder)
    for name, where in limits:
        if name not in (weight.counts if weight else {}):
            raise where.error(
                f"'{name}' is not a count of the weight",
                hint="distinct: {variable: count} allows a value as many uses as that count of weight.counts",
            )
    domain_params = {
        k.text("a name"): str(value(v))
        for k, v in (top["domain_parameters"].mapping("domain_parameters") if "domain_parameters" in top else [])
    }
    split = top["split"].text("split")
    if split not in ("grounded", "lifted"):
        raise top["split"].error("split is 'grounded' or 'lifted'")
    return Sampler(
        top["sampler"].text("a name"),
        _domain_ref(top["domain"], path),
        params,
        domain_params,
        start_input,
        formula(start.get("where"), {start_input}),
        literal,
        choose,
        count,
        distinct,
        formula(goal.get("where"), choose),
        weight,
        split,
        goal["where"].text("a formula") if "where" in goal else "true",
        root.span,
        top["domain"].span,
        start["input"].span,
        _sizes(top["suite"]) if "suite" in top else {},
    )


def _sizes(node: Located) -> dict[str, dict[str, int]]:
    """A sampler's `suite:` key: how many problems and scenes its suites' parts have."""
    out = {}
    for part, sizes in fields(node, "suite", {"train": False, "test": False}).items():
        out[part] = {}
        for key, value in fields(sizes, f"suite.{part}", SIZE_KEYS).items():
            number = value.value()
            if isinstance(number, bool) or not isinstance(number, int) or number < 1:
                raise value.error(f"suite.{part}.{key} must be a positive number, not {number!r}")
            out[part][key] = number
    return out


def _domain_ref(node: Located, sampler: Path) -> str:
    """A built-in domain's name, or the spec or PDDL file `domain:` names relative to the
    sampler file (as `extends` is), made absolute so it resolves from any directory."""
    from tgc.resources import builtin_domains

    name = node.text("a domain")
    if name in builtin_domains():
        return name
    path = file_beside(name, sampler)
    if path is not None:
        return str(referenced_file(node, path, pddl=True).resolve())
    raise node.error(
        f"cannot find the domain '{name}' beside the sampler",
        did_you_mean(name, builtin_domains()) or "give a built-in domain name or a path relative to the sampler file",
    )


def check_sampler(sampler: Sampler, domain: ir.Domain) -> None:
    """The sampler against its domain, before any scene loads: its literal is a predicate of
    the domain whose arguments the chosen kinds can fill, and its start is a scene input."""
    literal = sampler.literal
    predicate = domain.predicate(literal.predicate)
    if predicate is None:
        raise TgcError(
            f"domain '{domain.name}' has no predicate '{literal.predicate}'",
            literal.span,
            did_you_mean(literal.predicate, [p.name for p in domain.predicates]),
        )
    if len(literal.args) != predicate.arity:
        raise TgcError(
            f"'{predicate.name}' takes {predicate.arity} argument(s), here {len(literal.args)}", literal.span
        )
    if domain.scene is None:
        raise TgcError(
            f"domain '{domain.name}' does not say how to bind a scene",
            sampler.domain_span,
            "a sampler's domain needs a 'scene:' section",
        )
    inputs = {i.name for i in domain.scene.inputs}
    if sampler.start_input not in inputs:
        raise TgcError(
            f"domain '{domain.name}' has no scene input '{sampler.start_input}'",
            sampler.start_span,
            did_you_mean(sampler.start_input, inputs) or "its scene.inputs declare none",
        )
    types = ir.TypeHierarchy(domain)
    for arg, parameter in zip(literal.args, predicate.parameters):
        kind = sampler.choose[arg.name]
        given = [r.type for r in domain.scene.objects if _gives(r, kind)]
        if not any(types.is_subtype(t, parameter.type) for t in given):
            raise TgcError(
                f"'{arg.name}' ranges over the scene's {kind} entities, which the domain makes objects of type "
                f"{' or '.join(given) or 'none'}; '{predicate.name}' takes a {parameter.type} there",
                arg.span or literal.span,
                f"choose it among what binds as {parameter.type}",
            )


def _gives(rule: ir.ObjectRule, kind: str) -> bool:
    """Whether an object rule makes objects of the chosen scene kind."""
    vocabulary = {"iclass": "items", "rclass": "receptacles"}.get(kind)
    return rule.kind == kind if vocabulary is None else rule.vocabulary == vocabulary
