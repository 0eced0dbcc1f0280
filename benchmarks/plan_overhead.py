"""Whole-process wall of `tgc plan --planner fd-lama-first` against Fast Downward's own driver
(`fast-downward.py --alias lama-first`) on the same official problems, side by side.

Prints the median of each and their ratio. Usage:
  python benchmarks/plan_overhead.py [FOLDER] [--count N] [--repeat R]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from tgc.backends.planners.fast_downward import driver

DEFAULT = (
    Path(__file__).resolve().parents[2] / "shared" / "benchmark" / "taskography-pddl" / "taskographyv2tiny1scrub_test"
)
BUILTIN = {
    "1": "flat-rearrangement",
    "2": "rearrangement",
    "3": "courier",
    "4": "lifted-rearrangement",
    "5": "lifted-courier",
}


def wall(command: list[str], cwd: Path) -> float:
    start = time.perf_counter()
    subprocess.run(command, cwd=cwd, capture_output=True, check=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("folder", nargs="?", type=Path, default=DEFAULT)
    parser.add_argument("--count", type=int, default=10)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    domain_file = args.folder.parent / (args.folder.name.removesuffix("_test") + ".pddl")
    domain = BUILTIN[args.folder.name[len("taskographyv")]]
    tgc = [sys.executable, "-m", "tgc", "plan", domain]
    fd = [sys.executable, str(driver()), "--alias", "lama-first", str(domain_file)]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for path in sorted(args.folder.glob("problem*.pddl"))[: args.count]:
            ours = min(wall([*tgc, str(path)], Path(tmp)) for _ in range(args.repeat))
            theirs = min(wall([*fd, str(path)], Path(tmp)) for _ in range(args.repeat))
            rows.append((path.name, ours, theirs))
            print(f"  {path.name:16s} tgc {ours:6.3f} s   fast-downward.py {theirs:6.3f} s   {ours / theirs:4.2f}x")
    ours_median = statistics.median(r[1] for r in rows)
    theirs_median = statistics.median(r[2] for r in rows)
    print(
        f"{len(rows)} problems of {args.folder.name} (best of {args.repeat}): median tgc {ours_median:.3f} s, "
        f"fast-downward.py {theirs_median:.3f} s, ratio {ours_median / theirs_median:.2f}x"
    )


if __name__ == "__main__":
    main()
