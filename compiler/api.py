"""tgc's Python API: the handful of entry points a program needs, typed, each a thin front
over the pass or backend that does the work (the CLI calls the same ones). Errors in the input
raise `tgc.TgcError`, whose `render()` is the CLI's located message."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from tgc import ir
from tgc.attempt import PlanReport
from tgc.errors import Source, TgcError
from tgc.validate import Validation

if TYPE_CHECKING:  # the scene model imports networkx (~0.15 s), which planning PDDL never needs
    from tgc.scenes.load import LoadedScene


def load_domain(ref: str | Path, params: dict[str, str] | None = None) -> ir.Domain:
    """A built-in domain by name (`rearrangement`, `courier`, ...), a YAML spec or a PDDL
    domain file; `params` set a spec family's parameters (`{"max_item_slots": "4"}`)."""
    from tgc.loading import load_domain as load

    return load(str(ref), params)


def load_problem(path: str | Path, domain: ir.Domain) -> ir.Problem:
    """A PDDL problem, checked against `domain` (an official Taskography problem reads against
    the built-in domain of its version)."""
    from tgc.loading import load_problem as load

    return load(path, domain)


def load_scene(path: str | Path) -> LoadedScene:
    """A 3D scene graph: Gibson `.npz`, Hydra/Spark-DSG JSON, a tgc scene file, or an official
    problem's scene; `.scene` is the SceneGraph, `.start` the task's start where it has one."""
    from tgc.scenes.load import load_scene as load

    return load(path)


def bind_scene(
    domain: ir.Domain,
    scene: LoadedScene,
    goal: str | None = None,
    inputs: dict[str, str] | None = None,
    goal_name: str = "goal",
) -> ir.Problem:
    """A problem over the scene's objects and initial facts, bound as the domain spec's `scene:`
    section says (`tgc compile --scene`). `goal` is a formula in tgc's expression language over the
    problem's objects (default: the scene file's own goal; an error in it is located as
    `goal:1:31`, after `goal_name`); `inputs` choose the spec's inputs (`{"start":
    "place0_door_room1_kitchen"}`, a set input's tuples as `"a:b,c:d"`; default: the scene's own
    start, else the first that fits). A scene read from an official problem sets the domain's
    `bag_slots`: load the domain with `params=scene.params` to keep them."""
    from tgc.loading import parse_goal
    from tgc.passes.bind import Task, bind

    declared = {i.name for i in domain.scene.inputs} if domain.scene else set()
    chosen = {"start": scene.start} if scene.start and "start" in declared else {}
    chosen.update(inputs or {})
    formula = parse_goal(goal, domain, goal_name) if goal is not None else scene.goal
    if goal is None:  # the scene file's own goal: in the predicates of the domain it was written for
        foreign = next(
            (a for a in ir.walk(formula) if isinstance(a, ir.Atom) and not domain.predicate(a.predicate)), None
        )
        if foreign is not None:
            raise TgcError(
                f"the scene file's goal uses '{foreign.predicate}', which domain '{domain.name}' does not have",
                foreign.span,
                "give --goal: this problem's goal is in another domain's predicates",
            )
    return bind(domain, scene.scene, Task(chosen, formula, scene.problem.name if scene.problem else None))


def to_pddl(domain: ir.Domain, problem: ir.Problem | None = None) -> tuple[str, str | None]:
    """The PDDL text of the domain and of the problem (None without one), as `tgc compile`
    writes them."""
    from tgc.backends.pddl import render_domain, render_problem

    return render_domain(domain), render_problem(problem) if problem is not None else None


def to_up(domain: ir.Domain, problem: ir.Problem):
    """The unified-planning `Problem` of the domain and problem, built from the IR (derived
    predicates inlined, as UP has no axioms)."""
    from tgc.backends.up import to_up as build

    return build(domain, problem)


def scrub(domain: ir.Domain, problem: ir.Problem, mode: str = "paths") -> ir.Problem:
    """The problem sparsified for its goal by SCRUB (`authors`, `paths` or `instances`)."""
    from tgc.passes.scrub import scrub as sparsify

    return sparsify(domain, problem, mode)


def plan(
    domain: ir.Domain,
    problem: ir.Problem,
    planner: str | None = None,
    timeout: float | None = None,
    scrub: str | None = None,
    budget: float | None = None,
    improve: bool | None = None,
    model: str | Path | None = None,
    bound: float | None = None,
) -> PlanReport:
    """Plan as `tgc plan` does: with `planner` (default fd-lama-first, its plan improved unless
    `improve=False`), on the SCRUBbed problem where `scrub` names a mode, the best plan within
    `budget` seconds where one is given; the plan is validated on the full problem. The
    report's `status` says how it ended ('solved', 'timeout', 'unsolvable', ...); with `bound`,
    its `bound` is a lower bound on the optimal cost found in that many seconds (tgc.bounds.Bound)."""
    from tgc.planning import plan as run

    model = str(model) if model is not None else None
    return run(
        domain, problem, planner, timeout, scrub=scrub, budget=budget, improve=improve, model=model, bound_seconds=bound
    )


def validate_plan(domain: ir.Domain, problem: ir.Problem, plan: str | list[str]) -> Validation:
    """Whether `plan` (the planners' text format, or its `(action arg ...)` lines) solves the
    full problem; the verdict's `message` says where it fails and why, `cost` what it costs."""
    from tgc.validate import parse_plan
    from tgc.validate import validate_plan as run

    text = plan if isinstance(plan, str) else "\n".join(plan)
    return run(domain, problem, parse_plan(Source("plan", text)))


def sample(
    suite: str | Path,
    out: str | Path,
    seed: int = 0,
    scenes: str | Path | None = None,
    generate: str | None = None,
    params: dict[str, str] | None = None,
    train_problems: int | None = None,
    test_problems: int | None = None,
) -> dict:
    """Sample a suite as `tgc sample` does: `suite` a suite of `tgc suites`, a built-in sampler or
    a sampler file; on the scene files under `scenes`, or on buildings of the `generate` preset
    ('tiny', 'medium'); `params` override the sampler's. Writes the suite folder `out` (all or
    none) and returns its manifest: each problem's file, split, scene and drawn inputs."""
    from tgc.files import check_output
    from tgc.suites import sample as run

    sizes = {part: {"problems": n} for part, n in (("train", train_problems), ("test", test_problems)) if n is not None}
    out = check_output(out, folder=True)
    return run(str(suite), out, seed, Path(scenes) if scenes else None, generate, None, params or {}, True, sizes)


def bench(
    suites: str | Path | list[str | Path],
    planners: str | list[str],
    db: str | Path,
    scrub: str = "off",
    timeout: float | None = None,
    memory_mb: int | None = None,
    limit: int | None = None,
    workers: int = 1,
    split: str = "test",
    reuse: bool = False,
    bound: float | None = None,
) -> list[dict]:
    """Run `planners` over `suites` into the results database `db`, as `tgc bench` does (jobs
    already there are skipped, `reuse` takes rows of other limits; with `bound`, each row gains a
    lower bound on its problem's optimal cost found in that many seconds), and return the rows of these
    jobs, a dict each (suite, problem, planner, scrub, status, length, the seconds, ...: a list a
    DataFrame takes as it is)."""
    import sqlite3

    from tgc.bench import bench as run
    from tgc.bench import jobs_for, resolve_suite

    names = [suites] if isinstance(suites, (str, Path)) else suites
    chosen = [resolve_suite(str(ref), split) for ref in names]
    names = [planners] if isinstance(planners, str) else planners
    jobs = jobs_for(chosen, names, scrub, timeout, memory_mb, limit, bound=bound)
    run(jobs, db, workers, None, quiet=True, reuse=reuse)
    wanted = {job.key for job in jobs} | ({job.reuse_id for job in jobs} if reuse else set())
    with sqlite3.connect(db) as connection:
        connection.row_factory = sqlite3.Row
        rows = [dict(r) for r in connection.execute("SELECT * FROM results ORDER BY suite, planner, scrub, problem")]
    return [r for r in rows if r["job_id"] in wanted or r["reuse_id"] in wanted]


def report(db: str | Path) -> dict:
    """The tables of `tgc report` as data: `table`, a dict per (suite, planner) cell (jobs, mean
    length and planner seconds of the solved ones, the share failed), and `failures`, a dict per
    job not solved with the message that ended it."""
    from tgc.report import as_json, read_rows

    return as_json(read_rows(db))
