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
from functools import partial

from tgc import ir
from tgc.dsl.sampler import Sampler
from tgc.errors import TgcError
from tgc.passes.bind import CLASS_KINDS, SceneQuery, Task, known_classes, resolve_values, scene_domains
from tgc.scenes.knowledge import knowledge
from tgc.scenes.model import SceneGraph, natural_key


class SceneCannotServe(TgcError):
    """This scene cannot give the sampler's tasks (no start that fits, too few goals); another may."""


class TaskSampler:
    """The candidates of one sampler on one scene, computed once, then any number of tasks."""

    def __init__(self, sampler: Sampler, scene: SceneGraph, start_where: ir.Formula, start_kind: str):
        self.sampler, self.scene = sampler, scene
        relations = scene.relations()
        self.domains = scene_domains(scene)
        query = SceneQuery(relations, self.domains, {})
        entities = set(scene.graph) | {c for kind in CLASS_KINDS for c in self.domains[kind]}
        self.resolve = partial(resolve_values, names=entities, classes=known_classes(scene, knowledge()), inputs=set())
        names = list(sampler.choose)
        found = {tuple(b[v] for v in names) for b in query.solutions(self.resolve(sampler.where), sampler.choose)}
        self.candidates = sorted(found, key=lambda t: [natural_key(x) for x in t])
        counted = [self._counts(query, dict(zip(names, c))) for c in self.candidates] if sampler.weight else []
        self.counts = dict(zip(self.candidates, counted))
        self.weights = [self._weight(env) for env in counted] if sampler.weight else None
        start = sampler.start_input
        where = self.resolve(ir.combine(ir.And, [start_where, sampler.start_where]))
        self.starts = [p for p in self.domains[start_kind] if query.holds(where, {start: p}, {start: start_kind})]

    def _counts(self, query: SceneQuery, binding: dict[str, str]) -> dict[str, int]:
        """The weight's counts for one candidate (how many items of its class, ...)."""
        counts = {}
        for name, (counted, f) in self.sampler.weight.counts.items():
            solutions = query.solutions(self.resolve(f), {c.name: c.type for c in counted}, binding)
            counts[name] = len({tuple(s[c.name] for c in counted) for s in solutions})
        return counts

    def _weight(self, counts: dict[str, int]) -> float:
        weight = self.sampler.weight
        return weight.builder.with_env({**self.sampler.params, **counts}).value(weight.expression)

    def _allowed(self, candidate: tuple[str, ...], used: dict[str, Counter], names: list[str]) -> bool:
        """No `distinct` value used more often than its limit (once, or its count)."""
        for variable, limit in self.sampler.distinct.items():
            most = 1 if limit is None else self.counts[candidate][limit]
            if used[variable][candidate[names.index(variable)]] >= most:
                return False
        return True

    def task(self, seed: int, index: int, count: int | None = None) -> Task:
        s = self.sampler
        count = s.count if count is None else count
        rng = random.Random(f"tgc:{seed}:{self.scene.name}:{index}")
        if not self.starts:
            raise SceneCannotServe(
                f"scene '{self.scene.name}': no {s.start_input} satisfies the sampler's start rule",
                hint=f"sampler {s.name}: see its start rule and the domain's scene input",
            )
        start = rng.choice(self.starts)
        names = list(s.choose)
        used: dict[str, Counter] = {v: Counter() for v in s.distinct}
        goals: list[tuple[str, ...]] = []
        for _ in range(count):
            pool = [
                (c, w)
                for c, w in zip(self.candidates, self.weights or [1.0] * len(self.candidates))
                if w > 0 and c not in goals and self._allowed(c, used, names)
            ]
            if not pool:
                raise SceneCannotServe(
                    f"scene '{self.scene.name}' gives only {len(goals)} distinct goal(s) for sampler {s.name}, "
                    f"which asks for {count}",
                    hint=f"the candidates are {s.literal.predicate}({', '.join(names)}) where {s.where_text}; "
                    f"distinct: {', '.join(s.distinct) or 'none'}; {len(self.candidates)} candidate(s) in all. "
                    "Lower k or use a larger scene",
                )
            chosen = rng.choices([c for c, _ in pool], weights=[w for _, w in pool])[0]
            goals.append(chosen)
            for v in s.distinct:
                used[v][chosen[names.index(v)]] += 1
        atoms = [
            ir.Atom(s.literal.predicate, tuple(ir.Constant(dict(zip(names, g))[a.name]) for a in s.literal.args))
            for g in goals
        ]
        return Task({s.start_input: start}, ir.combine(ir.And, atoms))
