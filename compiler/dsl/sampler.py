"""Task sampler specs (specs/samplers/*.yaml): how a scene becomes a task, declared in YAML.

A sampler names the domain its tasks are for, its parameters (k, n, ...), how the agent's
start is drawn and a goal template: `count` literals `literal(v1, ...)` whose variables are
chosen among scene entities (or the classes present) that satisfy `where`, each `distinct`
variable at most once, with an optional `weight`. See docs/samplers.md.
"""

from __future__ import annotations

import dataclasses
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
    "inputs": False,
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
class InputDraw:
    """How a sampler draws one of the domain's scene inputs beyond its own where: a `where` of its
    own, how many tuples (`count`, a set input without `each`), and the parameters whose values
    no two tuples share (`distinct`)."""

    where: ir.Formula = ir.TRUE  # names the input's parameters as constants until check_sampler makes them variables
    count: int | None = None
    distinct: tuple[str, ...] = ()
    span: Span | None = None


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
    inputs: dict[str, InputDraw] = field(default_factory=dict)  # the domain's other inputs, drawn so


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

    def formula(node: Located | None, variables) -> ir.Formula:
        """A formula of the sampler (over the scene's relations and the domain's set inputs,
        which check_sampler checks, knowing the domain)."""
        if node is None:
            return ir.TRUE
        builder = Builder(node.locator(), params, frozenset(variables))
        return builder.formula(parse(node.text("a formula"), "formula", builder.where))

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
    literal = formula(goal["literal"], choose)
    if not isinstance(literal, ir.Atom) or not any(isinstance(a, ir.Variable) for a in literal.args):
        raise goal["literal"].error(
            "the goal literal is one atom over the chosen variables (and objects the domain names), like "
            "inreceptacle(i, r) or at(robot, p)"
        )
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
    draws = {}
    for key, entry in top["inputs"].mapping("inputs") if "inputs" in top else []:
        keys = {"where": False, "count": False, "distinct": False}
        spec = fields(entry, f"input '{key.text('an input name')}'", keys)
        tuples = value(spec["count"]) if "count" in spec else None
        if tuples is not None and (isinstance(tuples, bool) or not isinstance(tuples, int) or tuples < 0):
            raise spec["count"].error(f"count must be a number of tuples, not {tuples!r}")
        apart = tuple(d.text("a parameter") for d in spec["distinct"].items("distinct")) if "distinct" in spec else ()
        draws[key.text("an input name")] = InputDraw(formula(spec.get("where"), ()), tuples, apart, key.span)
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
        draws,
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
    fixed = {n for rule in domain.scene.objects for n in rule.names}
    for arg, parameter in zip(literal.args, predicate.parameters):
        if isinstance(arg, ir.Constant):  # an object the domain names (the robot)
            if arg.name not in fixed:
                raise TgcError(
                    f"'{arg.name}' is neither a chosen variable nor an object the domain's scene.objects names",
                    arg.span or literal.span,
                    did_you_mean(arg.name, [*sampler.choose, *fixed]),
                )
            continue
        kind = sampler.choose[arg.name]
        given = [r.type for r in domain.scene.objects if _gives(r, kind)]
        if not any(types.is_subtype(t, parameter.type) for t in given):
            raise TgcError(
                f"'{arg.name}' ranges over the scene's {kind} entities, which the domain makes objects of type "
                f"{' or '.join(given) or 'none'}; '{predicate.name}' takes a {parameter.type} there",
                arg.span or literal.span,
                f"choose it among what binds as {parameter.type}",
            )
    _check_draws(sampler, domain, types)


def draw_where(sampler: Sampler, i: ir.SceneInput) -> ir.Formula:
    """The sampler's own where for input `i` (the start's, or its `inputs:` entry's), the input's
    variables (its name, or its parameters) made variables."""
    if i.name == sampler.start_input:
        return sampler.start_where
    draw = sampler.inputs.get(i.name)
    if draw is None:
        return ir.TRUE
    names = {p.name for p in i.parameters} if i.is_set else {i.name}

    def leaf(f):
        change = lambda t: ir.Variable(t.name, t.span) if isinstance(t, ir.Constant) and t.name in names else t  # noqa: E731
        if isinstance(f, ir.Atom):
            return dataclasses.replace(f, args=tuple(map(change, f.args)))
        return dataclasses.replace(f, left=change(f.left), right=change(f.right))

    return ir.map_leaves(draw.where, leaf)


def _check_draws(sampler: Sampler, domain: ir.Domain, types: ir.TypeHierarchy) -> None:
    """The sampler's `inputs:` against the domain's scene inputs, and every where of the sampler
    over the scene's relations and the domain's inputs (names before their use)."""
    from tgc.passes.bind import SceneKinds, check_inputs, input_relations

    declared = {i.name: i for i in domain.scene.inputs}
    if declared[sampler.start_input].is_set:
        raise TgcError(f"start input '{sampler.start_input}' is a set of tuples, not one place", sampler.start_span)
    for name, draw in sampler.inputs.items():
        i = declared.get(name)
        if i is None:
            raise TgcError(
                f"domain '{domain.name}' has no scene input '{name}'",
                draw.span,
                did_you_mean(name, declared) or "its scene.inputs declare none",
            )
        if draw.count is not None and (not i.is_set or i.each is not None):
            raise TgcError(
                f"input '{name}': count applies to a set input without each (how many tuples to draw)", draw.span
            )
        parameters = [p.name for p in i.parameters]
        wrong = next((d for d in draw.distinct if d not in parameters), None)
        if wrong is not None:
            raise TgcError(
                f"input '{name}': distinct '{wrong}' is not one of its parameters",
                draw.span,
                did_you_mean(wrong, parameters) or ("its parameters: " + ", ".join(parameters) if parameters else None),
            )
    kinds = SceneKinds(types, domain.scene.objects)
    check_inputs(domain.scene.inputs, kinds, {i.name: draw_where(sampler, i) for i in domain.scene.inputs})
    relations = input_relations(domain.scene, kinds)
    for where in (sampler.where, *(f for _, f in (sampler.weight.counts.values() if sampler.weight else ()))):
        check_scene_formula(where, relations=relations)


def _gives(rule: ir.ObjectRule, kind: str) -> bool:
    """Whether an object rule makes objects of the chosen scene kind."""
    vocabulary = {"iclass": "items", "rclass": "receptacles"}.get(kind)
    return rule.kind == kind if vocabulary is None else rule.vocabulary == vocabulary
