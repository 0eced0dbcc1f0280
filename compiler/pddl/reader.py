"""The PDDL frontend: domain and problem files → the same IR the YAML DSL builds.

Problems of the usual shape are read by a fast reader of their own (problems.py); domains, and
problems it declines, by the Lark grammar (grammar.py), which is loaded only then.
"""

from __future__ import annotations

from tgc import ir
from tgc.errors import Source, TgcError
from tgc.pddl.problems import read_problem


def read_pddl(source: Source):
    """A `Domain` or a `Problem` (unchecked), whichever the file defines."""
    problem = read_problem(source)
    if problem is not None:
        return problem
    from tgc.pddl.grammar import parse

    return parse(source)


def parse_domain(source: Source) -> ir.Domain:
    from tgc.pddl.grammar import parse

    domain = parse(source)
    if not isinstance(domain, ir.Domain):
        raise TgcError(
            f"{source.name} defines a problem, not a domain",
            domain.span,
            "give the domain file first and the problem with --problem",
        )
    ir.check_domain(domain)
    return domain


def parse_problem(source: Source, domain: ir.Domain) -> ir.Problem:
    problem = read_pddl(source)
    if not isinstance(problem, ir.Problem):
        raise TgcError(f"{source.name} defines a domain, not a problem", problem.span)
    ir.check_problem(problem, domain)
    return problem
