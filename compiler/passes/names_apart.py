"""Objects named apart from every other name: for readers with one namespace for all (tarski,
which LAPKT's BFWS reads with; unified-planning), where an object named like its type
(`robot - robot`, legal PDDL) is a duplicate definition.

The pass renames such objects and constants (`robot` → `robot-1`) everywhere they appear and
returns the map back, so a plan of the result is a plan of the input once its arguments are
mapped."""

from __future__ import annotations

import dataclasses
import itertools

from tgc import ir


def names_apart(domain: ir.Domain, problem: ir.Problem) -> tuple[ir.Domain, ir.Problem, dict[str, str]]:
    """`domain` and `problem` with no object or constant named like a type, predicate, function
    or action, and {new name: old name} of those renamed."""
    others = {ir.OBJECT, *(t.name for t in domain.types), *(a.name for a in domain.actions)}
    others |= {p.name for p in (*domain.predicates, *domain.functions, *(d.predicate for d in domain.derived))}
    objects = [*domain.constants, *problem.objects]
    taken = others | {o.name for o in objects}
    renamed: dict[str, str] = {}
    for o in objects:
        if o.name in others and o.name not in renamed:
            new = next(n for n in (f"{o.name}-{k}" for k in itertools.count(1)) if n not in taken)
            taken.add(new)
            renamed[o.name] = new
    if not renamed:
        return domain, problem, {}

    def term(t):
        return dataclasses.replace(t, name=renamed[t.name]) if isinstance(t, ir.Constant) and t.name in renamed else t

    atom = lambda a: dataclasses.replace(a, args=tuple(term(t) for t in a.args))  # noqa: E731

    def leaf(f):
        return atom(f) if isinstance(f, ir.Atom) else dataclasses.replace(f, left=term(f.left), right=term(f.right))

    formula = lambda f: ir.map_leaves(f, leaf)  # noqa: E731

    def effect(e):
        if isinstance(e, ir.Literal):
            return dataclasses.replace(e, atom=atom(e.atom))
        if isinstance(e, ir.When):
            return dataclasses.replace(e, condition=formula(e.condition), effects=tuple(map(effect, e.effects)))
        return dataclasses.replace(e, effects=tuple(map(effect, e.effects)))

    def cost(c):
        return dataclasses.replace(c, args=tuple(term(t) for t in c.args)) if isinstance(c, ir.FunctionTerm) else c

    named = lambda names: tuple(dataclasses.replace(o, name=renamed.get(o.name, o.name)) for o in names)  # noqa: E731
    domain = dataclasses.replace(
        domain,
        constants=named(domain.constants),
        actions=tuple(
            dataclasses.replace(
                a, precondition=formula(a.precondition), effects=tuple(map(effect, a.effects)), cost=cost(a.cost)
            )
            for a in domain.actions
        ),
        derived=tuple(dataclasses.replace(d, body=formula(d.body)) for d in domain.derived),
    )
    problem = dataclasses.replace(
        problem,
        objects=named(problem.objects),
        init=tuple(atom(a) for a in problem.init),
        goal=formula(problem.goal),
        function_values=tuple((cost(t), v) for t, v in problem.function_values),
    )
    return domain, problem, {new: old for old, new in renamed.items()}
