"""Scene source: Gibson-like buildings generated from a seed.

A preset gives, per scene, the range and mean of the counts of the official Taskography
problems (measured with benchmarks/scene_stats.py on ../shared): floors, rooms, receptacles,
items and the share of items that lie in no receptacle. Rooms are laid out floor by floor on a
grid; receptacles go where their class belongs (a refrigerator in a kitchen), items near a
receptacle or alone on the floor. The raw scene then takes the same derivations as a Gibson
file. The same preset and seed give the same scene, on every machine.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

from tgc.errors import TgcError, did_you_mean
from tgc.scenes.derive import RawObject, RawRoom, RawScene, build_scene
from tgc.scenes.knowledge import knowledge
from tgc.scenes.model import SceneGraph


@dataclass(frozen=True)
class Count:
    """A per-scene count drawn from low..high with the given mean (low + (high-low)·u^k)."""

    low: int
    high: int
    mean: float

    def draw(self, rng: random.Random) -> int:
        k = (self.high - self.low) / (self.mean - self.low) - 1
        return round(self.low + (self.high - self.low) * rng.random() ** k)


@dataclass(frozen=True)
class Preset:
    floors: dict[int, float]  # number of floors → weight
    rooms: Count
    receptacles: Count
    items: Count
    unsupported: float  # share of items that lie in no receptacle


# Measured on the official problems (taskographyv2tiny1 + _test: 31 scenes; taskographyv2medium1: 10).
PRESETS = {
    "tiny": Preset(
        {1: 0.2, 2: 0.3, 3: 0.3, 4: 0.2}, Count(11, 36, 21.3), Count(17, 57, 33.0), Count(10, 78, 38.5), 0.50
    ),
    "medium": Preset({1: 0.2, 2: 0.4, 3: 0.4}, Count(8, 30, 19.2), Count(20, 62, 36.1), Count(16, 95, 34.2), 0.38),
}

# room category → how often it occurs, and the receptacle classes that belong in it
ROOM_WEIGHTS = {
    "bedroom": 5,
    "bathroom": 4,
    "corridor": 4,
    "living_room": 3,
    "kitchen": 2,
    "closet": 2,
    "dining_room": 1,
    "home_office": 1,
    "storage_room": 1,
    "lobby": 1,
}
ROOM_RECEPTACLES = {
    "bedroom": ["bed", "chair", "couch"],
    "bathroom": ["toilet", "sink"],
    "corridor": ["bench", "chair"],
    "living_room": ["couch", "chair", "dining_table", "bench"],
    "kitchen": ["refrigerator", "oven", "microwave", "sink", "dining_table", "toaster"],
    "closet": ["chair"],
    "dining_room": ["dining_table", "chair"],
    "home_office": ["chair", "couch"],
    "storage_room": ["chair"],
    "lobby": ["bench", "couch"],
}
ROOM_SIZE = 7.0  # m, side of a room's square
FLOOR_HEIGHT = 3.0


def _weighted(rng: random.Random, weights: dict):
    keys = list(weights)
    return rng.choices(keys, weights=[weights[k] for k in keys])[0]


def generate_raw(preset: str, seed: int) -> RawScene:
    if preset not in PRESETS:
        raise TgcError(f"unknown preset '{preset}'", hint=did_you_mean(preset, PRESETS) or "presets: tiny, medium")
    p = PRESETS[preset]
    rng = random.Random(f"tgc-{preset}-{seed}")
    floors = _weighted(rng, p.floors)
    n_rooms = max(p.rooms.draw(rng), floors)
    rooms: list[RawRoom] = []
    per_floor = [n_rooms // floors + (1 if f < n_rooms % floors else 0) for f in range(floors)]
    room_id = 0
    for f, count in enumerate(per_floor):
        label = chr(ord("a") + f)
        columns = max(1, round(count**0.5))
        categories = ["staircase"] if floors > 1 else []
        categories += [_weighted(rng, ROOM_WEIGHTS) for _ in range(count - len(categories))]
        for index, category in enumerate(categories):
            room_id += 1
            x = (index % columns) * ROOM_SIZE + ROOM_SIZE / 2
            y = (index // columns) * ROOM_SIZE + ROOM_SIZE / 2
            rooms.append(RawRoom(room_id, category, label, (x, y, f * FLOOR_HEIGHT)))

    kb = knowledge()
    objects: list[RawObject] = []
    receptacles_in: dict[int, list[RawObject]] = {r.id: [] for r in rooms}
    hosts = [r for r in rooms if r.category in ROOM_RECEPTACLES]
    for _ in range(p.receptacles.draw(rng)):
        room = rng.choice(hosts)
        cls = rng.choice(ROOM_RECEPTACLES[room.category])
        obj = RawObject(len(objects) + 1, cls, _spot(rng, room, 3.0), room.id)
        objects.append(obj)
        receptacles_in[room.id].append(obj)
    item_classes = sorted(kb.item_size)
    placed = list(objects)  # the receptacles so far
    for _ in range(p.items.draw(rng)):
        cls = rng.choice(item_classes)
        holder = rng.choice(placed) if placed and rng.random() >= p.unsupported else None
        room = next(r for r in rooms if r.id == holder.room) if holder else rng.choice(rooms)
        position = None if holder else _clear_spot(rng, room, receptacles_in[room.id], kb.support_radius)
        if position is None:  # on a receptacle (or the room is too full of them for a clear spot)
            holder = holder or rng.choice(receptacles_in[room.id])
            position = _near(rng, holder.position, 0.6)
        objects.append(RawObject(len(objects) + 1, cls, position, room.id))
    return RawScene(f"generated_{preset}_{seed}", rooms, objects, None, f"generator preset {preset} seed {seed}")


def _spot(rng: random.Random, room: RawRoom, half: float):
    x, y, z = room.centroid
    return (round(x + rng.uniform(-half, half), 2), round(y + rng.uniform(-half, half), 2), round(z + 0.5, 2))


def _near(rng: random.Random, point, radius: float):
    return (
        round(point[0] + rng.uniform(-radius, radius), 2),
        round(point[1] + rng.uniform(-radius, radius), 2),
        round(point[2] + 0.4, 2),
    )


def _clear_spot(rng: random.Random, room: RawRoom, receptacles: list[RawObject], radius: float):
    for _ in range(50):
        spot = _spot(rng, room, ROOM_SIZE / 2 - 0.2)
        if all(math.dist(spot, r.position) > radius + 0.05 for r in receptacles):
            return spot
    return None


def generate(preset: str, seed: int) -> SceneGraph:
    return build_scene(generate_raw(preset, seed))
