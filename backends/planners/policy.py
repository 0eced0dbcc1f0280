"""The relational policy planner, the paper's relational policy learning row: a graph network
over the state's objects and facts (and the goal's) scores every applicable ground action, the
best whose successor was visited least is taken, until the goal or a step bound, and the walk's
cycles are cut out of the plan (tgc.learning.policy). The policy is learned by imitation of a
teacher's plans (`tgc train --policy`). Runs in a child process (`python -m tgc.learning.policy
DOMAIN PROBLEM MODEL`) under tgc's hard limits; it never proves a problem unsolvable, so a
failure is an error (the bound) or a timeout."""

from __future__ import annotations

import copy
import importlib.util
from pathlib import Path

from tgc.backends.planners.child import ChildPlanner


class RelationalPolicy(ChildPlanner):
    engine = "relational GNN policy (tgc train --policy), greedy with cycle detection"
    module = "tgc.learning.policy"  # not imported with the planners: runpy would warn
    needs_model = True

    def __init__(self, name: str):
        self.name, self.optimal, self.arguments = name, False, ()

    def unavailable(self) -> str | None:
        return None if importlib.util.find_spec("torch") else "PyTorch is not installed (pip install 'tgc[learn]')"

    def with_model(self, domain, model_path) -> RelationalPolicy:
        from tgc.errors import TgcError
        from tgc.learning.graphs import Vocabulary
        from tgc.learning.model import Model

        if model_path is None:
            hint = "add --model MODEL.pt (tgc train --policy)"
            raise TgcError(f"planner '{self.name}' needs a trained policy", hint=hint)
        model = Model.load(model_path)
        if model.policy is None:
            raise TgcError(f"{model_path} holds no relational policy", hint="train one with `tgc train --policy`")
        if model.vocabulary != Vocabulary.of(domain):
            raise TgcError(f"{model_path} was trained on another domain than {domain.name}")
        running = copy.copy(self)
        running.arguments = (str(Path(model_path).resolve()),)
        return running
