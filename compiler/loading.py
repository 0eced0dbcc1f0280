"""From what a user names on the command line to checked IR.

A DOMAIN is a built-in spec name, a YAML spec file or a PDDL domain file; a problem is a
PDDL file checked against that domain and renamed to point at it.
"""

from __future__ import annotations

import dataclasses
import logging
import re
from functools import lru_cache
from pathlib import Path

from tgc.cache import cached
from tgc.errors import Span, TgcError, did_you_mean, read_source, warn
from tgc.ir import Domain, Problem
from tgc.pddl.reader import parse_domain, parse_problem
from tgc.resources import builtin_domains

log = logging.getLogger(__name__)


def _looks_like_pddl(text: str) -> bool:
    for line in text.splitlines():
        stripped = line.strip()
        if stripped and not stripped.startswith(";"):
            return stripped.startswith("(")
    return False


def load_domain(ref: str, params: dict[str, str] | None = None, relations: str | Path | None = None) -> Domain:
    """The checked domain `ref` names; with `relations`, the scene binding and SCRUB relations of
    that file (a spec's `scene:` and `scrub:` sections alone) in place of its own."""
    domain = _load_domain(ref, params or {})
    if relations is not None:
        from tgc.dsl.spec import read_relations

        return read_relations(read_source(relations), domain)
    return domain


def _load_domain(ref: str, params: dict[str, str]) -> Domain:
    builtins = builtin_domains()
    if ref in builtins:
        key = repr((ref, sorted(params.items())))
        return cached("domain", key, lambda: _read_spec(read_source(builtins[ref]), params), Domain)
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
        # a PDDL domain is one file: its text (and where it is) keys its IR, so a benchmark's
        # every problem after the first neither imports the grammar nor compares it with built-ins
        key = f"{path}\n{path.resolve()}\n{source.text}"
        domain = cached("pddl-domain", key, lambda: with_builtin_sections(parse_domain(source)), Domain)
        if domain.scene is not None and log.isEnabledFor(logging.INFO):  # cached or not, -v says so
            _tell_twin(domain)
        return domain
    return _read_spec(source, params)


_told: set[str] = set()  # the domains the note below was printed for, once a process


def with_builtin_sections(domain: Domain) -> Domain:
    """A PDDL domain that is one of the built-ins (the same types, predicates and actions: every
    official Taskography file) with that built-in's scene binding and SCRUB relations."""
    twin = builtin_twin(domain)
    if twin is None:
        return domain
    builtin = load_domain(twin)
    return dataclasses.replace(domain, scene=builtin.scene, relations=builtin.relations)


def _tell_twin(domain: Domain) -> None:
    """-v's note, once a process per file, that a PDDL domain file is a built-in."""
    if domain.span and domain.span.source.name not in _told:
        _told.add(domain.span.source.name)
        log.info(
            "%s is the built-in domain '%s': its scene binding and SCRUB relations apply",
            domain.span.source.name,
            builtin_twin(domain),
        )


def builtin_twin(domain: Domain) -> str | None:
    """The built-in domain that `domain` is (the same types, predicates and actions), if any."""
    from tgc.ir.compare import signature

    names = _vocabulary(domain)
    candidates = [name for name, theirs in _builtin_vocabularies().items() if theirs == names]
    own = signature(domain) if candidates else None  # most PDDL domains are no built-in: none is loaded
    return next((name for name in candidates if _builtin_signature(name) == own), None)


def _vocabulary(domain: Domain) -> tuple:
    """What a twin of `domain` must name alike: its types, predicates and actions."""
    return (
        frozenset(t.name for t in domain.types),
        frozenset((p.name, len(p.parameters)) for p in domain.predicates),
        frozenset(a.name for a in domain.actions),
    )


def _names_only(domain: Domain) -> Domain:
    """`domain` with its names and nothing else: what _vocabulary reads, small to cache."""
    from tgc.ir.nodes import TRUE

    actions = tuple(dataclasses.replace(a, parameters=(), precondition=TRUE, effects=()) for a in domain.actions)
    return Domain(domain.name, domain.types, (), domain.predicates, actions)


@lru_cache(maxsize=1)
def _builtin_vocabularies() -> dict[str, tuple]:
    """Each built-in's vocabulary, from one cache entry of their names alone (a whole domain
    takes ~12 ms to read back; a PDDL domain file is compared with all of them where it is read)."""
    names = tuple(builtin_domains())
    domains = cached(
        "vocabularies",
        repr(names),
        lambda: tuple(_names_only(load_domain(n)) for n in names),
        tuple,
        lambda found: len(found) == len(names) and all(isinstance(d, Domain) for d in found),
    )
    return {name: _vocabulary(domain) for name, domain in zip(names, domains)}


@lru_cache(maxsize=None)
def _builtin_signature(name: str) -> tuple:
    from tgc.ir.compare import signature

    return signature(load_domain(name))


def _read_spec(source, params: dict[str, str]) -> Domain:
    from tgc.dsl.spec import read_domain_spec  # YAML and the expression grammar: not imported on a cache hit

    return read_domain_spec(source, params)


def load_problem(path: str | Path, domain: Domain) -> Problem:
    """The problem at `path`, checked against `domain` and pointed at it; a problem written for
    another domain by name is a warning (an error under --strict), as Fast Downward refuses it."""
    problem = parse_problem(read_source(path), domain)
    if problem.domain_name and problem.domain_name != domain.name.lower() and not _same_builtin(domain, problem):
        warn(
            f"the problem is for domain '{problem.domain_name}', not '{domain.name}'",
            _domain_span(problem),
            f"tgc plans it with '{domain.name}'; Fast Downward and VAL refuse such a pair: "
            f"write (:domain {domain.name})",
        )
    return dataclasses.replace(problem, domain_name=domain.name)


def _same_builtin(domain: Domain, problem: Problem) -> bool:
    """The domain is a built-in (or an official file that is one), and the problem names a
    domain that is the same built-in: every official file's name, or the built-in's own."""
    from tgc.resources import specs_dir

    if domain.span is not None and Path(domain.span.source.name).resolve().is_relative_to(specs_dir().resolve()):
        return True  # a built-in spec reads the problems of the official domains it restates
    twin = builtin_twin(domain)
    return twin is not None and problem.domain_name == twin


def _domain_span(problem: Problem) -> Span | None:
    """Where a PDDL problem names its domain: `(:domain NAME)`."""
    if problem.span is None:
        return None
    source = problem.span.source
    found = re.search(r"\(\s*:domain\s+([^\s()]+)", source.text, re.IGNORECASE)
    if found is None:
        return problem.span
    line, column = source.position(found.start(1))
    return Span(source, line, column, len(found.group(1)))


def parse_goal(text: str, domain: Domain, name: str = "--goal"):
    """A goal written in tgc's expression language: names are the problem's objects; an error in
    it is located by `name` (the option, or the API's argument) and the column."""
    from tgc.dsl.expressions import Builder, TextSpan, parse
    from tgc.errors import Source

    source = Source(name, text)
    where = TextSpan(source)
    return Builder(where, {}).formula(parse(text, "formula", where))
