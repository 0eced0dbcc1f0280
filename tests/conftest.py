"""Shared fixtures: where the official benchmark is, and how to run tgc and Fast Downward."""

from __future__ import annotations

import contextlib
import io
import os
import re
import signal
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest

from tgc import ir
from tgc.errors import Source
from tgc.validate import parse_plan

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "benchmark"
OFFICIAL_PDDL = SHARED / "taskography-pddl"
OFFICIAL_DOMAINS = SHARED / "taskography-domains"


def pytest_configure(config):
    """tgc's byte code written once, before the suite (by the controller, not each xdist worker):
    the suite starts hundreds of tgc processes, and where PYTHONDONTWRITEBYTECODE is set (as on
    this project's machines) each would compile tgc afresh, ~0.3 s apiece."""
    if not hasattr(config, "workerinput"):
        import compileall

        for folder in ("compiler", "backends"):
            compileall.compile_dir(ROOT / folder, quiet=1)


needs_official = pytest.mark.skipif(
    not OFFICIAL_PDDL.is_dir(),
    reason=f"the official Taskography benchmark is not at {OFFICIAL_PDDL} (it comes with ../shared)",
)


def official_problems(folder: Path, stride: int) -> list[Path]:
    """The problems of an official folder that a conformance test reads: every `stride`-th (in
    name order, so each folder's first is always read), or with TGC_CONFORMANCE=all every one."""
    problems = sorted(folder.glob("problem*.pddl"))
    return problems if os.environ.get("TGC_CONFORMANCE") == "all" else problems[::stride]


def _bfws_unavailable() -> str | None:
    from tgc.backends.planners import PLANNERS

    return PLANNERS["bfws"].unavailable()


# LAPKT's BFWS grounds with Debian's gringo executable (.ci/run installs it): without it, skip
needs_bfws = pytest.mark.skipif(
    _bfws_unavailable() is not None, reason=f"bfws does not run here: {_bfws_unavailable()}"
)


def pddl_grammar_words() -> list[str]:
    """Every word of tgc's PDDL grammar: its quoted keywords and its terminals' alternatives."""
    grammar = (ROOT / "compiler" / "pddl" / "pddl.lark").read_text()
    words = set(re.findall(r'"([a-z][a-z-]*)"', grammar))
    for alternatives in re.findall(r"/\(([a-z|-]+)\)", grammar):
        words.update(alternatives.split("|"))
    return sorted(words)


# the smallest suite `tgc sample` makes (one training and one test problem on a generated scene); --out DIR follows
TINY_SAMPLE = ("sample", "taskographyv2tiny1", "--generate", "tiny", "--train-problems", "1", "--test-problems", "1")


def written_problem(folder: Path, domain_text: str, problem_text: str):
    """The domain and problem of these PDDL texts, read from files written in `folder` (so that
    messages and spans name files)."""
    from tgc.loading import load_domain, load_problem

    (folder / "domain.pddl").write_text(domain_text)
    (folder / "problem.pddl").write_text(problem_text)
    domain = load_domain(str(folder / "domain.pddl"))
    return domain, load_problem(folder / "problem.pddl", domain)


def run_tgc(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """Run the `tgc` CLI in a fresh interpreter, as a user would."""
    return subprocess.run(
        [sys.executable, "-m", "tgc", *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=300
    )


def tgc_in_process(*args, deadline: float = 20) -> tuple[int, str, str]:
    """Run the `tgc` CLI in this process (fast enough for fuzzing): exit code, stdout, stderr.
    An alarm past `deadline` seconds fails the call as a hang."""
    from tgc.cli import main

    def hang(*_):
        raise TimeoutError(f"tgc {' '.join(map(str, args))[:200]} did not finish in {deadline} s")

    stdout, stderr = io.StringIO(), io.StringIO()
    previous = signal.signal(signal.SIGALRM, hang)
    signal.setitimer(signal.ITIMER_REAL, deadline)
    try:
        with contextlib.redirect_stderr(stderr), contextlib.redirect_stdout(stdout):
            code = main([str(a) for a in args])
    except SystemExit as usage:  # argparse's own errors: exit 2 with its message
        code = usage.code
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    return code, stdout.getvalue(), stderr.getvalue()


def assert_bad_input(code: int, stderr: str, *expected: str) -> None:
    """Exit 2 with one located message: no traceback, no internal error."""
    assert code == 2, f"exit {code}: {stderr[-2000:]}"
    assert "error:" in stderr and "Traceback" not in stderr and "internal error" not in stderr, stderr[-2000:]
    for text in expected:
        assert text in stderr, stderr[-2000:]


def fast_downward_driver() -> Path:
    import up_fast_downward

    return Path(up_fast_downward.__file__).parent / "downward" / "fast-downward.py"


def solve_lama_first(domain: Path, problem: Path, workdir: Path, timeout: float = 300) -> str:
    """Fast Downward's own driver (bundled with up-fast-downward); the plan text. Its limit is of
    CPU time (the driver's own), so a loaded machine does not make it fail."""
    workdir.mkdir(parents=True, exist_ok=True)
    result = subprocess.run(
        [
            sys.executable,
            str(fast_downward_driver()),
            "--plan-file",
            "plan",
            "--overall-time-limit",
            f"{timeout:g}s",
            "--alias",
            "lama-first",
            str(domain),
            str(problem),
        ],
        cwd=workdir,
        capture_output=True,
        text=True,
        timeout=10 * timeout,  # wall, far past the CPU limit: only a hang reaches it
        env={**os.environ, "PYTHONHASHSEED": "0"},
    )
    plan = workdir / "plan"
    assert plan.is_file(), f"lama-first found no plan for {problem}:\n{result.stdout[-2000:]}"
    return plan.read_text()


def up_validates(up_problem, plan_text: str) -> bool:
    """unified-planning's PlanValidator on a plan in the planners' text format."""
    from unified_planning.plans import ActionInstance, SequentialPlan
    from unified_planning.shortcuts import PlanValidator

    actions = {a.name.lower(): a for a in up_problem.actions}
    objects = {o.name.lower(): o for o in up_problem.all_objects}
    steps = [
        ActionInstance(actions[s.action], [objects[a] for a in s.args]) for s in parse_plan(Source("plan", plan_text))
    ]
    with PlanValidator(problem_kind=up_problem.kind) as validator:
        return validator.validate(up_problem, SequentialPlan(steps)).status.name == "VALID"


def needs_more_items_than_exist(problem: ir.Problem) -> bool:
    """A lifted goal no plan reaches: more unmet class literals for an item class than the
    class has items (picking an item up deletes its class relation, so one item meets one)."""
    count = Counter(f.args[1].name for f in problem.init if f.predicate == "itemclass")
    unmet = Counter(
        g.args[0].name
        for g in ir.walk(problem.goal)
        if isinstance(g, ir.Atom) and g.predicate == "classrelation" and g not in problem.init
    )
    return any(unmet[c] > count[c] for c in unmet)
