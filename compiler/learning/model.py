"""The object scorer: a graph network in PyTorch (PLOI's: MLP node and edge models, three
message-passing steps, one logit per object), trained with binary cross-entropy (positive
weight 10) and Adam on the objects a teacher planner's plans use.

One model file holds two scorers of the same shape: `objects` (every object) and `rooms` (the
room-level scorer of the hierarchical planners, trained on room nodes only). torch is an
optional dependency (`pip install 'tgc[learn]'`); importing this module without it raises a
TgcError that says so.
"""

from __future__ import annotations

import random
from dataclasses import asdict, dataclass

from tgc.errors import TgcError
from tgc.learning.graphs import Graph, Vocabulary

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

    def forward(self, nodes, senders, receivers, edges):
        h, e = self.encode_node(nodes), self.encode_edge(edges)
        for _ in range(STEPS):
            e = self.edge_model(torch.cat([e, h[senders], h[receivers]], dim=1))
            incoming = torch.zeros_like(h).index_add_(0, receivers, e)
            h = self.node_model(torch.cat([h, incoming], dim=1))
        return self.decode(h).squeeze(1)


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

    def scores(self, graph: Graph, which: str = "objects") -> dict[str, float]:
        scorer = self.objects if which == "objects" else self.rooms
        scorer.eval()
        with torch.no_grad():
            logits = scorer(*tensors(graph))
        return dict(zip(graph.objects, torch.sigmoid(logits).tolist()))

    def save(self, path) -> None:
        torch.save(
            {
                "vocabulary": asdict(self.vocabulary),
                "room_type": self.room_type,
                "objects": self.objects.state_dict(),
                "rooms": self.rooms.state_dict(),
            },
            path,
        )

    @classmethod
    def load(cls, path) -> Model:
        try:
            saved = torch.load(path, weights_only=True)
            vocabulary = Vocabulary(**{k: tuple(v) for k, v in saved["vocabulary"].items()})
            scorers = []
            for key in ("objects", "rooms"):
                scorer = Scorer(vocabulary.node_features, vocabulary.edge_features)
                scorer.load_state_dict(saved[key])
                scorers.append(scorer)
        except FileNotFoundError:
            raise TgcError(f"no model file {path}", hint="train one with `tgc train`") from None
        except Exception as error:  # a file of another kind, or of another vocabulary
            raise TgcError(f"{path}: not a model written by `tgc train` ({error})") from None
        return cls(vocabulary, *scorers, saved["room_type"])


def fit(scorer: Scorer, train: list[Example], validation: list[Example], epochs: int, seed: int, on_epoch):
    """Adam on weighted BCE; the state of the epoch with the lowest validation loss is kept.
    `on_epoch(train loss, validation loss)` after each epoch; returns the losses per epoch."""
    torch.manual_seed(seed)
    order = random.Random(seed)
    optimiser = torch.optim.Adam(scorer.parameters(), lr=1e-3)
    loss_of = nn.BCEWithLogitsLoss(pos_weight=torch.tensor(POSITIVE_WEIGHT), reduction="none")
    prepared = {id(x): (tensors(x.graph), torch.tensor(x.labels), torch.tensor(x.mask)) for x in train + validation}

    def loss(example: Example):
        inputs, labels, mask = prepared[id(example)]
        return (loss_of(scorer(*inputs), labels) * mask).sum() / mask.sum().clamp(min=1)

    best, best_state, history = float("inf"), None, []
    for _ in range(epochs):
        scorer.train()
        batch = list(train)
        order.shuffle(batch)
        total = 0.0
        for example in batch:
            optimiser.zero_grad()
            value = loss(example)
            value.backward()
            optimiser.step()
            total += value.item()
        scorer.eval()
        with torch.no_grad():
            held = [loss(x).item() for x in validation] or [total / max(len(train), 1)]
        validation_loss = sum(held) / len(held)
        history.append((total / max(len(train), 1), validation_loss))
        if validation_loss < best:
            best, best_state = validation_loss, {k: v.clone() for k, v in scorer.state_dict().items()}
        on_epoch(*history[-1])
    if best_state is not None:
        scorer.load_state_dict(best_state)
    return history
