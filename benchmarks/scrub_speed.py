"""fd-lama-first on the full problem, on tgc's SCRUB of it (scrub time included) and on the
authors' scrubbed problem, side by side on the same official tiny test problems.

Each run is a whole `tgc plan ... --json` process (wall clock measured here, a timeout counts
as its limit and as a failure). Prints per problem and per suite the medians, the success
rates, the mean plan lengths and the ratios. Usage:
  python benchmarks/scrub_speed.py [--suites taskographyv2tiny10,...] [--count N] [--timeout S] [--repeat R] [--driver]

With --repeat R each arm runs R times per problem and its fastest run counts (this machine's
single runs vary by a third). With --driver a fourth arm runs Fast Downward as it comes
(`fast-downward.py --alias lama-first`, its own translator) on the official domain and full
problem: planning without tgc at all.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

from tgc.backends.planners.fast_downward import driver
from tgc.backends.planners.runner import run_limited

OFFICIAL = Path(__file__).resolve().parents[2] / "shared" / "benchmark" / "taskography-pddl"
BUILTIN = {"2": "rearrangement", "3": "courier", "4": "lifted-rearrangement", "5": "lifted-courier"}
DEFAULT_SUITES = "taskographyv2tiny10,taskographyv3tiny10bagslots3,taskographyv3tiny10bagslots10,taskographyv4tiny5"


def run(arguments: list[str], timeout: float, cwd: Path) -> tuple[float, bool, int | None]:
    """Whole-process wall, solved, plan length: `tgc plan ARGUMENTS`, or with arguments
    (domain file, problem file) and no tgc domain name, Fast Downward's own driver."""
    by_driver = arguments[0].endswith(".pddl")
    if by_driver:
        command = [sys.executable, str(driver()), "--alias", "lama-first", *arguments]
    else:
        command = [sys.executable, "-m", "tgc", "plan", *arguments, "--timeout", str(timeout), "--json"]
    plan_file = cwd / "sas_plan"
    plan_file.unlink(missing_ok=True)
    done = run_limited(command, cwd, timeout, None)  # a supervisor: the driver's search dies with it
    if done.timed_out:
        return timeout, False, None
    wall = done.wall
    if by_driver:
        steps = (
            [line for line in plan_file.read_text().splitlines() if not line.startswith(";")]
            if plan_file.exists()
            else None
        )
        return (wall if steps is not None else max(wall, timeout)), steps is not None, steps and len(steps)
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
    parser.add_argument("--driver", action="store_true", help="also Fast Downward's own driver on the full problem")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        for suite in args.suites.split(","):
            domain = BUILTIN[suite[len("taskographyv")]]
            full_folder, authors_folder = OFFICIAL / f"{suite}_test", OFFICIAL / f"{suite}scrub_test"
            problems = sorted(full_folder.glob("problem*.pddl"), key=lambda p: int(p.stem[7:]))[: args.count]
            print(f"{suite}: {len(problems)} test problems, {domain}, timeout {args.timeout:.0f} s")
            results: dict[str, list] = defaultdict(list)
            for path in problems:
                arms = {
                    "full": [domain, str(path)],
                    "tgc": [domain, str(path), "--scrub"],
                    "authors": [domain, str(authors_folder / path.name)],
                }
                if args.driver:
                    arms["fd-driver"] = [str(OFFICIAL / f"{suite}.pddl"), str(path)]
                cells = []
                for key, arm in arms.items():
                    runs = (run(arm, args.timeout, Path(tmp)) for _ in range(args.repeat))
                    results[key].append(row := min(runs, key=lambda r: (not r[1], r[0])))
                    cells.append(f"{key} {row[0]:6.2f} s{'' if row[1] else ' (failed)'}")
                print(f"  {path.name:16s} {'  '.join(cells)}", flush=True)
            for key, rows in results.items():
                print("  " + summary(key, rows))
            medians = {k: statistics.median(r[0] for r in rows) for k, rows in results.items()}
            ratios = [f"{key} / tgc {medians[key] / medians['tgc']:.1f}x" for key in medians if key != "tgc"]
            print(f"  ratios: {', '.join(ratios)}\n", flush=True)


if __name__ == "__main__":
    main()
