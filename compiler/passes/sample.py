"""Sample a task on a scene: the pass (sampler, scene, seed, index) → Task (start and goal).

Rules of the official generator, declared by the sampler spec: the agent starts at a random
door place; goal literals are drawn one after another from the candidates that satisfy the
spec's `where`, each `distinct` variable's value at most once and no literal twice, weighted
if the spec says so. Draws are sequential from one random stream per (seed, scene, problem),
so the k=1 goal is a prefix of the k=2 and k=10 goals for the same seed.
"""

from __future__ import annotations

import random
from collections import Counter

from tgc import ir
from tgc.dsl.sampler import Sampler, draw_where
from tgc.errors import TgcError
from tgc.passes.bind import BoundScene, Task, condition_text, each_values
from tgc.scenes.model import SceneGraph, natural_key


class SceneCannotServe(TgcError):
    """This scene cannot give the sampler's tasks (no start that fits, too few goals); another may."""


class TaskSampler:
    """The candidates of one sampler on one scene, computed once where they can be (a goal whose
    where names no input), then any number of tasks."""

    def __init__(self, sampler: Sampler, domain: ir.Domain, scene: SceneGraph):
        self.sampler, self.domain, self.scene = sampler, domain, scene
        self.inputs = domain.scene.inputs
        named = {i.name for i in self.inputs}
        self.goal_uses_inputs = any(
            (isinstance(n, ir.Atom) and n.predicate in named)
            or any(isinstance(t, ir.Constant) and t.name in named for t in _terms(n))
            for f in (sampler.where, *(f for _, f in (sampler.weight.counts.values() if sampler.weight else ())))
            for n in ir.walk(f)
        )
        self.goals = None if self.goal_uses_inputs else self._goals(BoundScene(domain, scene))

    def _goals(self, bound: BoundScene) -> tuple[list, dict, list | None]:
        """The goal candidates over the inputs chosen in `bound`: (candidates, their counts, weights)."""
        s = self.sampler
        names = list(s.choose)
        found = {tuple(b[v] for v in names) for b in bound.query.solutions(bound.resolve(s.where), s.choose)}
        candidates = sorted(found, key=lambda t: [natural_key(x) for x in t])
        counted = [self._counts(bound, dict(zip(names, c))) for c in candidates] if s.weight else []
        weights = [self._weight(env) for env in counted] if s.weight else None
        return candidates, dict(zip(candidates, counted)), weights

    def _counts(self, bound: BoundScene, binding: dict[str, str]) -> dict[str, int]:
        """The weight's counts for one candidate (how many items of its class, ...)."""
        counts = {}
        for name, (counted, f) in self.sampler.weight.counts.items():
            solutions = bound.query.solutions(bound.resolve(f), {c.name: c.type for c in counted}, binding)
            counts[name] = len({tuple(s[c.name] for c in counted) for s in solutions})
        return counts

    def _weight(self, counts: dict[str, int]) -> float:
        weight = self.sampler.weight
        return weight.builder.with_env({**self.sampler.params, **counts}).value(weight.expression)

    def _allowed(self, candidate: tuple[str, ...], used: dict[str, Counter], names: list[str], counts) -> bool:
        """No `distinct` value used more often than its limit (once, or its count)."""
        for variable, limit in self.sampler.distinct.items():
            most = 1 if limit is None else counts[candidate][limit]
            if used[variable][candidate[names.index(variable)]] >= most:
                return False
        return True

    def _draw_inputs(self, rng: random.Random) -> tuple[BoundScene, dict]:
        """Every scene input of the domain, drawn at random in declaration order: one entity that
        fits, or for a set input one tuple per value of its `each` or the sampler's `count`
        tuples, `distinct` values at most once; SceneCannotServe where none fits."""
        bound = BoundScene(self.domain, self.scene)
        drawn = {}
        for i in self.inputs:
            extra = draw_where(self.sampler, i)
            fits = bound.candidates(i, extra)
            value = self._draw(i, fits, rng, bound)
            if value is None:
                raise SceneCannotServe(
                    f"scene '{self.scene.name}': {bound.none_fits(i, extra)}",
                    hint=f"sampler {self.sampler.name}: another scene may give it",
                )
            bound.choose(i, value)
            drawn[i.name] = value
        return bound, drawn

    def _draw(self, i, fits: list, rng: random.Random, bound: BoundScene):
        if not i.is_set:
            return rng.choice(fits) if fits else None
        draw = self.sampler.inputs.get(i.name)
        distinct = [[p.name for p in i.parameters].index(d) for d in (draw.distinct if draw else ())]
        used: set[tuple[int, str]] = set()
        chosen: list[tuple[str, ...]] = []

        def take(options):
            options = [t for t in options if t not in chosen and not any((k, t[k]) in used for k in distinct)]
            if not options:
                return False
            pick = rng.choice(options)
            chosen.append(pick)
            used.update((k, pick[k]) for k in distinct)
            return True

        if i.each is not None:
            at = [p.name for p in i.parameters].index(i.each)
            for v in each_values(i, bound.domains):
                if not take([t for t in fits if t[at] == v]):
                    return None
        else:
            for _ in range(draw.count if draw and draw.count else 0):
                if not take(fits):
                    return None
        return tuple(chosen)

    def task(self, seed: int, index: int, count: int | None = None) -> Task:
        s = self.sampler
        count = s.count if count is None else count
        rng = random.Random(f"tgc:{seed}:{self.scene.name}:{index}")
        bound, drawn = self._draw_inputs(rng)
        candidates, counts, weights = self.goals if self.goals is not None else self._goals(bound)
        names = list(s.choose)
        used: dict[str, Counter] = {v: Counter() for v in s.distinct}
        goals: list[tuple[str, ...]] = []
        for _ in range(count):
            pool = [
                (c, w)
                for c, w in zip(candidates, weights or [1.0] * len(candidates))
                if w > 0 and c not in goals and self._allowed(c, used, names, counts)
            ]
            if not pool:
                raise SceneCannotServe(
                    f"scene '{self.scene.name}' gives only {len(goals)} distinct goal(s) for sampler {s.name}, "
                    f"which asks for {count}",
                    hint=f"the candidates are {s.literal.predicate}({', '.join(names)}) where {s.where_text}; "
                    f"distinct: {', '.join(s.distinct) or 'none'}; {len(candidates)} candidate(s) in all"
                    + (". Lower k or use a larger scene" if candidates else f"; none satisfies {_failing(s, bound)}"),
                )
            chosen = rng.choices([c for c, _ in pool], weights=[w for _, w in pool])[0]
            goals.append(chosen)
            for v in s.distinct:
                used[v][chosen[names.index(v)]] += 1
        atoms = [
            ir.Atom(
                s.literal.predicate,
                tuple(
                    ir.Constant(dict(zip(names, g))[a.name]) if isinstance(a, ir.Variable) else a
                    for a in s.literal.args
                ),
            )
            for g in goals
        ]
        return Task(drawn, ir.combine(ir.And, atoms), comment=drawn_inputs(drawn))


def drawn_inputs(drawn: dict) -> str:
    """The drawn inputs as the problem file's comment says them, `--input` ready: a set input's
    tuples as a:b,c:d."""
    said = [
        f"{name}=" + (",".join(":".join(t) for t in value) if isinstance(value, tuple) else value)
        for name, value in drawn.items()
    ]
    return "inputs: " + " ".join(said) if said else ""


def _failing(sampler: Sampler, bound: BoundScene) -> str:
    """The first condition of the goal's where that no candidate satisfies."""
    where = sampler.where
    parts = list(where.operands) if isinstance(where, ir.And) else [where]
    for n in range(1, len(parts) + 1):
        f = bound.resolve(ir.combine(ir.And, parts[:n]))
        if next(iter(bound.query.solutions(f, sampler.choose)), None) is None:
            return condition_text(parts[n - 1])
    return "the goal's where"


def _terms(node) -> tuple:
    if isinstance(node, ir.Atom):
        return node.args
    if isinstance(node, ir.Equals):
        return (node.left, node.right)
    return ()
