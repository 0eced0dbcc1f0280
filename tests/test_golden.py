"""Golden PDDL: the compiled text of each built-in domain and of the example, byte for byte.

A change to the compiler, a spec or a template shows here as a diff a reviewer can read.
After an intended change, regenerate with:  TGC_UPDATE_GOLDEN=1 pytest tests/test_golden.py
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from conftest import ROOT
from tgc.backends.pddl import render_domain, render_problem
from tgc.loading import load_domain, load_problem
from tgc.resources import builtin_domains

GOLDEN = Path(__file__).parent / "golden"


def check_golden(name: str, text: str) -> None:
    path = GOLDEN / name
    if os.environ.get("TGC_UPDATE_GOLDEN"):
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    assert path.is_file(), f"no golden file {path}; run with TGC_UPDATE_GOLDEN=1 to create it"
    assert text == path.read_text(), f"{name} differs from its golden file"


@pytest.mark.parametrize("name", sorted(builtin_domains()))
def test_builtin_domain(name):
    check_golden(f"domains/{name}.pddl", render_domain(load_domain(name)))


def test_courier_family_member():
    domain = load_domain("courier", {"max_item_slots": "4", "item_sizes": "[small, medium, large, huge]"})
    check_golden("domains/courier-max_item_slots-4.pddl", render_domain(domain))


def test_example_problem():
    domain = load_domain("rearrangement")
    problem = load_problem(ROOT / "examples" / "apartment" / "problem.pddl", domain)
    check_golden("examples/apartment-problem.pddl", render_problem(problem))


def test_strips_output():
    """`tgc compile --strips` of the authoring example: quantifiers, disjunction, a conditional
    effect and derived predicates compiled away."""
    from tgc.passes.strips import to_strips

    domain = load_domain(str(ROOT / "examples" / "authoring" / "carry.yaml"))
    problem = load_problem(ROOT / "examples" / "authoring" / "problem.pddl", domain)
    strips_domain, strips_problem = to_strips(domain, problem)
    check_golden("examples/carry-strips-domain.pddl", render_domain(strips_domain))
    check_golden("examples/carry-strips-problem.pddl", render_problem(strips_problem))


def test_output_is_deterministic():
    first = [render_domain(load_domain(n)) for n in sorted(builtin_domains())]
    again = [render_domain(load_domain(n)) for n in sorted(builtin_domains())]
    assert first == again
