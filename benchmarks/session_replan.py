"""A resident planner against a process per plan: tgc.Session on a Spark-DSG building (built as
benchmarks/scene_scale.py builds them), a k-item rearrangement goal, then rounds of a
one-object update (an item moved to another receptacle) and a replan.

Prints the first plan's seconds beside `tgc plan --scene … --scrub` as a whole process, then
the medians and 99th percentiles of the update alone, the replan alone and both, and each
replan's check against a fresh bind of the same scene (the same problem, the plan valid on it).

With --sessions N, then N sessions on one `tgc serve`, each moving an item of its own and planning
at once: the server's memory, the plans' seconds, and each plan against a local session given
that session's move alone.

    python benchmarks/session_replan.py [--objects 5000] [--goals 10] [--rounds 30] [--sessions 50]
"""

from __future__ import annotations

import argparse
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

import scene_scale  # noqa: E402 - the benchmarks' building of Spark-DSG scenes


def _quantile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


def main(argv: list[str] | None = None) -> int:
    import tgc
    from tgc.errors import Source
    from tgc.passes.bind import Task, bind
    from tgc.scenes.scenefile import dump_scene, load_scene_file
    from tgc.validate import parse_plan, validate_plan

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--objects", type=int, default=5000)
    parser.add_argument("--goals", type=int, default=10)
    parser.add_argument("--rounds", type=int, default=30)
    parser.add_argument("--timeout", type=float, default=120)
    parser.add_argument("--sessions", type=int, default=0, help="also N sessions on one server at once")
    args = parser.parse_args(argv)
    rng = random.Random(0)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "building.json"
        scene_scale.write_spark(path, args.objects)
        start = time.perf_counter()
        session = tgc.Session("rearrangement", path)
        loaded = time.perf_counter() - start
        goal = scene_scale.goal_of(session.scene, args.goals)
        start = time.perf_counter()
        first = session.plan(goal, timeout=args.timeout)
        first_seconds = time.perf_counter() - start
        start = time.perf_counter()
        command = [sys.executable, "-m", "tgc", "plan", "rearrangement", "--scene", str(path), "--goal", goal]
        subprocess.run([*command, "--scrub", "--timeout", str(args.timeout)], capture_output=True, check=False)
        process_seconds = time.perf_counter() - start
        print(f"{args.objects} objects, {args.goals}-item goal: session read and bound in {loaded:.2f} s;")
        print(f"first plan ({first.status}, {first.length} steps) {first_seconds:.2f} s in the session + its load")
        print(f"  = {loaded + first_seconds:.2f} s; tgc plan --scene --scrub as a process: {process_seconds:.2f} s")
        updates, replans, checked = [], [], 0
        goal_items = {a.split(",")[0].split("(")[1] for a in goal.split(" and ")}
        items = [i for i in session.scene.of_kind("item") if i not in goal_items]
        receptacles = session.scene.of_kind("receptacle")
        for number in range(args.rounds):
            item, target = rng.choice(items), rng.choice(receptacles)
            start = time.perf_counter()
            session.update(move=[{"name": item, "location": session.scene.parent(target), "on": target}])
            updates.append(time.perf_counter() - start)
            start = time.perf_counter()
            report = session.plan(goal, timeout=args.timeout)
            replans.append(time.perf_counter() - start)
            if number % 10 == 0:  # the differential check: a fresh bind of the scene as it is now
                copy = load_scene_file(Source("copy.json", dump_scene(session.scene, "json")))
                fresh = bind(session.domain, copy, Task(dict(session.inputs), session.problem(goal).goal))
                steps = parse_plan(Source("plan", "\n".join(report.plan)))
                assert set(fresh.init) == set(session.problem().init), "the session's facts differ from a fresh bind"
                assert validate_plan(session.domain, fresh, steps), "the session's plan fails on a fresh bind"
                checked += 1
        both = [u + r for u, r in zip(updates, replans)]
        for name, values in (("update", updates), ("replan", replans), ("update + replan", both)):
            median, p99 = statistics.median(values) * 1000, _quantile(values, 0.99) * 1000
            print(f"{name:16s} median {median:8.1f} ms   p99 {p99:8.1f} ms")
        print(f"{checked} of {args.rounds} rounds checked against a fresh bind: same facts, plan valid")
        _over_http(path, goal, items, receptacles, args, rng)
        if args.sessions:
            _concurrent(path, goal, items, receptacles, args)
    return 0


def _over_http(path: Path, goal: str, items, receptacles, args, rng) -> None:
    """The same rounds through `tgc serve` on loopback (skipped without FastAPI)."""
    import socket

    from tgc.client import Client

    try:
        import fastapi  # noqa: F401
    except ImportError:
        print("over HTTP: skipped (pip install 'tgc[serve]')")
        return
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = subprocess.Popen([sys.executable, "-m", "tgc", "serve", "--port", str(port)], stderr=subprocess.DEVNULL)
    try:
        client = Client(f"http://127.0.0.1:{port}", timeout=args.timeout * 2)
        client.wait(30)
        start = time.perf_counter()
        remote = client.session("rearrangement", path)
        made = time.perf_counter() - start
        remote.plan(goal, timeout=args.timeout)
        rounds = []
        scene = tgc_scene(path)
        for _ in range(args.rounds):
            item, target = rng.choice(items), rng.choice(receptacles)
            start = time.perf_counter()
            remote.update(move=[{"name": item, "location": scene.parent(target), "on": target}])
            remote.plan(goal, timeout=args.timeout)
            rounds.append(time.perf_counter() - start)
        median, p99 = statistics.median(rounds) * 1000, _quantile(rounds, 0.99) * 1000
        print(f"over HTTP: session made in {made:.2f} s; update + replan median {median:.1f} ms, p99 {p99:.1f} ms")
    finally:
        server.terminate()
        server.wait(timeout=30)


def _rss_mb(pid: int) -> float:
    """A process's resident memory in MB (Linux /proc)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def _concurrent(path: Path, goal: str, items, receptacles, args) -> None:
    """`--sessions N` sessions on one `tgc serve`, each moving an item of its own and planning at
    once: the server's memory after making them and after the plans, each plan's seconds, and
    each plan against a local session given only that session's move (no cross-talk: the same
    plan)."""
    import socket
    from concurrent.futures import ThreadPoolExecutor

    import tgc
    from tgc.client import Client

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    command = [sys.executable, "-m", "tgc", "serve", "--port", str(port), "--max-sessions", str(args.sessions)]
    server = subprocess.Popen(command, stderr=subprocess.DEVNULL)
    try:
        client = Client(f"http://127.0.0.1:{port}", timeout=args.timeout * args.sessions)
        client.wait(30)
        idle = _rss_mb(server.pid)
        start = time.perf_counter()
        remotes = [client.session("rearrangement", path) for _ in range(args.sessions)]
        made, loaded = time.perf_counter() - start, _rss_mb(server.pid)
        local = tgc.Session("rearrangement", path)
        moves = [
            {"name": items[n % len(items)], "location": local.scene.parent(t), "on": t}
            for n, t in enumerate(receptacles[n % len(receptacles)] for n in range(args.sessions))
        ]

        def one(pair):
            remote, move = pair
            remote.update(move=[move])
            start = time.perf_counter()
            report = remote.plan(goal, timeout=args.timeout)
            return report, time.perf_counter() - start

        start = time.perf_counter()
        with ThreadPoolExecutor(args.sessions) as pool:
            results = list(pool.map(one, zip(remotes, moves)))
        wall, planned = time.perf_counter() - start, _rss_mb(server.pid)
        same = 0
        for move, (report, _) in zip(moves, results):
            name = move["name"]
            before = {"name": name, "location": local.scene.parent(name), "on": local.scene.supporter(name)}
            local.update(move=[move])
            same += local.plan(goal, timeout=args.timeout).plan == report["plan"]
            local.update(move=[before])
        seconds = [s for _, s in results]
        print(
            f"{args.sessions} sessions on one server: made in {made:.1f} s; server memory {idle:.0f} MB idle, "
            f"{loaded:.0f} MB with the sessions, {planned:.0f} MB after their plans at once ({wall:.1f} s wall; "
            f"plan median {statistics.median(seconds):.2f} s, slowest {max(seconds):.2f} s); "
            f"{same} of {args.sessions} plans are a local session's given that session's move alone"
        )
    finally:
        server.terminate()
        server.wait(timeout=60)


def tgc_scene(path: Path):
    import tgc

    return tgc.load_scene(path).scene


if __name__ == "__main__":
    sys.exit(main())
