"""tgc's SAT planner against fd-opt-lmcut and symk on the official scrubbed tiny
rearrangement(1) and (2) test problems: success rate, median planner time, mean plan length,
side by side in one run (each planner under the same limit; a failure counts as the limit).

Usage: python benchmarks/sat_planners.py [--count N] [--timeout S] [--planners sat,fd-opt-lmcut,symk]
"""

from __future__ import annotations

import argparse
import statistics
from pathlib import Path

from tgc.loading import load_domain, load_problem
from tgc.planning import plan

OFFICIAL = Path(__file__).resolve().parents[2] / "shared" / "benchmark" / "taskography-pddl"
SUITES = ("taskographyv2tiny1scrub_test", "taskographyv2tiny2scrub_test")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--count", type=int, default=55, help="problems per suite (default: all 55)")
    parser.add_argument("--timeout", type=float, default=60.0)
    parser.add_argument("--planners", default="sat,sat-exists-step,fd-opt-lmcut,symk")
    args = parser.parse_args()
    planners = args.planners.split(",")
    domain = load_domain("rearrangement")
    for suite in SUITES:
        paths = sorted((OFFICIAL / suite).glob("problem*.pddl"), key=lambda p: int(p.stem[7:]))[: args.count]
        rows: dict[str, list] = {name: [] for name in planners}
        for path in paths:
            problem = load_problem(path, domain)
            for name in planners:
                report = plan(domain, problem, name, timeout=args.timeout)
                solved = report.status == "solved"
                rows[name].append((solved, report.planner_seconds if solved else args.timeout, report.length))
        print(f"{suite}: {len(paths)} problems, timeout {args.timeout:.0f} s")
        for name, results in rows.items():
            solved = [r for r in results if r[0]]
            length = statistics.mean(r[2] for r in solved) if solved else float("nan")
            print(
                f"  {name:16s} success {len(solved) / len(results):5.0%}  median time "
                f"{statistics.median(r[1] for r in results):6.2f} s  mean length {length:6.2f}"
            )
        both = [i for i in range(len(paths)) if all(rows[n][i][0] for n in planners)]
        equal = all(len({rows[n][i][2] for n in planners if n != "sat-exists-step"}) == 1 for i in both)
        print(f"  solved by all: {len(both)}; optimal planners agree on every length: {equal}", flush=True)


if __name__ == "__main__":
    main()
