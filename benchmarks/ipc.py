"""tgc beside Fast Downward on any folder of PDDL domains and problems (the IPC collection of
Fast Downward's benchmarks repository, or your own): per problem, `tgc plan DOMAIN PROBLEM` and
Fast Downward's lama-first (its own driver), each as a whole process under the same wall limit;
every plan checked by tgc's validator and, where unified-planning reads the files, by UP's; then
coverage, validity, the median wall ratio and the cost ratio, per domain folder and in all.

    python benchmarks/ipc.py FOLDER [--smallest 2] [--timeout 60] [--tgc-args "--planner ff"]
                               [--cold] [--repeat N]

A domain folder holds `domain.pddl` and problems, or per problem `domain_P.pddl` / `P-domain.pddl`
beside `P.pddl` (both layouts of Fast Downward's collection). Not run in CI: point it at a copy
of the collection (https://github.com/aibasel/downward-benchmarks).
"""

from __future__ import annotations

import argparse
import shlex
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))  # differential.py's UP checks


def problems_of(folder: Path) -> list[tuple[Path, Path]]:
    """(domain, problem) pairs of a domain folder, smallest problem files first."""
    pairs = []
    for problem in sorted(folder.glob("*.pddl"), key=lambda p: (p.stat().st_size, p.name)):
        if "domain" in problem.name:
            continue
        for candidate in (f"domain_{problem.name}", f"{problem.stem}-domain.pddl", "domain.pddl"):
            if (folder / candidate).is_file():
                pairs.append((folder / candidate, problem))
                break
    return pairs


def _run(command: list[str], cwd: Path, timeout: float):
    """Wall seconds and the finished run (None past `timeout`), under tgc's supervisor: Fast
    Downward's driver leaves its search running when the driver alone is killed."""
    from tgc.backends.planners.runner import run_limited

    run = run_limited(command, cwd, timeout, None)
    return run.wall, None if run.timed_out else run


def _verdicts(domain: Path, problem: Path, plan_text: str) -> tuple[bool | None, bool | None, int | None]:
    """(tgc's validator, UP's validator or None where UP cannot read the files, the plan's cost)."""
    from tgc.errors import Source, TgcError
    from tgc.loading import load_domain, load_problem
    from tgc.validate import parse_plan, validate_plan

    try:
        d = load_domain(str(domain))
        p = load_problem(problem, d)
        steps = parse_plan(Source("plan", plan_text))
        verdict = validate_plan(d, p, steps)
    except TgcError:
        return None, None, None
    return bool(verdict), _up_valid(domain, problem, steps), verdict.cost


def _up_valid(domain: Path, problem: Path, steps) -> bool | None:
    """UP's validator on the plan, None where UP cannot read the files."""
    import warnings

    from differential import up_problem, up_valid  # tests/differential.py: one way to ask UP

    warnings.filterwarnings("ignore")
    try:
        return up_valid(up_problem(domain, problem), steps)
    except Exception:  # noqa: BLE001 - UP reads less than tgc and FD: no verdict then
        return None


def compare(
    domain: Path, problem: Path, timeout: float, tgc_args: list[str], cold: bool = False, repeat: int = 1
) -> dict:
    """One problem's row: each planner run `repeat` times, in turn with the other (so a phase of
    a loaded machine slows both), its wall the median; the plans are the last run's. `cold`:
    tgc's cache of PDDL domain files emptied before each of its runs (the built-ins' kept)."""
    from tgc.backends.planners.fast_downward import driver
    from tgc.cache import forget

    with tempfile.TemporaryDirectory(prefix="tgc-ipc-") as tmp:
        work = Path(tmp)
        plan_file = work / "tgc.plan"
        plans = {"tgc": plan_file, "fd": work / "fd.plan"}
        commands = {
            "tgc": [sys.executable, "-m", "tgc", "plan", str(domain), str(problem), "--out", str(plan_file), *tgc_args],
            "fd": [sys.executable, str(driver()), "--plan-file", "fd.plan", "--alias", "lama-first"]
            + [str(domain), str(problem)],
        }
        walls, runs = {who: [] for who in commands}, {}
        for _ in range(repeat):
            for who, command in commands.items():
                if cold and who == "tgc":
                    forget("pddl-domain")
                wall, runs[who] = _run(command, work, timeout)
                walls[who].append(wall)
        row = {"domain": domain.parent.name, "problem": problem.name}
        for who, run in runs.items():
            wall, path = statistics.median(walls[who]), plans[who]
            solved = run is not None and path.is_file()
            row[f"{who}_solved"], row[f"{who}_wall"] = solved, wall
            row[f"{who}_refused"] = run is not None and run.returncode == 2 and who == "tgc"
            if solved:
                row[f"{who}_valid"], row[f"{who}_up_valid"], row[f"{who}_cost"] = _verdicts(
                    domain, problem, path.read_text()
                )
        return row


def _domain_line(name: str, rows: list[dict]) -> str:
    """One domain's coverage, and its median wall and cost ratios where both solved."""
    both = [r for r in rows if r["tgc_solved"] and r["fd_solved"]]
    costs = [r["tgc_cost"] / r["fd_cost"] for r in both if r.get("tgc_cost") is not None and r.get("fd_cost")]
    wall = f"{statistics.median(r['tgc_wall'] / r['fd_wall'] for r in both):.2f}" if both else "-"
    cost = f"{statistics.median(costs):.2f}" if costs else "-"
    solved = (sum(r["tgc_solved"] for r in rows), sum(r["fd_solved"] for r in rows))
    return f"{name:28s} {len(rows):8d} {solved[0]:4d} {solved[1]:4d} {wall:>11s} {cost:>11s}"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path, help="a folder of domain folders (or one domain folder)")
    parser.add_argument("--smallest", type=int, default=2, help="problems per domain, smallest first (default: 2)")
    parser.add_argument("--timeout", type=float, default=60.0, help="wall seconds per planner and problem")
    parser.add_argument("--tgc-args", default="", help="more options for tgc plan, e.g. '--planner ff'")
    parser.add_argument(
        "--cold",
        action="store_true",
        help="tgc reads each domain file afresh (its cache of PDDL domains emptied before each run); "
        "by default a domain's problems after its first find it cached, as a user's runs do",
    )
    parser.add_argument(
        "--repeat", type=int, default=1, help="runs of each planner per problem, in turn; walls are medians"
    )
    args = parser.parse_args()
    folders = (
        [args.folder] if any(args.folder.glob("*.pddl")) else sorted(p for p in args.folder.iterdir() if p.is_dir())
    )
    rows = []
    for folder in folders:
        for domain, problem in problems_of(folder)[: args.smallest]:
            rows.append(compare(domain, problem, args.timeout, shlex.split(args.tgc_args), args.cold, args.repeat))
            r = rows[-1]
            ours = "solved" if r["tgc_solved"] else "refused" if r["tgc_refused"] else "-"
            theirs = "solved" if r["fd_solved"] else "-"
            line = f"{r['domain']:28s} {r['problem']:22s} tgc {ours:7s} {r['tgc_wall']:6.2f} s"
            print(f"{line}  fd {theirs:7s} {r['fd_wall']:6.2f} s", flush=True)
    print(f"\n{'domain':28s} {'problems':>8s} {'tgc':>4s} {'FD':>4s} {'wall tgc/FD':>11s} {'cost tgc/FD':>11s}")
    for folder in dict.fromkeys(r["domain"] for r in rows):
        print(_domain_line(folder, [r for r in rows if r["domain"] == folder]))
    both = [r for r in rows if r["tgc_solved"] and r["fd_solved"]]
    invalid = [r for r in rows for who in ("tgc", "fd") if r[f"{who}_solved"] and r.get(f"{who}_valid") is False]
    up_invalid = [r for r in rows if r["tgc_solved"] and r.get("tgc_up_valid") is False]
    print(
        f"\n{len(rows)} problems: tgc solved {sum(r['tgc_solved'] for r in rows)}, Fast Downward "
        f"{sum(r['fd_solved'] for r in rows)}, both {len(both)}; tgc refused {sum(r['tgc_refused'] for r in rows)}"
    )
    print(f"plans tgc's validator rejects: {len(invalid)}; tgc plans UP's validator rejects: {len(up_invalid)}")
    print("tgc read every domain file afresh (--cold)" if args.cold else "tgc's cache of PDDL domains as it was")
    if both:
        ratio = statistics.median(r["tgc_wall"] / r["fd_wall"] for r in both)
        cheaper = sum(r["tgc_cost"] < r["fd_cost"] for r in both if r.get("tgc_cost") is not None)
        dearer = sum(r["tgc_cost"] > r["fd_cost"] for r in both if r.get("tgc_cost") is not None)
        print(f"where both solved: median wall ratio tgc/FD {ratio:.2f}; tgc cheaper on {cheaper}, dearer on {dearer}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
