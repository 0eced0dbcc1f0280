"""A seeded differential test of tgc against Fast Downward and unified-planning, on generated PDDL.

Each case is a small random domain and problem (typed, with constants, negative and disjunctive
conditions, equality, quantifiers, conditional and universal effects, derived predicates, action
costs; now and then a type named `number`, an object named like its type, an action whose only
effect is its cost). For each, tgc's reader, its PDDL output and its planners are checked
against Fast Downward (its own translator and search on the files) and unified-planning (its
PDDL reader and plan validator), which are independent of tgc:

- tgc reads what it generates, and its PDDL output reads back to the same output;
- Fast Downward reads tgc's output always, UP wherever it reads the original;
- Fast Downward's lama-first on tgc's output answers as on the original (a plan, or none);
- tgc's planners never call unsolvable what Fast Downward solves, never end in an error, every
  tgc plan is valid to UP's validator on UP's own reading of the original files, and every Fast
  Downward plan is valid to tgc's validator (a third-party search's invalid plan, which tgc's
  validation turns into `invalid`, is counted);
- tgc's fd-opt-lmcut (handed the problem in what LM-cut takes) finds Fast Downward's optimal cost.

    python benchmarks/differential.py --cases 1200   # on demand (docs/results.md's figures)
    tests/test_differential.py                       # in CI: a few dozen cases
"""

from __future__ import annotations

import random
import tempfile
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

TIMEOUT = 10.0  # seconds a planner may take on a case: they are small
SECOND_PLANNERS = ("sat", "pyperplan-gbfs-hff", "bfws", "regression", "symk", "mcts", "fd-lama", "ff")
GAVE_UP = "exhausted what it can regress"  # regression's honest non-answer: counted, not a failure
# planners whose search is not tgc's or Fast Downward's: a plan of theirs that tgc's validation
# rejects is reported `invalid` (never solved) and counted, not a failure of tgc's
THIRD_PARTY = ("bfws",)


# ---------------------------------------------------------------- generation


@dataclass
class _Vocabulary:
    types: list[str]
    parents: dict[str, str]
    predicates: dict[str, list[str]]  # name → parameter types
    derived: dict[str, list[str]]
    constants: dict[str, str]
    objects: dict[str, str]

    def of(self, type_name: str, names: dict[str, str]) -> list[str]:
        """The names (objects, constants or variables in `names`) of `type_name` or below it."""
        return [n for n, t in names.items() if self.is_a(t, type_name)]

    def is_a(self, t: str, wanted: str) -> bool:
        while t is not None:
            if t == wanted:
                return True
            t = self.parents.get(t)
        return wanted == "object"


class Generator:
    """One random domain and problem, drawn from `seed`."""

    def __init__(self, seed: int):
        self.rng = random.Random(seed)
        self.later = random.Random(seed + 10**6)  # the constructs added later: earlier cases stay as they were
        self.used: set[str] = set()

    def vocabulary(self) -> _Vocabulary:
        rng = self.rng
        base = rng.sample(["block", "room", "tool", "number", "cell"], rng.randint(1, 3))
        if "number" in base and rng.random() < 0.7:  # keep PDDL 2.1's own type rare
            base.remove("number")
        base = base or ["thing"]
        types, parents = list(base), {}
        if rng.random() < 0.4:  # a type below another
            types.append("sub" + base[0])
            parents["sub" + base[0]] = base[0]
        predicates = {}
        for k in range(rng.randint(2, 5)):
            predicates[f"p{k}"] = [rng.choice(types) for _ in range(rng.choice((0, 1, 1, 2)))]
        constants = {"k0": rng.choice(types)} if rng.random() < 0.3 else {}
        objects = {}
        for t in types:
            for i in range(rng.randint(1, 3)):
                objects[f"{t[0]}{t[-1]}{i}"] = t
        if rng.random() < 0.15:  # an object named like its type: legal PDDL, one namespace elsewhere
            objects[types[0]] = types[0]
        derived = {}
        if rng.random() < 0.3:
            derived["d0"] = [rng.choice(types) for _ in range(rng.randint(0, 1))]
        if self.later.random() < 0.2:  # a recursive derived predicate: d1 along r1 from r0
            t = types[0]
            predicates.update(r0=[t], r1=[t, t])
            derived["d1"] = [t]
        return _Vocabulary(types, parents, predicates, derived, constants, objects)

    def atom(self, v: _Vocabulary, names: dict[str, str], predicates: dict[str, list[str]]) -> str | None:
        options = [(p, ts) for p, ts in predicates.items() if all(v.of(t, names) for t in ts)]
        if not options:
            return None
        p, ts = self.rng.choice(options)
        return "(" + " ".join([p, *(self.rng.choice(v.of(t, names)) for t in ts)]) + ")"

    def formula(self, v: _Vocabulary, names: dict[str, str], depth: int, derived: bool = True) -> str:
        rng = self.rng
        predicates = {**v.predicates, **(v.derived if derived else {})}
        roll = rng.random()
        if depth <= 0 or roll < 0.45:
            atom = self.atom(v, names, predicates)
            if atom is None:
                return "(and)"
            if "d0" in atom:
                self.used.add(":derived-predicates")
            if rng.random() < 0.3:
                self.used.add(":negative-preconditions")
                return f"(not {atom})"
            return atom
        if roll < 0.55 and len(names) >= 2:
            self.used.add(":equality")
            a, b = rng.sample(sorted(names), 2)
            return f"(not (= {a} {b}))" if rng.random() < 0.5 else f"(= {a} {b})"
        if roll < 0.75:
            parts = [self.formula(v, names, depth - 1, derived) for _ in range(rng.randint(1, 3))]
            return "(and " + " ".join(parts) + ")"
        if roll < 0.85:
            self.used.add(":disjunctive-preconditions")
            parts = [self.formula(v, names, depth - 1, derived) for _ in range(2)]
            return ("(or " if rng.random() < 0.7 else "(imply ") + " ".join(parts) + ")"
        quantifier = rng.choice(("exists", "forall"))
        self.used.add(":existential-preconditions" if quantifier == "exists" else ":universal-preconditions")
        t = rng.choice(v.types)
        variable = f"?q{depth}"
        body = self.formula(v, {**names, variable: t}, depth - 1, derived)
        return f"({quantifier} ({variable} - {t}) {body})"

    def effects(self, v: _Vocabulary, names: dict[str, str]) -> list[str]:
        rng = self.rng
        out = []
        for _ in range(rng.randint(1, 3)):
            atom = self.atom(v, names, v.predicates)
            if atom is None:
                continue
            literal = f"(not {atom})" if rng.random() < 0.35 else atom
            if rng.random() < 0.2:
                self.used.add(":conditional-effects")
                literal = f"(when {self.formula(v, names, 1, derived=False)} {literal})"
            out.append(literal)
        if rng.random() < 0.15:
            self.used.add(":conditional-effects")
            t = rng.choice(v.types)
            inner = {**names, "?e": t}
            atom = self.atom(v, inner, v.predicates)
            if atom is not None:
                out.append(f"(forall (?e - {t}) (when {self.formula(v, inner, 1, derived=False)} {atom}))")
        return out

    def case(self) -> tuple[str, str]:
        rng = self.rng
        v = self.vocabulary()
        costs = rng.random() < 0.3
        actions = []
        for a in range(rng.randint(2, 4)):
            parameters = {f"?x{i}": rng.choice(v.types) for i in range(rng.randint(0, 2))}
            names = {**parameters, **v.constants}
            precondition = self.formula(v, names, 2)
            effects = [] if (costs and rng.random() < 0.15) else self.effects(v, names)
            if costs:
                effects.append(f"(increase (total-cost) {rng.randint(0, 3)})")
            effect = "(and " + " ".join(effects) + ")" if len(effects) != 1 or rng.random() < 0.5 else effects[0]
            typed = " ".join(f"{n} - {t}" for n, t in parameters.items())
            actions.append(
                f"  (:action a{a} :parameters ({typed})\n    :precondition {precondition}\n    :effect {effect})"
            )
        derived = []
        for name, ts in v.derived.items():
            parameters = {f"?y{i}": t for i, t in enumerate(ts)}
            typed = " ".join(f"{n} - {t}" for n, t in parameters.items())
            if name == "d1":  # recursive: r0, or an r1 from something d1 holds of
                body = "(or (r0 ?y0) (exists (?w - {0}) (and (r1 ?w ?y0) (d1 ?w))))".format(ts[0])
                derived.append(f"  (:derived (d1 {typed}) {body})")
                continue
            rules = 2 if self.later.random() < 0.4 else 1  # several rules for one predicate: PDDL 2.2
            for _ in range(rules):
                body = self.formula(v, {**parameters, **v.constants}, 2, derived=False)
                derived.append(f"  (:derived ({name} {typed}) {body})")
        either = len(v.types) >= 2 and self.later.random() < 0.15
        if either:  # (either ...) parameters, as IPC storage writes them
            a, b = v.types[:2]
            ae = f"  (:action ae :parameters (?x - (either {a} {b}))\n    :precondition (not (e0 ?x))\n"
            actions.append(ae + "    :effect (e0 ?x))")
            self.used.add(":negative-preconditions")
        if v.derived:
            self.used.add(":derived-predicates")
        requirements = sorted({":strips", ":typing", *self.used, *([":action-costs"] if costs else [])})
        declare = lambda ts: " ".join(f"?v{i} - {t}" for i, t in enumerate(ts))  # noqa: E731
        predicates = " ".join(f"({p} {declare(ts)})" for p, ts in {**v.predicates, **v.derived}.items())
        if either:
            predicates += f" (e0 ?v0 - (either {v.types[0]} {v.types[1]}))"
        types = " ".join(f"{t} - {v.parents.get(t, 'object')}" for t in v.types)
        constants = " ".join(f"{c} - {t}" for c, t in v.constants.items())
        domain = "\n".join(
            [
                "(define (domain generated)",
                f"  (:requirements {' '.join(requirements)})",
                f"  (:types {types})",
                *([f"  (:constants {constants})"] if constants else []),
                f"  (:predicates {predicates})",
                *(["  (:functions (total-cost) - number)"] if costs else []),
                *derived,
                *actions,
                ")",
            ]
        )
        everything = {**v.objects, **v.constants}
        init = []
        for p, ts in v.predicates.items():
            for _ in range(rng.randint(0, 3)):
                init.append("(" + " ".join([p, *(rng.choice(v.of(t, everything)) for t in ts)]) + ")")
        goal = " ".join(self.formula(v, everything, 1 if rng.random() < 0.3 else 0) for _ in range(rng.randint(1, 3)))
        if either:
            goal += f" (e0 {self.later.choice(v.of(v.types[1], v.objects))})"
        if "d1" in v.derived and self.later.random() < 0.7:
            goal += f" (d1 {self.later.choice(v.of(v.types[0], v.objects))})"
            self.used.add(":derived-predicates")
        objects = " ".join(f"{o} - {t}" for o, t in v.objects.items())
        problem = "\n".join(
            [
                "(define (problem generated-1) (:domain generated)",
                f"  (:objects {objects})",
                f"  (:init {' '.join(dict.fromkeys(init))}{' (= (total-cost) 0)' if costs else ''})",
                f"  (:goal (and {goal}))",
                *(["  (:metric minimize (total-cost))"] if costs else []),
                ")",
            ]
        )
        return domain + "\n", problem + "\n"


# ---------------------------------------------------------------- checking


@dataclass
class Outcome:
    seed: int
    failures: list[str] = field(default_factory=list)
    notes: Counter = field(default_factory=Counter)  # what happened, by kind: agreements, refusals


def _fast_downward(alias: str, domain: Path, problem: Path, work: Path) -> tuple[str, str | None]:
    """Fast Downward's own translator and search on the files: (status, plan text)."""
    from tgc.backends.planners.fast_downward import aliases, proves_unsolvable, translate_and_search
    from tgc.backends.planners.runner import run_limited

    work.mkdir(parents=True, exist_ok=True)
    run = run_limited(translate_and_search(aliases()[alias], domain, problem), work, TIMEOUT, None)
    plan = work / "plan"
    if plan.is_file():
        return "solved", plan.read_text()
    if run.timed_out:
        return "timeout", None
    if proves_unsolvable(run):
        return "unsolvable", None
    return f"error: {run.tail()[-300:]}", None


def up_problem(domain: Path, problem: Path):
    from unified_planning.io import PDDLReader

    return PDDLReader().parse_problem(str(domain), str(problem))


def up_valid(up_problem, steps) -> bool:
    from unified_planning.engines.plan_validator import SequentialPlanValidator
    from unified_planning.plans import ActionInstance, SequentialPlan

    actions = {a.name.lower(): a for a in up_problem.actions}
    objects = {o.name.lower(): o for o in up_problem.all_objects}
    plan = SequentialPlan([ActionInstance(actions[s.action], [objects[a] for a in s.args]) for s in steps])
    validator = SequentialPlanValidator()
    validator.skip_checks = True
    return validator.validate(up_problem, plan).status.name == "VALID"


def check(seed: int) -> Outcome:
    """One generated case through tgc, Fast Downward and unified-planning."""
    import warnings

    from tgc.backends.pddl import render_domain, render_problem
    from tgc.errors import Source, TgcError
    from tgc.loading import load_domain, load_problem
    from tgc.planning import plan
    from tgc.validate import parse_plan, validate_plan

    warnings.filterwarnings("ignore")
    outcome = Outcome(seed)
    fail = outcome.failures.append
    domain_text, problem_text = Generator(seed).case()
    with tempfile.TemporaryDirectory(prefix="tgc-differential-") as tmp:
        work = Path(tmp)
        original = work / "domain.pddl", work / "problem.pddl"
        original[0].write_text(domain_text)
        original[1].write_text(problem_text)
        try:
            domain = load_domain(str(original[0]))
            problem = load_problem(original[1], domain)
        except TgcError as refused:
            outcome.notes[f"tgc refused to read: {refused.message[:60]}"] += 1
            return outcome
        except Exception as crash:  # noqa: BLE001 - a crash is what this looks for
            fail(f"tgc's reader crashed: {crash!r}")
            return outcome
        ours = work / "ours"
        ours.mkdir()
        written = ours / "domain.pddl", ours / "problem.pddl"
        written[0].write_text(render_domain(domain))
        written[1].write_text(render_problem(problem))
        again = load_domain(str(written[0]))
        if render_domain(again) != written[0].read_text() or render_problem(load_problem(written[1], again)) != (
            written[1].read_text()
        ):
            fail("tgc's PDDL output does not read back to itself")
        try:
            up_original = up_problem(*original)
        except Exception as error:  # noqa: BLE001 - UP may refuse what tgc reads; then it says nothing
            up_original = None
            outcome.notes[f"UP cannot read the original: {type(error).__name__}"] += 1
        if up_original is not None:
            try:
                up_problem(*written)
            except Exception as error:  # noqa: BLE001
                fail(f"UP reads the original but not tgc's output: {error!r}"[:300])
        fd_status, fd_plan = _fast_downward("lama-first", *original, work / "fd")
        ours_status, _ = _fast_downward("lama-first", *written, work / "fd-ours")
        if ours_status.startswith("error"):
            fail(f"Fast Downward cannot read tgc's output: {ours_status}")
        elif fd_status.startswith("error"):
            outcome.notes["Fast Downward refuses the original and reads tgc's output"] += 1
        elif ours_status != fd_status and "timeout" not in (fd_status, ours_status):
            fail(f"Fast Downward on tgc's output: {ours_status}; on the original: {fd_status}")
        if fd_plan is not None:
            verdict = validate_plan(domain, problem, parse_plan(Source("fd-plan", fd_plan)))
            if not verdict:
                fail(f"tgc's validator rejects Fast Downward's plan: {verdict.message}")
        if fd_status.startswith("error"):  # what Fast Downward says of the problem: from tgc's output, then
            fd_status = ours_status
        second = SECOND_PLANNERS[seed % len(SECOND_PLANNERS)]
        for name in ("fd-lama-first", second, "fd-opt-lmcut"):
            try:
                report = plan(domain, problem, name, timeout=TIMEOUT)
            except TgcError:
                outcome.notes[f"{name} refused"] += 1
                continue
            gave_up = report.status == "error" and GAVE_UP in report.message
            if (report.status == "error" and not gave_up) or (report.status == "invalid" and name not in THIRD_PARTY):
                fail(f"{name}: {report.status}: {report.message[-300:]}")
            if report.status == "unsolvable" and fd_status == "solved":
                fail(f"{name} says unsolvable; Fast Downward solves it")
            if report.status == "solved":
                steps = parse_plan(Source("plan", "\n".join(report.plan)))
                if up_original is not None and not up_valid(up_original, steps):
                    fail(f"UP's validator rejects {name}'s plan {report.plan}")
                if fd_status == "unsolvable":
                    fail(f"{name} has a plan; Fast Downward says unsolvable")
            outcome.notes[f"{name} {report.status}"] += 1
            if name == "fd-opt-lmcut" and report.status == "solved":
                optimum, optimal_plan = _fast_downward("seq-opt-lmcut", *original, work / "fd-opt")
                if optimal_plan is not None:
                    cost = validate_plan(domain, problem, parse_plan(Source("opt", optimal_plan))).cost
                    if cost != report.cost:
                        fail(f"fd-opt-lmcut's cost {report.cost}, Fast Downward's optimum {cost}")
        outcome.notes[f"Fast Downward {fd_status.split(':')[0]}"] += 1
    return outcome


# ---------------------------------------------------------------- unified-planning's examples


def up_examples_claimed(engine: str) -> dict:
    """The examples of unified-planning's test suite whose kind tgc's UP engine `engine` claims."""
    from unified_planning.shortcuts import get_environment
    from unified_planning.test.examples import get_example_problems

    from tgc.backends.up_engines import register

    register()
    get_environment().credits_stream = None
    engine_class = get_environment().factory.engine(engine)
    return {n: e for n, e in get_example_problems().items() if engine_class.supports(e.problem.kind)}


def up_example_failures(engine: str, examples: dict) -> dict:
    """The examples `engine` fails: neither solved nor, where there is no plan, proved unsolvable."""
    import warnings

    from unified_planning.shortcuts import OneshotPlanner

    failed = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name, example in examples.items():
            with OneshotPlanner(name=engine) as solver:
                result = solver.solve(example.problem, timeout=30)
            fine = result.status.name.startswith("SOLVED") or (
                result.status.name.startswith("UNSOLVABLE") and not example.valid_plans
            )
            if not fine:
                failed[name] = (result.status.name, [m.message[-300:] for m in result.log_messages])
    return failed


def covering(examples: dict) -> dict:
    """Few of `examples` whose kinds hold every feature any of them has (greedy set cover)."""
    left = set().union(*(e.problem.kind.features for e in examples.values()))
    chosen = {}
    while left:
        name = max(sorted(examples), key=lambda n: len(left & set(examples[n].problem.kind.features)))
        chosen[name] = examples[name]
        left -= set(examples[name].problem.kind.features)
    return chosen
