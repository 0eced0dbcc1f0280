"""How fast tgc reads, compiles and hands over official problems, beside unified-planning's reader.

Prints medians over the chosen problems and the ratio UP-reader / tgc, measured side by side
in one run. Usage: python benchmarks/compile_speed.py [BENCHMARK_FOLDER] [--count N]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from tgc.backends.pddl import render_domain, render_problem
from tgc.backends.up import to_up
from tgc.loading import load_domain, load_problem

DEFAULT = Path(__file__).resolve().parents[2] / "shared" / "benchmark" / "taskography-pddl" / "taskographyv2medium1"


def timed(function, *args):
    start = time.perf_counter()
    result = function(*args)
    return result, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("folder", nargs="?", type=Path, default=DEFAULT)
    parser.add_argument("--count", type=int, default=10)
    args = parser.parse_args()
    from unified_planning.io import PDDLReader

    domain_file = args.folder.parent / (args.folder.name.removesuffix("_test") + ".pddl")
    domain = load_domain("rearrangement" if "v2" in args.folder.name else str(domain_file))
    rows: dict[str, list[float]] = {
        k: [] for k in ("tgc read+check", "tgc render PDDL", "tgc build UP", "UP PDDLReader")
    }
    facts = []
    for path in sorted(args.folder.glob("problem*.pddl"))[: args.count]:
        problem, t = timed(load_problem, path, domain)
        rows["tgc read+check"].append(t)
        facts.append(len(problem.init))
        rows["tgc render PDDL"].append(timed(render_problem, problem)[1])
        rows["tgc build UP"].append(timed(to_up, domain, problem)[1])
        rows["UP PDDLReader"].append(timed(PDDLReader().parse_problem, str(domain_file), str(path))[1])
    print(f"{len(facts)} problems from {args.folder.name}, median {statistics.median(facts):.0f} initial facts")
    for name, values in rows.items():
        print(f"  {name:18s} median {statistics.median(values) * 1000:8.1f} ms")
    ratio = statistics.median(rows["UP PDDLReader"]) / statistics.median(rows["tgc read+check"])
    print(f"  UP PDDLReader / tgc read+check: {ratio:.1f}x")
    print(f"  domain render: {timed(render_domain, domain)[1] * 1000:.1f} ms")


if __name__ == "__main__":
    main()
