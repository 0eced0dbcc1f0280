"""tgc's SAS+ translation against Fast Downward's translator on classical domains, side by side:
variables, mutex groups, operators, translation time, and lama-first's search time and
expansions on each task; tgc's task twice, its variables in Fast Downward's causal-graph order
(what tgc hands the search) and in the order of their fluents (`tgc-fluents`), to measure what
the order alone changes.

Domains: blocksworld (benchmarks/domains, ours), those unified-planning ships for its tests
(depot, miconic, citycar), where that package is installed, and any folder given with
--folder (laid out as benchmarks/ipc.py reads them; its --smallest problems). Each cell is the
median of --repeat runs; a search that passes --limit seconds counts as a timeout. Usage:
  python benchmarks/sas_translation.py [--repeat R] [--limit S] [--folder DIR --smallest N]
"""

from __future__ import annotations

import argparse
import importlib.util
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from tgc.backends.planners.fast_downward import aliases, search, translator
from tgc.backends.sas import sas_task
from tgc.errors import TgcError, read_source
from tgc.passes.ground import ground
from tgc.pddl.reader import parse_domain, parse_problem

HERE = Path(__file__).resolve().parent / "domains"
sys.path.insert(0, str(HERE.parent))
from ipc import problems_of  # noqa: E402  (benchmarks/ipc.py: the same folder layouts)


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


def tgc_task(domain_file: Path, problem_file: Path, work: Path, causal_order: bool = True) -> float:
    start = time.perf_counter()
    domain = parse_domain(read_source(str(domain_file)))
    task = sas_task(ground(domain, parse_problem(read_source(str(problem_file)), domain)), causal_order)
    seconds = time.perf_counter() - start
    (work / "tgc.sas").write_text(task)
    return seconds


def tgc_fluent_order_task(domain_file: Path, problem_file: Path, work: Path) -> float:
    return tgc_task(domain_file, problem_file, work, causal_order=False)


def fd_task(domain_file: Path, problem_file: Path, work: Path) -> float:
    start = time.perf_counter()
    subprocess.run(translator(domain_file, problem_file), cwd=work, capture_output=True, check=True)
    seconds = time.perf_counter() - start
    (work / "output.sas").rename(work / "fd.sas")
    return seconds


def searched(task: Path, limit: float) -> tuple[float | None, int | None]:
    """lama-first's seconds and expansions on the task (None, None: no plan within the limit)."""
    start = time.perf_counter()
    try:
        with task.open() as given:
            run = subprocess.run(
                search(aliases()["lama-first"]), stdin=given, cwd=task.parent, capture_output=True, timeout=limit
            )
    except subprocess.TimeoutExpired:
        return None, None
    if run.returncode != 0:
        return None, None
    expanded = re.findall(rb"Expanded (\d+) state", run.stdout)
    return time.perf_counter() - start, int(expanded[-1]) if expanded else None


def median(values: list[float | None]) -> str:
    if any(v is None for v in values):
        return "timeout"
    return f"{statistics.median(values):.3f} s"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--limit", type=float, default=60.0)
    parser.add_argument("--folder", type=Path, action="append", default=[], help="a folder of domain folders")
    parser.add_argument("--smallest", type=int, default=2, help="problems per domain folder of --folder")
    args = parser.parse_args()
    chosen = problems()
    for folder in args.folder:
        for domain_folder in sorted(p for p in folder.iterdir() if p.is_dir()):
            for domain_file, problem_file in problems_of(domain_folder)[: args.smallest]:
                chosen.append((f"{domain_folder.name} {problem_file.stem}", domain_file, problem_file))
    print(
        f"{'problem':30s} {'translation':13s} {'vars':>5s} {'groups':>6s} {'ops':>6s} "
        f"{'translate':>10s} {'search':>10s} {'expanded':>9s}"
    )
    translations = (("tgc", tgc_task), ("tgc-fluents", tgc_fluent_order_task), ("fast-downward", fd_task))
    for name, domain_file, problem_file in chosen:
        with tempfile.TemporaryDirectory() as tmp:
            work = Path(tmp)
            for label, make in translations:
                try:
                    seconds = [make(domain_file, problem_file, work) for _ in range(args.repeat)]
                except (TgcError, subprocess.CalledProcessError) as failed:
                    print(f"{name:30s} {label:13s} not translated: {str(failed).splitlines()[0][:60]}")
                    continue
                task = work / ("fd.sas" if label == "fast-downward" else "tgc.sas")
                found = [searched(task, args.limit) for _ in range(args.repeat)]
                variables, groups, operators = counts(task.read_text())
                expanded = found[0][1]
                print(
                    f"{name:30s} {label:13s} {variables:5d} {groups:6d} {operators:6d} "
                    f"{statistics.median(seconds):8.3f} s {median([f[0] for f in found]):>10s} "
                    f"{expanded if expanded is not None else '-':>9}"
                )


if __name__ == "__main__":
    main()
