"""The object scorer: a graph network in PyTorch (PLOI's: MLP node and edge models, three
message-passing steps, one logit per object), trained with binary cross-entropy (positive
weight 10) and Adam on the objects a teacher planner's plans use.

One model file holds two scorers of the same shape: `objects` (every object) and `rooms` (the
room-level scorer of the hierarchical planners, trained on room nodes only), and, where
`tgc train --policy` made it, a relational policy: the same graph network over a *state* (its
facts, the goal's) whose node embeddings, with the action's schema, score each applicable
ground action, trained with cross-entropy on the teacher's choice in each state of its plans.
torch is an optional dependency (`pip install 'tgc[learn]'`); importing this module without it
raises a TgcError that says so.
"""

from __future__ import annotations

import random
from dataclasses import asdict, dataclass
from pathlib import Path

from tgc.errors import TgcError
from tgc.learning.graphs import Graph, Vocabulary
from tgc.learning.policy import Choice

try:
    import torch
    from torch import nn
except ImportError:  # pragma: no cover - exercised where torch is absent
    raise TgcError(
        "the learned planners and `tgc train` need PyTorch", hint="pip install 'tgc[learn]' (CPU build: torch)"
    ) from None

# The graphs are small (hundreds of nodes): one thread is 40x faster than intra-op threads
# contending with the planners that run beside the model.
torch.set_num_threads(1)

HIDDEN = 32
STEPS = 3
POSITIVE_WEIGHT = 10.0


def _mlp(inputs: int, outputs: int) -> nn.Module:
    return nn.Sequential(nn.Linear(inputs, HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, outputs))


class Scorer(nn.Module):
    def __init__(self, node_features: int, edge_features: int):
        super().__init__()
        self.encode_node, self.encode_edge = _mlp(node_features, HIDDEN), _mlp(edge_features, HIDDEN)
        self.edge_model = _mlp(3 * HIDDEN, HIDDEN)
        self.node_model = _mlp(2 * HIDDEN, HIDDEN)
        self.decode = _mlp(HIDDEN, 1)

    def embed(self, nodes, senders, receivers, edges):
        """Each node's embedding after the message passing."""
        h, e = self.encode_node(nodes), self.encode_edge(edges)
        for _ in range(STEPS):
            e = self.edge_model(torch.cat([e, h[senders], h[receivers]], dim=1))
            incoming = torch.zeros_like(h).index_add_(0, receivers, e)
            h = self.node_model(torch.cat([h, incoming], dim=1))
        return h

    def forward(self, nodes, senders, receivers, edges):
        return self.decode(self.embed(nodes, senders, receivers, edges)).squeeze(1)


class Policy(nn.Module):
    """Logits of ground actions in a state: the schema (one-hot) and the embeddings of the
    arguments (zeros past the schema's arity) through an MLP."""

    def __init__(self, vocabulary: Vocabulary):
        super().__init__()
        self.schemas, self.arity = len(vocabulary.actions), max(vocabulary.arities, default=0)
        self.graph = Scorer(vocabulary.node_features, vocabulary.edge_features)
        self.score = _mlp(self.schemas + self.arity * HIDDEN, 1)

    def forward(self, graph_inputs, schemas, arguments):
        """`schemas`: each option's schema index; `arguments`: its argument node indexes, -1
        past its arity."""
        h = self.graph.embed(*graph_inputs)
        padded = torch.cat([h, torch.zeros(1, HIDDEN)])  # index -1: the zero row
        picked = padded[arguments].reshape(len(schemas), self.arity * HIDDEN)
        kinds = nn.functional.one_hot(schemas, self.schemas).float()
        return self.score(torch.cat([kinds, picked], dim=1)).squeeze(1)


def option_tensors(options: list[tuple[int, list[int]]], arity: int):
    """(schema indexes, argument indexes padded with -1) of (schema, arguments) options."""
    schemas = torch.tensor([schema for schema, _ in options], dtype=torch.long)
    arguments = torch.tensor([args + [-1] * (arity - len(args)) for _, args in options], dtype=torch.long)
    return schemas, arguments.reshape(len(options), arity)


def tensors(graph: Graph):
    return (
        torch.tensor(graph.nodes, dtype=torch.float32),
        torch.tensor(graph.senders, dtype=torch.long),
        torch.tensor(graph.receivers, dtype=torch.long),
        torch.tensor(graph.edges, dtype=torch.float32).reshape(len(graph.senders), graph.edge_width),
    )


@dataclass
class Example:
    graph: Graph
    labels: list[float]  # 1 where the teacher's plan uses the object
    mask: list[float]  # 1 where the object counts for this scorer


@dataclass
class Model:
    vocabulary: Vocabulary
    objects: Scorer
    rooms: Scorer
    room_type: str | None
    policy: Policy | None = None

    def action_scores(self, graph: Graph, options: list[tuple[int, list[int]]]) -> list[float]:
        """The policy's logits of `options` in the state `graph` shows."""
        self.policy.eval()
        with torch.no_grad():
            return self.policy(tensors(graph), *option_tensors(options, self.policy.arity)).tolist()

    def scores(self, graph: Graph, which: str = "objects") -> dict[str, float]:
        scorer = self.objects if which == "objects" else self.rooms
        scorer.eval()
        with torch.no_grad():
            logits = scorer(*tensors(graph))
        return dict(zip(graph.objects, torch.sigmoid(logits).tolist()))

    def save(self, path) -> None:
        """The model at `path`, all or none (tgc.files): never a truncated model under `ulimit -f`."""
        import io

        from tgc.files import write_files

        buffer = io.BytesIO()
        torch.save(
            {
                "vocabulary": asdict(self.vocabulary),
                "room_type": self.room_type,
                "objects": self.objects.state_dict(),
                "rooms": self.rooms.state_dict(),
                **({"policy": self.policy.state_dict()} if self.policy is not None else {}),
            },
            buffer,
        )
        path = Path(path)
        write_files(path.parent, {path.name: buffer.getvalue()})

    @classmethod
    def load(cls, path) -> Model:
        """The model of a `tgc train` file, every field checked before use (what is missing,
        of another type, or a weight that is not finite: NaN weights would score every object
        NaN without a word); a TgcError saying which otherwise."""
        from tgc.errors import input_file

        path = Path(path)
        input_file(path)
        try:
            saved = torch.load(path, weights_only=True)
        except Exception as error:  # a file of another kind: torch's own reason
            raise TgcError(f"{path}: not a model written by `tgc train` ({type(error).__name__})") from None
        try:
            if not isinstance(saved, dict):
                raise ValueError(f"it holds a {type(saved).__name__}, not a model's fields")
            missing = sorted({"vocabulary", "room_type", "objects", "rooms"} - saved.keys())
            if missing:
                raise ValueError(f"it has no {', '.join(missing)}")
            if not isinstance(saved["vocabulary"], dict) or not all(
                isinstance(v, (list, tuple)) and all(isinstance(x, (str, int)) and not isinstance(x, bool) for x in v)
                for v in saved["vocabulary"].values()
            ):
                raise ValueError("its vocabulary is not lists of names and arities")
            if not isinstance(saved["room_type"], (str, type(None))):
                raise ValueError("its room_type is not a type name")
            vocabulary = Vocabulary(**{k: tuple(v) for k, v in saved["vocabulary"].items()})
            modules = [
                (key, Scorer(vocabulary.node_features, vocabulary.edge_features)) for key in ("objects", "rooms")
            ]
            if "policy" in saved:
                modules.append(("policy", Policy(vocabulary)))
            for key, module in modules:
                state = saved[key]
                if not isinstance(state, dict) or not all(isinstance(t, torch.Tensor) for t in state.values()):
                    raise ValueError(f"its {key} weights are not tensors")
                bad = next((name for name, t in state.items() if not torch.isfinite(t).all()), None)
                if bad is not None:
                    raise ValueError(f"its {key} weight {bad} is not finite (NaN or infinite)")
                module.load_state_dict(state)
        except (ValueError, TypeError, RuntimeError) as error:  # a file of another vocabulary or layout
            raise TgcError(f"{path}: not a model written by `tgc train`: {error}") from None
        scorers = dict(modules)
        return cls(vocabulary, scorers["objects"], scorers["rooms"], saved["room_type"], scorers.get("policy"))


def scorer_loss(scorer: Scorer, examples: list[Example]):
    """Weighted BCE of the scorer on each example's counted objects."""
    loss_of = nn.BCEWithLogitsLoss(pos_weight=torch.tensor(POSITIVE_WEIGHT), reduction="none")
    prepared = {id(x): (tensors(x.graph), torch.tensor(x.labels), torch.tensor(x.mask)) for x in examples}

    def loss(example: Example):
        inputs, labels, mask = prepared[id(example)]
        return (loss_of(scorer(*inputs), labels) * mask).sum() / mask.sum().clamp(min=1)

    return loss


def policy_loss(policy: Policy, examples: list[Choice]):
    """Cross-entropy of the policy's logits over each state's options, the teacher's the target."""
    prepared = {
        id(x): (tensors(x.graph), option_tensors(x.options, policy.arity), torch.tensor([x.taken])) for x in examples
    }

    def loss(example: Choice):
        graph, options, taken = prepared[id(example)]
        return nn.functional.cross_entropy(policy(graph, *options).unsqueeze(0), taken)

    return loss


def fit(module: nn.Module, loss, train: list, validation: list, epochs: int, seed: int, on_epoch):
    """Adam on `loss(example)` (scorer_loss, policy_loss); the state of the epoch with the lowest
    validation loss is kept. `on_epoch(train loss, validation loss)` after each epoch; returns
    the losses per epoch."""
    torch.manual_seed(seed)
    order = random.Random(seed)
    optimiser = torch.optim.Adam(module.parameters(), lr=1e-3)
    best, best_state, history = float("inf"), None, []
    for _ in range(epochs):
        module.train()
        batch = list(train)
        order.shuffle(batch)
        total = 0.0
        for example in batch:
            optimiser.zero_grad()
            value = loss(example)
            value.backward()
            optimiser.step()
            total += value.item()
        module.eval()
        with torch.no_grad():
            held = [loss(x).item() for x in validation] or [total / max(len(train), 1)]
        validation_loss = sum(held) / len(held)
        history.append((total / max(len(train), 1), validation_loss))
        if validation_loss < best:
            best, best_state = validation_loss, {k: v.clone() for k, v in module.state_dict().items()}
        on_epoch(*history[-1])
    if best_state is not None:
        module.load_state_dict(best_state)
    return history
