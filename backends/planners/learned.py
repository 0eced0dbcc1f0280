"""The learned planners: object scores (a trained GNN, a room-level GNN, or uniform random)
drive the incremental loop of tgc.learning.incremental, each attempt planned by fd-lama-first
and validated on the full problem. `ploi`, `hier` and their `+seek` variants need a model
(`tgc train`, `--model FILE`); `random` and `random+seek` need none."""

from __future__ import annotations

import importlib.util
import random
import time

from tgc.backends.planners.base import Planner

INNER = "fd-lama-first"


class LearnedPlanner(Planner):
    optimal = False
    chooses_objects = True
    cost_aware = True  # its planner (INNER) is

    def __init__(self, name: str, scoring: str, seek: bool):
        self.name, self.scoring, self.seek = name, scoring, seek
        what = {"ploi": "PLOI object GNN", "hier": "room-level GNN", "random": "uniform random scores"}[scoring]
        self.engine = f"{what}{' + SEEK' if seek else ''}, {INNER} per step"

    def unavailable(self) -> str | None:
        if self.scoring == "random" or importlib.util.find_spec("torch"):
            return None
        return "PyTorch is not installed (pip install 'tgc[learn]')"

    def plan_ir(self, domain, problem, timeout, memory_mb, model_path, start):
        """The report of the incremental loop, with its replanning steps and objects used."""
        from tgc.attempt import PlanReport, attempt
        from tgc.errors import TgcError
        from tgc.learning.graphs import Vocabulary, problem_graph
        from tgc.learning.incremental import incremental, kept_objects, kept_rooms, object_thresholds, room_thresholds
        from tgc.passes.scrub import rooms_by_object

        if self.scoring == "random":
            rng = random.Random(f"{problem.name}:{self.name}")
            scores = {o.name: rng.random() for o in problem.objects}
        else:
            if model_path is None:
                raise TgcError(f"planner '{self.name}' needs a trained model", hint="add --model MODEL.pt (tgc train)")
            from tgc.learning.model import Model

            model = Model.load(model_path)
            if model.vocabulary != Vocabulary.of(domain):
                raise TgcError(f"{model_path} was trained on another domain than {domain.name}")
            graph = problem_graph(domain, problem, model.vocabulary)
            scores = model.scores(graph, "rooms" if self.scoring == "hier" else "objects")
        report = PlanReport("error", self.name, objects_total=len(problem.objects), facts_total=len(problem.init))
        engine = _inner()
        clock = [start]

        def solve(sub, left):
            report.objects_kept, report.facts_kept = len(sub.objects), len(sub.init)
            attempt(report, engine, domain, problem, sub, left, memory_mb, clock[0])
            clock[0] = time.perf_counter()
            return report

        if self.scoring == "hier":
            rooms_of = rooms_by_object(domain, problem)
            room_scores = {r: s for r, s in scores.items() if r in {x for v in rooms_of.values() for x in v}}
            choose = lambda t, always: kept_rooms(problem, rooms_of, room_scores, t, always)
            thresholds = room_thresholds()
        else:
            choose = lambda t, always: kept_objects(problem, scores, t, always)
            thresholds = object_thresholds(scores)
        _, steps, used = incremental(domain, problem, choose, thresholds, self.seek, solve, timeout)
        report.replanning_steps, report.objects_used = steps, used
        return report


def _inner():
    from tgc.backends.planners import planner

    return planner(INNER)


LEARNED = [
    LearnedPlanner(name, scoring, seek)
    for scoring in ("ploi", "hier", "random")
    for name, seek in ((scoring, False), (f"{scoring}+seek", True))
]
