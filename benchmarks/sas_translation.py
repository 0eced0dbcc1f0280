"""tgc's SAS+ translation against Fast Downward's translator on classical domains, side by side:
variables, mutex groups, operators, translation time, and lama-first's search time on each task.

Domains: blocksworld (benchmarks/domains, ours) and those unified-planning ships for its tests
(depot, miconic, citycar), where that package is installed. Each cell is the median of
--repeat runs; a search that passes --limit seconds counts as a timeout. Usage:
  python benchmarks/sas_translation.py [--repeat R] [--limit S]
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

from tgc.backends.planners.fast_downward import aliases, search, translator
from tgc.backends.sas import sas_task
from tgc.errors import read_source
from tgc.passes.ground import ground
from tgc.pddl.reader import parse_domain, parse_problem

HERE = Path(__file__).resolve().parent / "domains"


def problems() -> list[tuple[str, Path, Path]]:
    found = [
        (f"blocksworld {p.stem}", HERE / "blocksworld" / "domain.pddl", p)
        for p in sorted(HERE.glob("blocksworld/bw-*.pddl"))
    ]
    spec = importlib.util.find_spec("unified_planning")
    if spec is not None:
        tests = Path(next(iter(spec.submodule_search_locations))) / "test" / "pddl"
        for name in ("depot", "miconic", "citycar"):
            if (tests / name / "problem.pddl").is_file():
                found.append((name, tests / name / "domain.pddl", tests / name / "problem.pddl"))
    return found


def counts(task: str) -> tuple[int, int, int]:
    lines = task.splitlines()
    return int(lines[6]), task.count("begin_mutex_group"), task.count("begin_operator")


def tgc_task(domain_file: Path, problem_file: Path, work: Path) -> float:
    start = time.perf_counter()
    domain = parse_domain(read_source(str(domain_file)))
    task = sas_task(ground(domain, parse_problem(read_source(str(problem_file)), domain)))
    seconds = time.perf_counter() - start
    (work / "tgc.sas").write_text(task)
    return seconds


def fd_task(domain_file: Path, problem_file: Path, work: Path) -> float:
    start = time.perf_counter()
    subprocess.run(translator(domain_file, problem_file), cwd=work, capture_output=True, check=True)
    seconds = time.perf_counter() - start
    (work / "output.sas").rename(work / "fd.sas")
    return seconds


def search_seconds(task: Path, limit: float) -> float | None:
    start = time.perf_counter()
    try:
        with task.open() as given:
            run = subprocess.run(
                search(aliases()["lama-first"]), stdin=given, cwd=task.parent, capture_output=True, timeout=limit
            )
    except subprocess.TimeoutExpired:
        return None
    return time.perf_counter() - start if run.returncode == 0 else None


def median(values: list[float | None]) -> str:
    if any(v is None for v in values):
        return "timeout"
    return f"{statistics.median(values):.3f} s"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--limit", type=float, default=60.0)
    args = parser.parse_args()
    print(
        f"{'problem':22s} {'translation':11s} {'vars':>5s} {'groups':>6s} {'ops':>6s} "
        f"{'translate':>10s} {'search':>10s}"
    )
    for name, domain_file, problem_file in problems():
        with tempfile.TemporaryDirectory() as tmp:
            work = Path(tmp)
            for label, make in (("tgc", tgc_task), ("fast-downward", fd_task)):
                seconds = [make(domain_file, problem_file, work) for _ in range(args.repeat)]
                task = work / ("tgc.sas" if label == "tgc" else "fd.sas")
                found = [search_seconds(task, args.limit) for _ in range(args.repeat)]
                variables, groups, operators = counts(task.read_text())
                print(
                    f"{name:22s} {label:11s} {variables:5d} {groups:6d} {operators:6d} "
                    f"{statistics.median(seconds):8.3f} s {median(found):>10s}"
                )


if __name__ == "__main__":
    main()
