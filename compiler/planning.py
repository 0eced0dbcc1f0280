"""`tgc plan` and `tgc validate`: compile, hand the planner tgc's PDDL, validate the plan on
the full problem, and report status and the time of each stage."""

from __future__ import annotations

import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

from tgc import ir
from tgc.errors import Source
from tgc.validate import parse_plan, validate_plan


@dataclass
class PlanReport:
    status: str
    planner: str
    plan: list[str] = field(default_factory=list)
    length: int | None = None
    compile_seconds: float = 0.0
    planner_seconds: float = 0.0
    validate_seconds: float = 0.0
    expansions: int | None = None
    objects_kept: int | None = None
    objects_total: int | None = None
    message: str = ""

    @property
    def wall_seconds(self) -> float:
        return self.compile_seconds + self.planner_seconds + self.validate_seconds

    def as_json(self) -> dict:
        return {**asdict(self), "wall_seconds": round(self.wall_seconds, 4)}


def plan(
    domain: ir.Domain,
    problem: ir.Problem,
    planner_name: str,
    timeout: float | None = None,
    memory_mb: int | None = None,
    scrub: bool = False,
    started: float | None = None,
) -> PlanReport:
    """Solve `problem` (SCRUBbed first if asked) and validate the plan on the full problem."""
    from tgc.backends.pddl import render_domain, render_problem
    from tgc.backends.planners import planner

    engine = planner(planner_name)
    start = started if started is not None else time.perf_counter()
    target = problem
    if scrub:
        from tgc.passes.scrub import scrub as scrub_pass

        target = scrub_pass(domain, problem)
    handed_domain, handed_problem = engine.prepare(domain, target)
    with tempfile.TemporaryDirectory(prefix="tgc-plan-") as tmp:
        work = Path(tmp)
        (work / "domain.pddl").write_text(render_domain(handed_domain))
        (work / "problem.pddl").write_text(render_problem(handed_problem))
        compiled = time.perf_counter()
        result = engine.solve(work / "domain.pddl", work / "problem.pddl", work, timeout, memory_mb)
    report = PlanReport(
        result.status,
        planner_name,
        compile_seconds=compiled - start,
        planner_seconds=result.wall,
        expansions=result.expansions,
        message=result.message,
        objects_kept=len(target.objects),
        objects_total=len(problem.objects),
    )
    if result.plan is not None:
        before = time.perf_counter()
        steps = parse_plan(Source("plan", result.plan))
        verdict = validate_plan(domain, problem, steps)
        report.validate_seconds = time.perf_counter() - before
        report.plan = [str(s) for s in steps]
        report.length = len(steps)
        if not verdict:
            report.status, report.message = "invalid", verdict.message
    return report
