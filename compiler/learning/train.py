"""`tgc train`: label the training problems with a teacher planner's plans, fit the object and
room scorers, keep the best checkpoint of each (lowest validation loss)."""

from __future__ import annotations

import random
from dataclasses import dataclass

from tgc.errors import TgcError
from tgc.progress import progress_bar


@dataclass
class Training:
    problems: int
    labelled: int
    losses: dict[str, list[tuple[float, float]]]


def train(suite_ref: str, teacher: str, epochs: int, seed: int, out, limit=None, timeout=30.0, quiet=False):
    from tgc.bench import resolve_suite
    from tgc.learning.graphs import Vocabulary, goal_objects, problem_graph
    from tgc.learning.model import Example, Model, Scorer, fit
    from tgc.loading import load_domain, load_problem
    from tgc.planning import plan

    suite = resolve_suite(suite_ref, "train")
    domain = load_domain(suite.domain, suite.params)
    vocabulary = Vocabulary.of(domain)
    room_type = None
    if domain.relations and domain.relations.connectivity:
        room_type = domain.predicate(domain.relations.connectivity[0]).parameters[0].type
    examples: dict[str, list] = {"objects": [], "rooms": []}
    problems = suite.problems[:limit]
    for _, path in progress_bar(len(problems), "problem", quiet, iterable=problems, desc=f"{teacher} plans"):
        problem = load_problem(path, domain)
        report = plan(domain, problem, teacher, timeout=timeout, scrub="instances")
        if report.status != "solved":
            continue  # no labels from a problem the teacher does not solve
        used = report.plan_objects() | goal_objects(problem)
        graph = problem_graph(domain, problem, vocabulary)
        labels = [float(name in used) for name in graph.objects]
        types = {o.name: o.type for o in problem.objects}
        examples["objects"].append(Example(graph, labels, [1.0] * len(labels)))
        examples["rooms"].append(Example(graph, labels, [float(types[n] == room_type) for n in graph.objects]))
    if len(examples["objects"]) < 2:
        raise TgcError(
            f"{teacher} solved {len(examples['objects'])} of {len(problems)} training problems of {suite.name}: "
            "too few to train on",
            hint="use more problems (--limit), a longer --timeout or another teacher",
        )
    order = list(range(len(examples["objects"])))
    random.Random(seed).shuffle(order)
    held = max(1, len(order) // 5)
    scorers, losses = {}, {}
    for which, items in examples.items():
        scorer = Scorer(vocabulary.node_features, vocabulary.edge_features)
        bar = progress_bar(epochs, "epoch", quiet, desc=f"{which} scorer")

        def step(train_loss, validation_loss, bar=bar):
            bar.set_postfix(train=f"{train_loss:.3f}", validation=f"{validation_loss:.3f}")
            bar.update()

        training = [items[i] for i in order[held:]]
        validation = [items[i] for i in order[:held]]
        losses[which] = fit(scorer, training, validation, epochs, seed, step)
        bar.close()
        scorers[which] = scorer
    Model(vocabulary, scorers["objects"], scorers["rooms"], room_type).save(out)
    return Training(len(problems), len(examples["objects"]), losses)
