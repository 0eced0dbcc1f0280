"""fd-lama-first on the full problem, on tgc's SCRUB of it (scrub time included) and on the
authors' scrubbed problem, side by side on the same official tiny test problems.

Each run is a whole `tgc plan ... --json` process (wall clock measured here, a timeout counts
as its limit and as a failure). Prints per problem and per suite the medians, the success
rates, the mean plan lengths and the ratios. Usage:
  python benchmarks/scrub_speed.py [--suites taskographyv2tiny10,...] [--count N] [--timeout S] [--repeat R]

With --repeat R each arm runs R times per problem and its fastest run counts (this machine's
single runs vary by a third).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

OFFICIAL = Path(__file__).resolve().parents[2] / "shared" / "benchmark" / "taskography-pddl"
BUILTIN = {"2": "rearrangement", "3": "courier", "4": "lifted-rearrangement", "5": "lifted-courier"}
DEFAULT_SUITES = "taskographyv2tiny10,taskographyv3tiny10bagslots3,taskographyv3tiny10bagslots10,taskographyv4tiny5"


def run(arguments: list[str], timeout: float, cwd: Path) -> tuple[float, bool, int | None]:
    """Whole-process wall, solved, plan length."""
    command = [sys.executable, "-m", "tgc", "plan", *arguments, "--timeout", str(timeout), "--json"]
    start = time.perf_counter()
    try:
        done = subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=timeout + 30)
    except subprocess.TimeoutExpired:
        return timeout, False, None
    wall = time.perf_counter() - start
    report = json.loads(done.stdout) if done.stdout.startswith("{") else {}
    solved = report.get("status") == "solved"
    return (wall if solved else max(wall, timeout)), solved, report.get("length")


def summary(label: str, rows: list[tuple[float, bool, int | None]]) -> str:
    solved = [r for r in rows if r[1]]
    length = statistics.mean(r[2] for r in solved) if solved else float("nan")
    return (
        f"{label:9s} median {statistics.median(r[0] for r in rows):7.2f} s  "
        f"success {len(solved) / len(rows):5.0%}  mean length {length:6.1f}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--suites", default=DEFAULT_SUITES)
    parser.add_argument("--count", type=int, default=10, help="problems per suite (the first N test problems)")
    parser.add_argument("--timeout", type=float, default=60.0)
    parser.add_argument("--repeat", type=int, default=1, help="runs per arm and problem; the fastest counts")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        for suite in args.suites.split(","):
            domain = BUILTIN[suite[len("taskographyv")]]
            full_folder, authors_folder = OFFICIAL / f"{suite}_test", OFFICIAL / f"{suite}scrub_test"
            problems = sorted(full_folder.glob("problem*.pddl"), key=lambda p: int(p.stem[7:]))[: args.count]
            results: dict[str, list] = {"full": [], "tgc": [], "authors": []}
            print(f"{suite}: {len(problems)} test problems, {domain}, timeout {args.timeout:.0f} s")
            for path in problems:
                arms = ([domain, str(path)], [domain, str(path), "--scrub"], [domain, str(authors_folder / path.name)])
                full, ours, theirs = (
                    min((run(arm, args.timeout, Path(tmp)) for _ in range(args.repeat)), key=lambda r: (not r[1], r[0]))
                    for arm in arms
                )
                for key, row in zip(results, (full, ours, theirs)):
                    results[key].append(row)
                cells = "  ".join(
                    f"{k} {r[0]:6.2f} s{'' if r[1] else ' (failed)'}" for k, r in zip(results, (full, ours, theirs))
                )
                print(f"  {path.name:16s} {cells}", flush=True)
            for key, rows in results.items():
                print("  " + summary(key, rows))
            medians = {k: statistics.median(r[0] for r in rows) for k, rows in results.items()}
            print(
                f"  ratios: full / tgc {medians['full'] / medians['tgc']:.1f}x, "
                f"authors / tgc {medians['authors'] / medians['tgc']:.2f}x\n",
                flush=True,
            )


if __name__ == "__main__":
    main()
