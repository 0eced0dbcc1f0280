"""The five built-in specs have the official Taskography domains' names and semantics.

Compared as sets (of predicates with their parameter types, and per action of parameter
types, precondition conjuncts and effects), since the order of declarations carries no
meaning; the official files are read with tgc's own PDDL frontend.
"""

from __future__ import annotations

import pytest

from conftest import OFFICIAL_DOMAINS, OFFICIAL_PDDL, needs_official
from tgc.errors import read_source
from tgc.ir.compare import signature
from tgc.loading import load_domain
from tgc.pddl.reader import parse_domain

VERSIONS = {1: "flat-rearrangement", 2: "rearrangement", 3: "courier", 4: "lifted-rearrangement", 5: "lifted-courier"}


@needs_official
@pytest.mark.parametrize("version", sorted(VERSIONS))
def test_same_as_original_domain_file(version):
    official = parse_domain(read_source(OFFICIAL_DOMAINS / f"taskographyv{version}.pddl"))
    assert signature(load_domain(VERSIONS[version])) == signature(official)


@needs_official
@pytest.mark.parametrize(
    "path", sorted(OFFICIAL_PDDL.glob("*.pddl")) if OFFICIAL_PDDL.is_dir() else [], ids=lambda p: p.stem
)
def test_same_as_every_benchmark_domain_file(path):
    version = int(path.stem[len("taskographyv")])
    assert signature(load_domain(VERSIONS[version])) == signature(parse_domain(read_source(path)))
