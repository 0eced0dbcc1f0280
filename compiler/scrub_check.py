"""`tgc scrub --check`: does a domain's `scrub:` section keep plans and optimal lengths?

SCRUB keeps the goal's objects and the `keep` types, then closes over the declared relations:
`follow` p(x, y) keeps y once x is kept, `follow_back` keeps x once y is, and `connectivity` is the
room graph. A plan of the scrubbed problem solves the full one (tgc validates it there), but a
section that misses a relation drops objects plans need: the scrubbed problem loses its plans, or
its optimal plans get longer. This check samples small problems from generated scenes, plans
each optimally full and scrubbed, and for every plan lost or optimum lengthened names the
objects of the full optimal plan that SCRUB dropped and the declaration that would have kept each.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from tgc import ir
from tgc.errors import TgcError


@dataclass
class CheckedProblem:
    scene: str
    full: str  # status of the full problem's plan, "solved" or why not
    full_length: int | None
    scrubbed: str
    scrubbed_length: int | None
    kept: int
    total: int
    dropped_used: list[str] = field(default_factory=list)  # objects of the full plan that SCRUB dropped
    suggestions: list[str] = field(default_factory=list)

    @property
    def verdict(self) -> str:
        if self.full != "solved":
            return f"undecided: the full problem is {self.full}"
        if self.scrubbed != "solved":
            return "plan lost"
        if self.scrubbed_length > self.full_length:
            return f"optimum longer by {self.scrubbed_length - self.full_length}"
        return "ok"


def check_scrub(
    domain: ir.Domain,
    sampler_ref: str,
    problems: int = 6,
    planner: str = "fd-opt-lmcut",
    timeout: float = 30.0,
    mode: str = "paths",
    seed: int = 0,
) -> list[CheckedProblem]:
    """Plan `problems` sampled problems optimally, full and scrubbed (one per generated tiny scene)."""
    from tgc.backends.planners import planner as get_planner
    from tgc.dsl.sampler import check_sampler, load_sampler
    from tgc.passes.bind import bind
    from tgc.passes.sample import SceneCannotServe, TaskSampler
    from tgc.passes.scrub import scrub
    from tgc.planning import plan
    from tgc.scenes.generator import generate

    if not get_planner(planner).optimal:
        raise TgcError(
            f"--planner {planner} is not optimal", hint="the check compares optimal lengths: fd-opt-lmcut, symk"
        )
    sampler = load_sampler(sampler_ref)
    check_sampler(sampler, domain)
    start = next(i for i in domain.scene.inputs if i.name == sampler.start_input)
    out: list[CheckedProblem] = []
    for index in range(20 * problems):
        if len(out) == problems:
            break
        scene = generate("tiny", seed * 1000 + index)
        try:
            task = TaskSampler(sampler, scene, start.where, start.kind).task(seed, 0)
        except SceneCannotServe:
            continue
        full = bind(domain, scene, task)
        small = scrub(domain, full, mode)
        full_plan = plan(domain, full, planner, timeout=timeout)
        small_plan = plan(domain, small, planner, timeout=timeout)
        checked = CheckedProblem(
            scene.name,
            full_plan.status,
            full_plan.length if full_plan.status == "solved" else None,
            small_plan.status,
            small_plan.length if small_plan.status == "solved" else None,
            len(small.objects),
            len(full.objects),
        )
        if checked.verdict != "ok" and full_plan.status == "solved":
            kept = {o.name for o in small.objects}
            checked.dropped_used = sorted(full_plan.plan_objects() - kept)
            roots = _roots(domain, full, checked.dropped_used) or checked.dropped_used
            checked.suggestions = sorted({s for o in roots for s in _keepers(domain, full, o, kept)})
        out.append(checked)
    if not out:
        raise TgcError(f"no generated scene gives the tasks of sampler {sampler.name}", hint="check its goal's where")
    return out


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
