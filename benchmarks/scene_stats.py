"""Per-scene statistics of the official Taskography problems beside tgc's generator presets.

Counts floors, rooms, places, locations, receptacles, items and connections per distinct scene
(official) or per seed (generated), and prints mean / min / max side by side.
Usage: python benchmarks/scene_stats.py [--seeds N]
"""

from __future__ import annotations

import argparse
import statistics
from pathlib import Path

from tgc.errors import read_source
from tgc.scenes.generator import generate
from tgc.scenes.pddl_problem import scene_from_problem

OFFICIAL = Path(__file__).resolve().parents[2] / "shared" / "benchmark" / "taskography-pddl"
SPLITS = {"tiny": ["taskographyv2tiny1", "taskographyv2tiny1_test"], "medium": ["taskographyv2medium1"]}
COLUMNS = ("floor", "room", "place", "location", "receptacle", "item", "connections")


def row(scene) -> dict[str, int]:
    counts = scene.counts()
    counts["connections"] = len(list(scene.edges("connects"))) // 2
    return counts


def summary(rows: list[dict[str, int]]) -> list[str]:
    return [
        f"{statistics.mean(r[c] for r in rows):6.1f} [{min(r[c] for r in rows)}-{max(r[c] for r in rows)}]"
        for c in COLUMNS
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seeds", type=int, default=50)
    args = parser.parse_args()
    print("| source | scenes | " + " | ".join(COLUMNS) + " |")
    print("|---|---|" + "---|" * len(COLUMNS))
    for split, folders in SPLITS.items():
        scenes = {}
        for folder in folders:
            for path in sorted((OFFICIAL / folder).glob("problem*.pddl")):
                scene = scene_from_problem(read_source(path)).scene
                scenes.setdefault(scene.name, scene)
        if scenes:
            print(
                f"| official {split} | {len(scenes)} | " + " | ".join(summary([row(s) for s in scenes.values()])) + " |"
            )
        generated = [row(generate(split, seed)) for seed in range(args.seeds)]
        print(f"| generated {split} | {args.seeds} | " + " | ".join(summary(generated)) + " |")


if __name__ == "__main__":
    main()
