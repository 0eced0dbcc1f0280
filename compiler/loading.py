"""From what a user names on the command line to checked IR.

A DOMAIN is a built-in spec name, a YAML spec file or a PDDL domain file; a problem is a
PDDL file checked against that domain and renamed to point at it.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from tgc.cache import cached
from tgc.errors import TgcError, did_you_mean, read_source
from tgc.ir import Domain, Problem
from tgc.pddl.reader import parse_domain, parse_problem
from tgc.resources import builtin_domains


def _looks_like_pddl(text: str) -> bool:
    for line in text.splitlines():
        stripped = line.strip()
        if stripped and not stripped.startswith(";"):
            return stripped.startswith("(")
    return False


def load_domain(ref: str, params: dict[str, str] | None = None) -> Domain:
    params = params or {}
    builtins = builtin_domains()
    if ref in builtins:
        key = repr((ref, sorted(params.items())))
        return cached("domain", key, lambda: _read_spec(read_source(builtins[ref]), params))
    path = Path(ref)
    if not path.is_file():
        raise TgcError(
            f"'{ref}' is neither a built-in domain nor a file",
            hint=did_you_mean(ref, builtins) or "built-in domains: " + ", ".join(builtins),
        )
    source = read_source(path)
    if path.suffix.lower() == ".pddl" or (
        path.suffix.lower() not in (".yaml", ".yml") and _looks_like_pddl(source.text)
    ):
        if params:
            raise TgcError(
                "--param applies to YAML specs; a PDDL domain has no parameters",
                hint=f"drop --param {next(iter(params))}=...",
            )
        return parse_domain(source)
    return _read_spec(source, params)


def _read_spec(source, params: dict[str, str]) -> Domain:
    from tgc.dsl.spec import read_domain_spec  # YAML and the expression grammar: not imported on a cache hit

    return read_domain_spec(source, params)


def load_problem(path: str | Path, domain: Domain) -> Problem:
    problem = parse_problem(read_source(path), domain)
    return dataclasses.replace(problem, domain_name=domain.name)


def parse_goal(text: str, domain: Domain):
    """A goal written in tgc's expression language (--goal): names are the problem's objects."""
    from tgc.dsl.expressions import Builder, TextSpan, parse
    from tgc.errors import Source

    source = Source("--goal", text)
    where = TextSpan(source)
    return Builder(where, {}).formula(parse(text, "formula", where))
