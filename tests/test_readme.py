"""The README's DSL example is the example file, and the file compiles and plans."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys

from conftest import ROOT, solve_lama_first, up_validates
from tgc.backends.pddl import render_domain, render_problem
from tgc.backends.up import to_up
from tgc.errors import Source
from tgc.loading import load_domain, load_problem
from tgc.validate import parse_plan, validate_plan

CARRY = ROOT / "examples" / "authoring" / "carry.yaml"


def test_readme_shows_the_example_spec():
    readme = (ROOT / "README.md").read_text()
    block = re.search(r"<!-- carry\.yaml:.*?-->\n```yaml\n(.*?)```", readme, re.S)
    assert block, "the README lost its DSL example"
    assert block.group(1) == CARRY.read_text()


def test_readme_walkthrough_runs(tmp_path):
    """The README's own-domain walkthrough, line by line in one shell, from a copy of examples/."""
    readme = (ROOT / "README.md").read_text()
    block = re.search(r"<!-- walkthrough:.*?-->\n```sh\n(.*?)```", readme, re.S)
    assert block, "the README lost its walkthrough"
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    script = f'set -e\ntgc() {{ "{sys.executable}" -m tgc "$@"; }}\n' + block.group(1)
    result = subprocess.run(["bash", "-c", script], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert "(wipe robot sponge1 receptacle12_dining_table" in result.stdout
    assert "2 of 2 problems keep their optimal plans" in result.stdout
    assert "16 jobs: 0 already in wipe.sqlite, 16 run (16 solved)" in result.stdout
    assert "| fd-lama-first +scrub |" in result.stdout


def test_readme_commands_are_what_ci_runs():
    ci = (ROOT / ".ci" / "run").read_text()
    readme = (ROOT / "README.md").read_text()
    commands = [line for line in ci.splitlines() if line.startswith("python3 -m venv")]
    assert commands and all(c in readme for c in commands)


def test_example_domain_plans(tmp_path):
    domain = load_domain(str(CARRY))
    problem = load_problem(ROOT / "examples" / "authoring" / "problem.pddl", domain)
    (tmp_path / "d.pddl").write_text(render_domain(domain))
    (tmp_path / "p.pddl").write_text(render_problem(problem))
    plan = solve_lama_first(tmp_path / "d.pddl", tmp_path / "p.pddl", tmp_path / "fd")
    steps = parse_plan(Source("plan", plan))
    assert validate_plan(domain, problem, steps)
    assert any(s.action == "recharge" for s in steps)
    # the UP problem (derived predicate inlined, universal conditional effect) agrees
    assert up_validates(to_up(domain, problem), plan)
    # without charging, the goal is not reached: the validator looks at the conditional effect
    assert not validate_plan(domain, problem, [s for s in steps if s.action != "recharge"])


def test_apartment_example_plans(tmp_path):
    domain = load_domain("rearrangement")
    problem = load_problem(ROOT / "examples" / "apartment" / "problem.pddl", domain)
    (tmp_path / "d.pddl").write_text(render_domain(domain))
    (tmp_path / "p.pddl").write_text(render_problem(problem))
    steps = parse_plan(Source("plan", solve_lama_first(tmp_path / "d.pddl", tmp_path / "p.pddl", tmp_path / "fd")))
    assert validate_plan(domain, problem, steps)


def test_readme_python_api_runs():
    readme = (ROOT / "README.md").read_text()
    block = re.search(r"<!-- python-api:.*?-->\n```python\n(.*?)```", readme, re.S)
    assert block, "the README lost its Python example"
    result = subprocess.run(
        [sys.executable, "-c", block.group(1)], cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert result.returncode == 0, result.stderr
    assert "steps;" in result.stdout and "objects after SCRUB" in result.stdout
