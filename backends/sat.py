"""SAT encodings of a ground problem for a horizon T, in DIMACS CNF, and decoding of models.

Variables: each fluent at steps 0..T, each action at steps 0..T-1, then auxiliaries. Clauses:
the initial state at 0, the goal at T, each action's preconditions at t and effects at t+1,
explanatory frame axioms (a fluent changes only when an action taken changes it), and per
encoding:

- `sequential`: at most one action per step (a sequential counter, Sinz 2005: linear size).
  The first satisfiable horizon is the optimal plan length.
- `exists-step` (Rintanen, Heljanko & Niemelä 2006): several actions per step, executable in
  one fixed order (the ground problem's): an action taken may not falsify a precondition of a
  later action of the same step, encoded with one chain of auxiliaries per fluent literal
  (linear size). Fewer steps, so faster, but the length is not optimal.

`mutexes=True` adds at-most-one constraints over fact groups the ground problem provably keeps
at most one of true (balanced groups: each action that adds one deletes one it requires), which
prune the search without changing the models' plans.
"""

from __future__ import annotations

import json
from collections import defaultdict
from dataclasses import astuple, dataclass, field

from tgc.passes.ground import GroundProblem, mutex_groups

ENCODINGS = ("sequential", "exists-step")


@dataclass
class Encoding:
    problem: GroundProblem
    horizon: int
    kind: str
    clauses: list[list[int]] = field(default_factory=list)
    names: list[list] = field(default_factory=list)  # per variable: ["fluent", atom, t] / ["action", text, t, order]

    def new(self, *name) -> int:
        self.names.append(list(name))
        return len(self.names)

    def fluent(self, f: int, t: int) -> int:
        return 1 + t * len(self.problem.fluents) + f

    def action(self, a: int, t: int) -> int:
        return 1 + (self.horizon + 1) * len(self.problem.fluents) + t * len(self.problem.actions) + a

    def at_most_one(self, literals: list[int], what: str) -> None:
        if len(literals) <= 4:
            self.clauses += [[-a, -b] for i, a in enumerate(literals) for b in literals[i + 1 :]]
            return
        previous = None
        for i, x in enumerate(literals):
            if i == len(literals) - 1:
                self.clauses.append([-x, -previous])
                break
            counter = self.new("aux", what, i)
            self.clauses.append([-x, counter])
            if previous is not None:
                self.clauses += [[-previous, counter], [-x, -previous]]
            previous = counter


def atom_text(atom: tuple[str, ...]) -> str:
    return "(" + " ".join(atom) + ")"


def encode(problem: GroundProblem, horizon: int, kind: str = "sequential", mutexes: bool = False) -> Encoding:
    if kind not in ENCODINGS:
        raise ValueError(f"unknown encoding {kind!r}")
    enc = Encoding(problem, horizon, kind)
    for t in range(horizon + 1):
        enc.names += [["fluent", atom_text(atom), t] for atom in problem.fluents]
    for t in range(horizon):
        enc.names += [["action", str(a), t, i] for i, a in enumerate(problem.actions)]
    enc.clauses += [[enc.fluent(f, 0) if f in problem.init else -enc.fluent(f, 0)] for f in range(len(problem.fluents))]
    enc.clauses += [[enc.fluent(f, horizon)] for f in problem.goal]
    enc.clauses += [[-enc.fluent(f, horizon)] for f in problem.goal_false]
    groups = mutex_groups(problem) if mutexes else []
    for t in range(horizon):
        causes: dict[tuple[int, bool], list[int]] = defaultdict(list)  # (fluent, made true?) → variables at t
        for i, a in enumerate(problem.actions):
            x = enc.action(i, t)
            enc.clauses += [[-x, enc.fluent(f, t)] for f in a.pre]
            enc.clauses += [[-x, -enc.fluent(f, t)] for f in a.pre_false]
            fires = [(x, a.add, a.delete)]
            for number, c in enumerate(a.conditional):
                e = enc.new("aux", f"effect {number} of {a}", t)  # e ↔ x ∧ condition at t
                condition = [enc.fluent(f, t) for f in c.when] + [-enc.fluent(f, t) for f in c.when_false]
                enc.clauses += [[-e, x], *([-e, lit] for lit in condition), [e, -x, *(-lit for lit in condition)]]
                fires.append((e, c.add, c.delete))
            for cause, add, delete in fires:
                enc.clauses += [[-cause, enc.fluent(f, t + 1)] for f in add]
                for f in delete:  # unless another firing effect of the action adds f (add wins)
                    rescue = [other for other, other_add, _ in fires if other is not cause and f in other_add]
                    enc.clauses.append([-cause, -enc.fluent(f, t + 1), *rescue])
                for f in add:
                    causes[(f, True)].append(cause)
                for f in delete:
                    causes[(f, False)].append(cause)
        for f in range(len(problem.fluents)):
            now, then = enc.fluent(f, t), enc.fluent(f, t + 1)
            enc.clauses.append([now, -then, *causes[(f, True)]])
            enc.clauses.append([-now, then, *causes[(f, False)]])
        if kind == "sequential":
            enc.at_most_one([enc.action(i, t) for i in range(len(problem.actions))], f"one action at {t}")
        else:
            _exists_step(enc, t)
    for t in range(horizon + 1):
        for number, group in enumerate(groups):
            enc.at_most_one([enc.fluent(f, t) for f in group], f"mutex group {number} at {t}")
    return enc


def _exists_step(enc: Encoding, t: int) -> None:
    """No action taken at t falsifies a precondition (or effect condition) of an action after it
    in the fixed order at t: per fluent literal, a chain of auxiliaries set by each falsifier and
    read by each later reader."""
    falsifiers, readers = defaultdict(set), defaultdict(set)
    for i, a in enumerate(enc.problem.actions):
        # conservatively, an effect condition is read and a conditional effect may happen
        for when, when_false, add, delete in [(a.pre, a.pre_false, a.add, a.delete), *map(astuple, a.conditional)]:
            for f in when:
                readers[(f, True)].add(i)
            for f in when_false:
                readers[(f, False)].add(i)
            for f in delete:
                falsifiers[(f, True)].add(i)
            for f in add:
                falsifiers[(f, False)].add(i)
    for literal in sorted(readers.keys() & falsifiers.keys()):
        chain = None
        for i in sorted(readers[literal] | falsifiers[literal]):
            x = enc.action(i, t)
            if i in readers[literal] and chain is not None:
                enc.clauses.append([-x, -chain])
            if i in falsifiers[literal]:
                link = enc.new("aux", f"chain {literal} at {t}", i)
                enc.clauses.append([-x, link])
                if chain is not None:
                    enc.clauses.append([-chain, link])
                chain = link


def dimacs(enc: Encoding) -> str:
    header = [
        f"c tgc {enc.kind} encoding, horizon {enc.horizon}: {len(enc.problem.fluents)} fluents, "
        f"{len(enc.problem.actions)} actions; variables are named in varmap.json",
        f"p cnf {len(enc.names)} {len(enc.clauses)}",
    ]
    return "\n".join(header + [" ".join(map(str, c)) + " 0" for c in enc.clauses]) + "\n"


def varmap(enc: Encoding) -> str:
    """JSON, one variable a line, so a golden diff shows which variables changed."""
    lines = [f"{json.dumps(str(v))}: {json.dumps(name)}" for v, name in enumerate(enc.names, 1)]
    head = f'{{"encoding": {json.dumps(enc.kind)}, "horizon": {enc.horizon}, "variables": {{\n'
    return head + ",\n".join(lines) + "\n}}\n"


def decode(names: dict[str, list], model) -> list[str]:
    """The plan in a model: the actions true at each step, in step order and, within a step,
    in the encoding's fixed order."""
    true = {str(v) for v in model if v > 0}
    taken = [names[v] for v in true if v in names and names[v][0] == "action"]
    return [entry[1] for entry in sorted(taken, key=lambda e: (e[2], e[3]))]
