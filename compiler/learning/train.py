"""`tgc train`: label the training problems with a teacher planner's plans, fit the object and
room scorers (and with `policy`, the relational policy on the choices the plans make, state by
state, on the SCRUBbed problem the teacher planned), keep the best checkpoint of each (lowest
validation loss)."""

from __future__ import annotations

import random
from dataclasses import dataclass

from tgc.errors import Source, TgcError
from tgc.progress import progress_bar


@dataclass
class Training:
    problems: int
    labelled: int
    losses: dict[str, list[tuple[float, float]]]


def train(
    suite_ref: str, teacher: str, epochs: int, seed: int, out, limit=None, timeout=30.0, quiet=False, policy=False
):
    from tgc.bench import resolve_suite
    from tgc.learning.graphs import Vocabulary, goal_objects, problem_graph
    from tgc.learning.model import Example, Model, Policy, Scorer, fit, policy_loss, scorer_loss
    from tgc.loading import load_domain, load_problem
    from tgc.planning import plan

    suite = resolve_suite(suite_ref, "train")
    domain = load_domain(suite.domain, suite.params)
    vocabulary = Vocabulary.of(domain)
    room_type = None
    if domain.relations and domain.relations.connectivity:
        room_type = domain.predicate(domain.relations.connectivity[0]).parameters[0].type
    examples: dict[str, list] = {"objects": [], "rooms": [], **({"policy": []} if policy else {})}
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
        if policy:
            examples["policy"].append(_choices(domain, problem, report, vocabulary))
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
        module = Policy(vocabulary) if which == "policy" else Scorer(vocabulary.node_features, vocabulary.edge_features)
        bar = progress_bar(epochs, "epoch", quiet, desc=f"{which} scorer" if which != "policy" else which)

        def step(train_loss, validation_loss, bar=bar):
            bar.set_postfix(train=f"{train_loss:.3f}", validation=f"{validation_loss:.3f}")
            bar.update()

        # split by problem, so no state of a held-out plan is trained on
        training = _flat([items[i] for i in order[held:]], which)
        validation = _flat([items[i] for i in order[:held]], which)
        loss = (policy_loss if which == "policy" else scorer_loss)(module, training + validation)
        losses[which] = fit(module, loss, training, validation, epochs, seed, step)
        bar.close()
        scorers[which] = module
    Model(vocabulary, scorers["objects"], scorers["rooms"], room_type, scorers.get("policy")).save(out)
    return Training(len(problems), len(examples["objects"]), losses)


def _flat(items: list, which: str) -> list:
    return [choice for plan in items for choice in plan] if which == "policy" else items


def _choices(domain, problem, report, vocabulary) -> list:
    """The teacher's choices in each state of its plan, on the SCRUBbed problem it planned."""
    from tgc.learning.policy import StateView, choices
    from tgc.passes.ground import ground
    from tgc.passes.scrub import scrub
    from tgc.validate import parse_plan

    target = scrub(domain, problem, report.scrub) if report.scrub else problem
    view = StateView(domain, target, ground(domain, target), vocabulary)
    steps = [(s.action, s.args) for s in parse_plan(Source("plan", "\n".join(report.plan)))]
    return choices(view, steps)
