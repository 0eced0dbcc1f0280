"""Plan length against wall, side by side in one run: Fast Downward alone (`fast-downward.py
--alias lama-first`) on the authors' SCRUB file of each problem; `tgc plan --scrub --planner
fd-lama-first` (the planner's first plan, as it is); `tgc plan --scrub` (the default: that plan
improved); `tgc plan --scrub --budget B` (the best plan within B seconds). Per suite and arm:
median whole-process wall (and its ratio to Fast Downward's), mean length over the problems
solved, what was not solved, and the slowest answer on the problems proved unsolvable.

Usage: python benchmarks/plan_quality.py [--count N] [--budget B] [--limit S] [SUITE ...]
(SUITE: official medium training folders; by default rearrangement(10), courier(10, 7) and
lifted rearrangement(5).)
"""

from __future__ import annotations

import argparse
import json
import re
import statistics
import sys
import tempfile
from pathlib import Path

from tgc.backends.planners.fast_downward import driver
from tgc.backends.planners.runner import Run, run_limited

SHARED = Path(__file__).resolve().parents[2] / "shared" / "benchmark" / "taskography-pddl"
SUITES = ("taskographyv2medium10", "taskographyv3medium10bagslots7", "taskographyv4medium5")


def timed(command: list, cwd: Path, limit: float) -> tuple[float, Run | None]:
    """Wall and run of `command` under tgc's runner, which kills its whole process group at the
    limit (Fast Downward's driver leaves its search running when only the driver is killed)."""
    run = run_limited([str(c) for c in command], cwd, limit, None)
    return (limit, None) if run.timed_out else (run.wall, run)


def tgc_arm(extra: list[str]):
    def run(domain: Path, problem: Path, work: Path, limit: float) -> tuple[float, str, int | None]:
        wall, done = timed(
            [sys.executable, "-m", "tgc", "plan", domain, problem, "--scrub", "--json", *extra], work, limit
        )
        if done is None or not done.stdout.strip():
            return wall, "timeout" if done is None else "error", None
        report = json.loads(done.stdout)
        return wall, report["status"], report["length"]

    return run


def fd_alone(domain: Path, problem: Path, work: Path, limit: float) -> tuple[float, str, int | None]:
    scrub = domain.parent / f"{domain.stem}scrub"
    command = [sys.executable, driver(), "--plan-file", "plan", "--alias", "lama-first"]
    wall, done = timed([*command, scrub.with_suffix(".pddl"), scrub / problem.name], work, limit)
    plan = work / "plan"
    if done is None or not plan.is_file():
        status = "timeout" if done is None else ("unsolvable" if done.returncode in (11, 12) else "error")
        return wall, status, None
    steps = [line for line in plan.read_text().splitlines() if re.match(r"\s*\(", line)]
    plan.unlink()
    return wall, "solved", len(steps)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("suites", nargs="*", default=SUITES)
    parser.add_argument("--count", type=int, default=10)
    parser.add_argument("--budget", type=float, default=1.5)
    parser.add_argument("--limit", type=float, default=30.0)
    args = parser.parse_args()
    limit = ["--timeout", str(args.limit)]
    arms = {
        "Fast Downward alone, authors' SCRUB": fd_alone,
        "tgc plan --scrub --planner fd-lama-first": tgc_arm(["--planner", "fd-lama-first", *limit]),
        "tgc plan --scrub": tgc_arm(limit),
        f"tgc plan --scrub --budget {args.budget:g}": tgc_arm(["--budget", str(args.budget)]),
    }
    for suite in args.suites:
        folder = SHARED / suite
        domain = SHARED / f"{suite}.pddl"
        problems = sorted(folder.glob("problem*.pddl"), key=lambda p: int(p.stem[7:]))[: args.count]
        rows: dict[str, list] = {arm: [] for arm in arms}
        with tempfile.TemporaryDirectory() as tmp:
            for problem in problems:
                for arm, run in arms.items():
                    rows[arm].append(run(domain, problem, Path(tmp), args.limit))
        print(f"{suite}: {len(problems)} problems")
        base = statistics.median(w for w, _, _ in rows[next(iter(arms))])
        for arm, results in rows.items():
            wall = statistics.median(w for w, _, _ in results)
            lengths = [n for _, s, n in results if s == "solved"]
            others = [s for _, s, _ in results if s != "solved"]
            proofs = [w for w, s, _ in results if s == "unsolvable"]
            mean = f"{statistics.mean(lengths):.1f}" if lengths else "-"
            print(
                f"  {arm:45s} median wall {wall:5.2f} s ({wall / base:.2f}x)   mean length {mean:>6s} "
                f"({len(lengths)})   not solved {len(others)}"
                + (f" ({', '.join(f'{others.count(s)} {s}' for s in sorted(set(others)))})" if others else "")
                + (f"   unsolvable proved in at most {max(proofs):.2f} s" if proofs else "")
            )


if __name__ == "__main__":
    main()
