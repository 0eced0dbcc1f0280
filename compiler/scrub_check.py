"""`tgc scrub --check`: does a domain's `scrub:` section keep plans and optimal lengths?

SCRUB keeps the goal's objects and the `keep` types, then closes over the declared relations:
`follow` p(x, y) keeps y once x is kept, `follow_back` keeps x once y is, and `connectivity` is the
room graph. A plan of the scrubbed problem solves the full one (tgc validates it there), but a
section that misses a relation drops objects plans need: the scrubbed problem loses its plans, or
its optimal plans get longer. This check samples small problems from generated scenes (or takes
the user's own problem files), plans each optimally full and scrubbed, counts the problems
that keep their optimum, lose it, or stay undecided (a plan that did not finish says nothing),
and for every loss names the objects of the full optimal plan that SCRUB dropped and the
declaration that would have kept each.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from tgc import ir
from tgc.errors import TgcError

KEPT, LOST, UNDECIDED = "kept", "lost", "undecided"


@dataclass
class CheckedProblem:
    scene: str  # the scene a sampled problem came from, or the problem file checked
    full: str  # status of the full problem's plan, "solved" or why not
    full_length: int | None
    scrubbed: str
    scrubbed_length: int | None
    kept: int
    total: int
    dropped_used: list[str] = field(default_factory=list)  # objects of the full plan that SCRUB dropped
    suggestions: list[str] = field(default_factory=list)

    @property
    def outcome(self) -> str:
        """KEPT (the optimum survives), LOST (the plan, or the optimal length) or UNDECIDED (a
        plan that did not finish, either way: nothing is known)."""
        if self.full == "solved" and self.scrubbed == "solved":
            return LOST if self.scrubbed_length > self.full_length else KEPT
        if self.full == "solved" and self.scrubbed == "unsolvable":
            return LOST
        if self.full == "unsolvable" and self.scrubbed == "unsolvable":
            return KEPT  # no plan to lose
        return UNDECIDED

    @property
    def verdict(self) -> str:
        if self.outcome == UNDECIDED:
            which = "full" if self.full not in ("solved", "unsolvable") else "scrubbed"
            return f"undecided: the {which} problem is {self.full if which == 'full' else self.scrubbed}"
        if self.outcome == KEPT:
            return "ok" if self.full == "solved" else "ok (no plan either way)"
        if self.scrubbed != "solved":
            return "plan lost"
        return f"longer optimum: {self.scrubbed_length} steps, not {self.full_length}"


def check_scrub(
    domain: ir.Domain,
    sampler_ref: str | None = None,
    problems: int | list[str] = 6,
    planner: str = "fd-opt-lmcut",
    timeout: float = 30.0,
    mode: str = "paths",
    seed: int = 0,
) -> list[CheckedProblem]:
    """Plan problems optimally, full and scrubbed: `problems` sampled ones (one per generated
    tiny scene) with `sampler_ref`, or the problem files `problems` names (a user's own)."""
    from tgc.backends.planners import planner as get_planner

    if not get_planner(planner).optimal:
        raise TgcError(
            f"--planner {planner} is not optimal", hint="the check compares optimal lengths: fd-opt-lmcut, symk"
        )
    given = _given(domain, problems) if isinstance(problems, list) else _sampled(domain, sampler_ref, problems, seed)
    return [_check(domain, name, full, planner, timeout, mode) for name, full in given]


def _given(domain: ir.Domain, paths: list[str]):
    """(file, problem) of each file named, or each problem*.pddl / *.pddl in a folder named."""
    from pathlib import Path

    from tgc.loading import load_problem

    files = []
    for ref in paths:
        path = Path(ref)
        if path.is_dir():
            found = sorted(path.glob("*.pddl"), key=lambda p: (len(p.stem), p.stem))
            found = [p for p in found if p.stem != "domain"]
            if not found:
                raise TgcError(f"--problems {ref}: the folder holds no .pddl problem")
            files += found
        else:
            files.append(path)
    for path in files:
        yield str(path), load_problem(path, domain)


def _sampled(domain: ir.Domain, sampler_ref: str | None, count: int, seed: int):
    from tgc.dsl.sampler import check_sampler, load_sampler
    from tgc.passes.bind import bind
    from tgc.passes.sample import SceneCannotServe, TaskSampler
    from tgc.scenes.generator import generate

    if sampler_ref is None:
        raise TgcError("tgc scrub --check needs --sampler SAMPLER or --problems FILE...", hint="see tgc scrub --help")
    sampler = load_sampler(sampler_ref)
    check_sampler(sampler, domain)
    made = 0
    for index in range(20 * count):
        if made == count:
            return
        scene = generate("tiny", seed * 1000 + index)
        try:
            task = TaskSampler(sampler, domain, scene).task(seed, 0)
        except SceneCannotServe:
            continue
        made += 1
        yield scene.name, bind(domain, scene, task)
    if not made:
        raise TgcError(f"no generated scene gives the tasks of sampler {sampler.name}", hint="check its goal's where")


def _check(domain: ir.Domain, name: str, full: ir.Problem, planner: str, timeout: float, mode: str) -> CheckedProblem:
    from tgc.passes.scrub import scrub
    from tgc.planning import plan

    small = scrub(domain, full, mode)
    full_plan = plan(domain, full, planner, timeout=timeout)
    small_plan = plan(domain, small, planner, timeout=timeout)
    checked = CheckedProblem(
        name,
        full_plan.status,
        full_plan.length if full_plan.status == "solved" else None,
        small_plan.status,
        small_plan.length if small_plan.status == "solved" else None,
        len(small.objects),
        len(full.objects),
    )
    if checked.outcome == LOST:
        kept = {o.name for o in small.objects}
        checked.dropped_used = sorted(full_plan.plan_objects() - kept)
        roots = _roots(domain, full, checked.dropped_used) or checked.dropped_used
        checked.suggestions = sorted({s for o in roots for s in _keepers(domain, full, o, kept)})
    return checked


def _roots(domain: ir.Domain, problem: ir.Problem, dropped: list[str]) -> list[str]:
    """The dropped objects that the declared relations would not bring along once others are
    kept: not of a type SCRUB reaches by following (a kept item's place and room, the rooms
    between kept rooms)."""
    relations, types = domain.relations, ir.TypeHierarchy(domain)
    reached = set()
    for names, position in ((relations.follow, 1), (relations.follow_back, 0), (relations.connectivity, 0)):
        for name in names:
            reached.add(domain.predicate(name).parameters[position].type)
    kinds = {o.name: o.type for o in problem.objects}
    return [o for o in dropped if not any(types.is_subtype(kinds[o], t) for t in reached)]


def _keepers(domain: ir.Domain, problem: ir.Problem, dropped: str, kept: set[str]) -> list[str]:
    """The declarations that would have kept `dropped`: a relation of the initial state linking it
    to a kept object, in the direction SCRUB follows it; else its type under `keep`."""
    relations = domain.relations
    out = []
    for fact in problem.init:
        names = [a.name for a in fact.args]
        if len(names) != 2 or dropped not in names:
            continue
        first, second = names
        if second == dropped and first in kept and fact.predicate not in relations.follow:
            out.append(f"follow: {fact.predicate} (keeps the second argument of a kept first)")
        if first == dropped and second in kept and fact.predicate not in relations.follow_back:
            out.append(f"follow_back: {fact.predicate} (keeps the first argument of a kept second)")
    if not out:
        kind = next(o.type for o in problem.objects if o.name == dropped)
        out.append(f"keep: {kind} (nothing in the initial state links '{dropped}' to a kept object)")
    return out
