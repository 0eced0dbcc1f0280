"""The Python API: `import tgc` is cheap, and its entry points do what the CLI does."""

from __future__ import annotations

import subprocess
import sys

import pytest

import tgc
from conftest import ROOT

APARTMENT = ROOT / "examples" / "apartment" / "problem.pddl"


def test_import_tgc_loads_no_pass_until_used():
    code = "import sys, tgc; print(sorted(m for m in sys.modules if m.startswith('tgc')))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "['tgc']"


def test_planning_pddl_never_imports_the_scene_model():
    """A program that plans its own PDDL does not pay for networkx (~0.15 s), which only the
    scene model needs."""
    code = (
        "import sys, tgc; d = tgc.load_domain(sys.argv[1]); p = tgc.load_problem(sys.argv[2], d);"
        "r = tgc.plan(d, p); print(r.status, 'networkx' in sys.modules)"
    )
    roads = ROOT / "tests" / "data" / "costs"
    command = [sys.executable, "-c", code, roads / "roads-domain.pddl", roads / "roads-problem.pddl"]
    assert subprocess.run(command, capture_output=True, text=True, check=True).stdout.split() == ["solved", "False"]


def test_entry_points_plan_validate_scrub_and_write_pddl():
    domain = tgc.load_domain("rearrangement")
    problem = tgc.load_problem(APARTMENT, domain)
    report = tgc.plan(domain, problem, scrub="instances")
    assert report.status == "solved" and report.planner == "fd-lama-first" and report.first_length >= report.length
    verdict = tgc.validate_plan(domain, problem, report.plan)
    assert verdict and verdict.cost == report.length
    assert not tgc.validate_plan(domain, problem, "(gotoroom robot nowhere)")
    raw = tgc.plan(domain, problem, planner="fd-lama-first", timeout=30)
    assert raw.first_length is None
    small = tgc.scrub(domain, problem)
    domain_text, problem_text = tgc.to_pddl(domain, small)
    assert domain_text.startswith("(define (domain rearrangement)") and "(:objects" in problem_text
    assert tgc.to_pddl(domain)[1] is None


def test_a_scene_bound_to_a_domain_plans_and_goes_to_unified_planning():
    domain = tgc.load_domain("rearrangement")
    scene = tgc.load_scene(ROOT / "examples" / "scenes" / "flat.yaml")
    assert scene.scene.name == "small_flat"
    problem = tgc.bind_scene(domain, scene, goal="inreceptacle(item20_apple_smallitem, receptacle10_refrigerator)")
    assert {"robot", "item20_apple_smallitem", "receptacle10_refrigerator"} <= {o.name for o in problem.objects}
    report = tgc.plan(domain, problem)
    assert report.status == "solved" and tgc.validate_plan(domain, problem, report.plan)
    up_problem = tgc.to_up(domain, problem)
    assert len(up_problem.goals) == 1 and up_problem.name
    with pytest.raises(tgc.TgcError) as raised:
        tgc.bind_scene(domain, scene, goal="inreceptacle(item20_apple_smallitem, receptacle99)")
    assert "receptacle99" in raised.value.render()


def test_bad_input_raises_the_located_error():
    with pytest.raises(tgc.TgcError) as raised:
        tgc.load_domain("rearangement")
    assert "did you mean rearrangement" in raised.value.render()
    with pytest.raises(AttributeError):
        tgc.no_such_thing  # noqa: B018
