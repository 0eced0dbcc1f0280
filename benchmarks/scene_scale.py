"""How tgc's stages grow with the scene graph: Spark-DSG graphs built with spark_dsg's own API and
tgc scene files, of 1k…100k objects, bound to the rearrangement domain.

Per scene size, one child process times each stage in turn — read, bind (the goal's problem),
scrub (`--mode`, default routes), plan (grounding and search of the SCRUBbed problem), validate (the plan on the full
problem) — and reports its peak memory; then whole processes as a user runs them (`tgc scene
info`, `tgc plan --scene … --scrub` with a 1-item and a k-item goal, and `tgc plan DOMAIN
PROBLEM --scrub` on the problem `tgc compile --scene` wrote, the PDDL columns), CPU seconds
(user + sys) and wall. Last, the log-log slope of each stage over the sizes (1.0 is linear).

    python benchmarks/scene_scale.py [--sizes 1000,5000,20000] [--source spark|tgc] [--goals 1,10]
                                     [--timeout 300] [--mode routes]

A Spark-DSG graph here is one building of rooms on a grid, a door between grid neighbours (the
room graph has cycles, as real buildings' have), 2 places a room, half the objects receptacles
and half items, labels through the objects' and rooms' labelspaces as current Hydra writes
them. Needs spark_dsg (`pip install spark-dsg`) for `--source spark`.
"""

from __future__ import annotations

import argparse
import json
import math
import random
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOM_LABELS = ["kitchen", "bedroom", "bathroom", "living_room", "corridor", "dining_room"]
RECEPTACLE_LABELS = ["refrigerator", "couch", "bed", "sink", "bench", "chair", "dining_table"]
ITEM_LABELS = ["apple", "book", "cup", "bowl", "bottle", "banana"]
OBJECTS_PER_ROOM = 20
ROOM_SIDE = 6.0  # metres between room centroids on the grid


def _layout(objects: int, seed: int) -> tuple[int, list[tuple[int, str, tuple[float, float, float], bool]]]:
    """(rooms, objects as (room, label, position, is_receptacle)): the same building for both
    sources; a room's receptacles first, each item near one of them."""
    rng = random.Random(seed)
    rooms = max(2, objects // OBJECTS_PER_ROOM)
    side = math.ceil(math.sqrt(rooms))
    placed = []
    for k in range(objects):
        room = k % rooms
        cx, cy = ROOM_SIDE * (room % side), ROOM_SIDE * (room // side)
        receptacle = k < rooms or k % 2 == 1  # every room has a receptacle
        label = rng.choice(RECEPTACLE_LABELS if receptacle else ITEM_LABELS)
        position = (cx + rng.uniform(-2, 2), cy + rng.uniform(-2, 2), 0.5 if receptacle else 0.9)
        placed.append((room, label, position, receptacle))
    return rooms, placed


def _grid_doors(rooms: int) -> list[tuple[int, int]]:
    side = math.ceil(math.sqrt(rooms))
    doors = []
    for r in range(rooms):
        if r % side + 1 < side and r + 1 < rooms:
            doors.append((r, r + 1))
        if r + side < rooms:
            doors.append((r, r + side))
    return doors


def write_spark(path: Path, objects: int, seed: int = 0) -> None:
    import numpy as np
    import spark_dsg as dsg

    rooms, placed = _layout(objects, seed)
    side = math.ceil(math.sqrt(rooms))
    graph = dsg.DynamicSceneGraph()
    symbol = dsg.NodeSymbol
    labels = {name: i for i, name in enumerate(RECEPTACLE_LABELS + ITEM_LABELS)}
    graph.set_labelspace(dsg.Labelspace({i: n for n, i in labels.items()}), 2, 0)
    graph.set_labelspace(dsg.Labelspace(dict(enumerate(ROOM_LABELS))), 4, 0)

    def add(layer, key, index, position, attributes, label=None):
        attrs = attributes()
        attrs.position = np.array(position, dtype=float)
        if label is not None:
            attrs.semantic_label = label
        graph.add_node(layer, symbol(key, index), attrs)

    add(dsg.DsgLayers.BUILDINGS, "B", 0, [0, 0, 0], dsg.SemanticNodeAttributes)
    for r in range(rooms):
        centre = (ROOM_SIDE * (r % side), ROOM_SIDE * (r // side), 0.0)
        add(dsg.DsgLayers.ROOMS, "R", r, centre, dsg.RoomNodeAttributes, r % len(ROOM_LABELS))
        graph.insert_edge(symbol("B", 0), symbol("R", r))
        for p in range(2):
            add(dsg.DsgLayers.PLACES, "p", 2 * r + p, (centre[0] + p, centre[1], 0.0), dsg.PlaceNodeAttributes)
            graph.insert_edge(symbol("R", r), symbol("p", 2 * r + p))
    for a, b in _grid_doors(rooms):
        graph.insert_edge(symbol("R", a), symbol("R", b))
    for k, (room, label, position, _) in enumerate(placed):
        add(dsg.DsgLayers.OBJECTS, "O", k, position, dsg.ObjectNodeAttributes, labels[label])
        graph.insert_edge(symbol("p", 2 * room + k % 2), symbol("O", k))
    graph.save(str(path), include_mesh=False)


def write_tgc(path: Path, objects: int, seed: int = 0) -> None:
    rooms, placed = _layout(objects, seed)
    side = math.ceil(math.sqrt(rooms))
    scene = {
        "tgc_scene": 1,
        "name": "grid",
        "rooms": [
            {"id": r, "category": ROOM_LABELS[r % len(ROOM_LABELS)], "floor": "a",
             "centroid": [ROOM_SIDE * (r % side), ROOM_SIDE * (r // side), 0.0]}
            for r in range(rooms)
        ],
        "connections": [list(d) for d in _grid_doors(rooms)],
        "objects": [
            {"id": 100000 + k, "class": label, "position": list(position), "room": room}
            for k, (room, label, position, _) in enumerate(placed)
        ],
    }  # fmt: skip
    path.write_text(json.dumps(scene))


def goal_of(scene, count: int, seed: int = 0) -> str:
    """`count` items, each into a receptacle in a far room (the opposite corner of the grid)."""
    rng = random.Random(seed)
    items = scene.of_kind("item")
    receptacles = scene.of_kind("receptacle")
    chosen = rng.sample(items, min(count, len(items)))
    targets = [receptacles[-1 - i % max(1, len(receptacles) // 4)] for i in range(len(chosen))]
    return " and ".join(f"inreceptacle({i}, {r})" for i, r in zip(chosen, targets))


def stages(path: str, goal_sizes: list[int], timeout: float, mode: str = "routes") -> dict:
    """Each stage's seconds with the largest goal, the process' peak memory, and the goal of
    each size for the whole-process runs (runs in a child process)."""
    import tgc
    from tgc.planning import plan

    times = {}

    def timed(name, work):
        start = time.perf_counter()
        out = work()
        times[name] = time.perf_counter() - start
        return out

    domain = tgc.load_domain("rearrangement")
    scene = timed("read", lambda: tgc.load_scene(path))
    goals = {size: goal_of(scene.scene, size) for size in goal_sizes}
    goal = goals[max(goal_sizes)]
    problem = timed("bind", lambda: tgc.bind_scene(domain, scene, goal))
    scrubbed = timed("scrub", lambda: tgc.scrub(domain, problem, mode))
    report = timed("plan", lambda: plan(domain, scrubbed, None, timeout, improve=False))
    if report.plan:
        timed("validate", lambda: tgc.validate_plan(domain, problem, report.plan))
    return {
        **times,
        "status": report.status,
        "length": report.length,
        "objects": len(problem.objects),
        "kept": len(scrubbed.objects),
        "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        "goals": goals,
    }


def _child(path: Path, goals: list[int], timeout: float, mode: str) -> dict:
    code = f"import json, sys; sys.path.insert(0, {str(Path(__file__).parent)!r}); import scene_scale; " \
           f"print(json.dumps(scene_scale.stages({str(path)!r}, {goals}, {timeout}, {mode!r})))"  # fmt: skip
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=timeout * 3)
    if done.returncode != 0:
        return {"status": f"exit {done.returncode}: {done.stderr.strip().splitlines()[-1:]}"}
    return json.loads(done.stdout.strip().splitlines()[-1])


def _cpu_of(command: list[str], timeout: float) -> tuple[float, float, str]:
    """CPU seconds (user + sys of the child), wall seconds, and the last output line."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
        tail = (done.stdout.strip().splitlines() or [f"exit {done.returncode}"])[-1]
    except subprocess.TimeoutExpired:
        tail = "timeout"
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime, wall, tail


def _slope(sizes: list[int], values: list[float | None]) -> str:
    pairs = [(math.log(s), math.log(v)) for s, v in zip(sizes, values) if v and v > 0]
    if len(pairs) < 2:
        return "—"
    return f"{statistics.linear_regression(*zip(*pairs)).slope:.2f}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", default="1000,5000,20000")
    parser.add_argument("--source", choices=("spark", "tgc"), default="spark")
    parser.add_argument("--goals", default="1,10", help="goal sizes of the whole-process plan runs")
    parser.add_argument("--timeout", type=float, default=300)
    parser.add_argument("--mode", default="routes", help="the SCRUB mode of the staged run (plan --scrub: instances)")
    args = parser.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",")]
    goal_sizes = [int(g) for g in args.goals.split(",")]
    names = ("read", "bind", "scrub", "plan", "validate")
    rows = []
    _print_header(names, goal_sizes)
    with tempfile.TemporaryDirectory() as tmp:
        for size in sizes:
            path = Path(tmp) / f"scene{size}.json"
            (write_spark if args.source == "spark" else write_tgc)(path, size)
            staged = _child(path, goal_sizes, args.timeout, args.mode)
            tgc = [sys.executable, "-m", "tgc"]
            info = _cpu_of([*tgc, "scene", "info", str(path)], args.timeout)
            plans = [
                _cpu_of(
                    [*tgc, "plan", "rearrangement", "--scene", str(path), "--goal", staged["goals"][str(g)],
                     "--scrub", "--timeout", str(args.timeout)],
                    args.timeout * 1.5,
                )
                if "goals" in staged
                else (0.0, 0.0, "no goal: the staged run failed")
                for g in goal_sizes
            ]  # fmt: skip
            plans += [_compiled_plan(tgc, path, staged["goals"][str(g)], Path(tmp) / f"c{size}-{g}", args.timeout)
                      if "goals" in staged else (0.0, 0.0, "no goal") for g in goal_sizes]  # fmt: skip
            rows.append((size, staged, info, plans))
            _print_row(size, staged, info, plans, names)
    print()
    print("log-log slope (1.0: linear) " + " ".join(f"{n}={_slope(sizes, [r[1].get(n) for r in rows])}" for n in names))
    print(
        "whole process: info="
        + _slope(sizes, [r[2][0] for r in rows])
        + " "
        + " ".join(f"plan({g})={_slope(sizes, [r[3][i][0] for r in rows])}" for i, g in enumerate(goal_sizes))
    )
    return 0


def _compiled_plan(tgc: list[str], scene: Path, goal: str, out: Path, timeout: float):
    """`tgc plan DOMAIN PROBLEM --scrub` on the problem `tgc compile --scene` writes (the
    issue's `plan --scrub` column: a user who compiled once), CPU and wall of the plan alone."""
    subprocess.run([*tgc, "compile", "rearrangement", "--scene", str(scene), "--goal", goal, "--out", str(out)],
                   capture_output=True, check=False, timeout=timeout)  # fmt: skip
    command = [*tgc, "plan", str(out / "domain.pddl"), str(out / "problem.pddl"), "--scrub", "--timeout", str(timeout)]
    return _cpu_of(command, timeout * 1.5)


def _print_header(names, goal_sizes) -> None:
    print(
        f"{'objects':>8} {'pddl':>7} {'kept':>6} "
        + " ".join(f"{n:>8}" for n in names)
        + f" {'peak MB':>8} | {'info cpu':>8} "
        + " ".join(f"{'plan(' + str(g) + ') cpu/wall':>20}" for g in goal_sizes)
        + " "
        + " ".join(f"{'PDDL(' + str(g) + ') cpu/wall':>20}" for g in goal_sizes)
        + "  status"
    )


def _print_row(size, staged, info, plans, names) -> None:
    cells = " ".join(f"{staged[n]:8.2f}" if n in staged else f"{'—':>8}" for n in names)
    runs = " ".join(f"{cpu:9.2f} / {wall:8.2f}" for cpu, wall, _ in plans)
    status = staged.get("status"), staged.get("length"), [tail[-60:] for _, _, tail in plans]
    print(
        f"{size:8d} {staged.get('objects', 0):7d} {staged.get('kept', 0):6d} {cells} {staged.get('peak_mb', 0):8.0f} |"
        f" {info[0]:8.2f} {runs}  {status}",
        flush=True,
    )


if __name__ == "__main__":
    sys.exit(main())
