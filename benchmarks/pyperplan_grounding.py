"""pyperplan's search on tgc's grounding (`tgc plan --planner pyperplan-gbfs-hff`) against
pyperplan's own command line on the same SCRUBbed problems (tgc's STRIPS output, which is what
tgc handed pyperplan before), side by side: whole-process wall of each, median, and ratio.

Usage: python benchmarks/pyperplan_grounding.py [FOLDER] [--count N] [--limit S] [--mode MODE]
(FOLDER: official full problems, default the medium rearrangement(1) ones, SCRUBbed by tgc in
MODE: instances, tgc's default, or authors, the paper's SCRUB, which keeps far more objects.)
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SHARED = Path(__file__).resolve().parents[2] / "shared" / "benchmark" / "taskography-pddl"
DEFAULT = SHARED / "taskographyv2medium1"


def timed(command: list[str], cwd: Path, limit: float) -> float | None:
    start = time.perf_counter()
    try:
        run = subprocess.run(command, cwd=cwd, capture_output=True, timeout=limit)
    except subprocess.TimeoutExpired:
        return None
    return time.perf_counter() - start if run.returncode == 0 else None


def show(seconds: float | None) -> str:
    return "timeout" if seconds is None else f"{seconds:.2f} s"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("folder", nargs="?", type=Path, default=DEFAULT)
    parser.add_argument("--count", type=int, default=5)
    parser.add_argument("--limit", type=float, default=60.0)
    parser.add_argument("--mode", default="instances")
    args = parser.parse_args()
    domain = args.folder.parent / (args.folder.name.removesuffix("_test") + ".pddl")
    tgc = [sys.executable, "-m", "tgc"]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for problem in sorted(args.folder.glob("problem*.pddl"))[: args.count]:
            out = work / problem.stem
            subprocess.run(
                [*tgc, "compile", domain, "--problem", problem, "--scrub", args.mode, "--strips", "--out", out],
                check=True,
            )
            theirs = timed(
                [sys.executable, "-m", "pyperplan", "-s", "gbf", "-H", "hff", "domain.pddl", "problem.pddl"],
                out,
                args.limit,
            )
            ours = timed(
                [*tgc, "plan", str(domain), str(problem), "--scrub", args.mode, "--planner", "pyperplan-gbfs-hff"],
                work,
                args.limit,
            )
            rows.append((ours, theirs))
            print(f"  {problem.name:16s} pyperplan's CLI {show(theirs):>8s}   on tgc's grounding {show(ours):>8s}")
    # a timeout counts as the limit: the medians are then lower bounds of the CLI's
    theirs = statistics.median(args.limit if t is None else t for _, t in rows)
    ours = statistics.median(args.limit if o is None else o for o, _ in rows)
    timeouts = sum(t is None for _, t in rows), sum(o is None for o, _ in rows)
    print(
        f"{len(rows)} problems of {args.folder.name}, SCRUB {args.mode}, limit {args.limit:.0f} s: "
        f"median pyperplan's CLI {theirs:.2f} s ({timeouts[0]} timeouts), "
        f"on tgc's grounding {ours:.2f} s ({timeouts[1]} timeouts), {theirs / ours:.1f}x"
    )


if __name__ == "__main__":
    main()
