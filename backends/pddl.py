"""The PDDL backend: IR → PDDL text through the Jinja2 templates in templates/pddl.

Output is deterministic: it follows IR order only (no sets, no dict iteration over unordered
data), so the same IR gives byte-identical files on every run and machine.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Iterable

from tgc import ir
from tgc.ir.check import RESERVED_TYPES
from tgc.resources import templates_dir


def type_name(name: str) -> str:
    """A type as PDDL names it: one other readers take as their own (PDDL 2.1's `number`, which
    Fast Downward refuses as a declared type) gets a trailing '_' (a type never appears in a plan)."""
    return name + "_" if name.lower() in RESERVED_TYPES else name


def term(t: ir.Term) -> str:
    return t.name if isinstance(t, ir.Constant) else "?" + t.name


def parameters(params: Iterable[ir.TypedName], lead: str = "") -> str:
    text = " ".join(f"?{p.name} - {type_name(p.type)}" for p in params)
    return lead + text if text else ""


def formula(f: ir.Formula, indent: int = 2) -> str:
    """A formula as PDDL; conjunctions and disjunctions one operand a line."""
    pad = " " * indent
    if isinstance(f, ir.Atom):
        return "(" + " ".join([f.predicate, *map(term, f.args)]) + ")"
    if isinstance(f, ir.Equals):
        return f"(= {term(f.left)} {term(f.right)})"
    if isinstance(f, ir.Not):
        return f"(not {formula(f.operand, indent + 2)})"
    if isinstance(f, (ir.And, ir.Or)):
        word = "and" if isinstance(f, ir.And) else "or"
        if not f.operands:
            return f"({word})"
        return f"({word}\n" + "\n".join(pad + formula(o, indent + 2) for o in f.operands) + ")"
    if isinstance(f, ir.Imply):
        return f"(imply\n{pad}{formula(f.condition, indent + 2)}\n{pad}{formula(f.consequence, indent + 2)})"
    if isinstance(f, (ir.Exists, ir.Forall)):
        word = "exists" if isinstance(f, ir.Exists) else "forall"
        return f"({word} ({parameters(f.variables)})\n{pad}{formula(f.body, indent + 2)})"
    raise TypeError(f"not a formula: {f!r}")


def effect(effects: tuple[ir.Effect, ...] | ir.Effect, indent: int = 2) -> str:
    """Effects as PDDL: one effect bare, several under (and ...)."""
    pad = " " * indent
    if isinstance(effects, ir.Literal):
        atom = formula(effects.atom)
        return f"(not {atom})" if effects.negated else atom
    if isinstance(effects, ir.When):
        return f"(when {formula(effects.condition, indent + 2)}\n{pad}{effect(effects.effects, indent + 2)})"
    if isinstance(effects, ir.ForallEffect):
        return f"(forall ({parameters(effects.variables)})\n{pad}{effect(effects.effects, indent + 2)})"
    return _conjunction([effect(e, indent + 2) for e in effects], indent)


def _conjunction(parts: list[str], indent: int) -> str:
    if len(parts) == 1:
        return parts[0]
    if not parts:
        return "(and)"
    return "(and\n" + "\n".join(" " * indent + part for part in parts) + ")"


def function_term(t: ir.FunctionTerm) -> str:
    return "(" + " ".join([t.function, *map(term, t.args)]) + ")"


def action_effect(action: ir.Action, indent: int = 2) -> str:
    """An action's effects, its cost as `(increase (total-cost) ...)` among them."""
    parts = [effect(e, indent + 2) for e in action.effects]
    if action.cost is not None:
        cost = function_term(action.cost) if isinstance(action.cost, ir.FunctionTerm) else str(action.cost)
        parts.append(f"(increase ({ir.TOTAL_COST}) {cost})")
        if len(parts) == 1:  # Fast Downward's translator takes a bare increase for no effect list
            return f"(and\n{' ' * indent}{parts[0]})"
    return _conjunction(parts, indent)


def requirements(domain: ir.Domain) -> list[str]:
    """The PDDL requirements the domain's constructs need, as written, in a fixed order."""
    from tgc.ir.features import conditions, constructs

    formulas, effects = conditions(domain)
    found = [":strips"]
    if domain.types or any(p.type != "object" for a in domain.actions for p in a.parameters):
        found.append(":typing")
    return found + constructs(formulas, effects, bool(domain.derived), domain.has_costs)


@lru_cache(maxsize=1)
def _environment():
    """The templates' environment, loaded on first use: a plan's path (a validator's message, the
    SAS+ backend) formats formulas without Jinja2's 14 ms import."""
    import jinja2

    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(templates_dir() / "pddl")),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        autoescape=False,
    )
    env.filters.update(
        pddl_formula=formula,
        pddl_effect=effect,
        pddl_action_effect=action_effect,
        pddl_parameters=parameters,
        pddl_function_term=function_term,
        pddl_type=type_name,
    )
    return env


def render_domain(domain: ir.Domain) -> str:
    predicates = list(domain.predicates) + [d.predicate for d in domain.derived]
    return (
        _environment()
        .get_template("domain.pddl.j2")
        .render(
            domain=domain,
            requirements=requirements(domain),
            predicates=predicates,
        )
    )


def render_problem(problem: ir.Problem) -> str:
    return _environment().get_template("problem.pddl.j2").render(problem=problem)


def write_pddl(domain: ir.Domain, problem: ir.Problem, folder: Path) -> tuple[Path, Path]:
    """domain.pddl and problem.pddl in `folder`, as planners are handed them."""
    paths = folder / "domain.pddl", folder / "problem.pddl"
    paths[0].write_text(render_domain(domain))
    paths[1].write_text(render_problem(problem))
    return paths
