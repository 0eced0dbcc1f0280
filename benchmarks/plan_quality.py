"""Plan length against wall and against a lower bound on the optimum, side by side in one run,
on two splits: `tuned`, the shared official medium training problems (those tgc's improvement
was measured on while it was built), and `untuned`, problems tgc's own samplers draw from
generated medium buildings of seeds no test, benchmark or tuning run reads (--seed; change it,
never tune on it).

Arms: Fast Downward alone (`fast-downward.py --alias lama-first`) on the authors' SCRUB file of
each problem (untuned: the `authors` mode of `tgc scrub`, the same algorithm); `tgc plan --scrub
--planner fd-lama-first` (the planner's first plan, as it is); `tgc plan --scrub` (the default:
that plan improved); `tgc plan --scrub --budget B` (the best plan within B seconds; by default B
is Fast Downward alone's wall on the same problem). Each problem's lower bound is tgc.bounds'
(`tgc plan --bound`), found once in --bound seconds. Per suite, split and arm: median
whole-process wall (and its ratio to Fast Downward's), mean length over the problems solved,
mean gap to the bound over those with one, what was not solved, and the slowest answer on the
problems proved unsolvable. With --baseline, another tgc's default is an arm too, run on each
problem right after this one's (its wall against today's measured side by side).

Usage: python benchmarks/plan_quality.py [--split tuned|untuned|both] [--count N] [--seed S]
[--budget B|fd] [--bound S] [--limit S] [--baseline PYTHON] [SUITE ...] (SUITE: official medium
suites; by default rearrangement(10), courier(10, 7) and lifted rearrangement(5).)
"""

from __future__ import annotations

import argparse
import json
import re
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from tgc.backends.planners.fast_downward import driver, proves_unsolvable
from tgc.backends.planners.runner import Run, run_limited
from tgc.bounds import gap, lower_bound
from tgc.loading import load_domain, load_problem

SHARED = Path(__file__).resolve().parents[2] / "shared" / "benchmark" / "taskography-pddl"
SUITES = ("taskographyv2medium10", "taskographyv3medium10bagslots7", "taskographyv4medium5")
FD_ALONE = "Fast Downward alone, authors' SCRUB"
TGC = [sys.executable, "-m", "tgc"]
DEFAULT = "tgc plan --scrub"
BASELINE = f"{DEFAULT}, --baseline's tgc"


def timed(command: list, cwd: Path, limit: float) -> tuple[float, Run | None]:
    """Wall and run of `command` under tgc's runner, which kills its whole process group at the
    limit (Fast Downward's driver leaves its search running when only the driver is killed)."""
    run = run_limited([str(c) for c in command], cwd, limit, None)
    return (limit, None) if run.timed_out else (run.wall, run)


def tgc_arm(extra: list[str], budgeted: bool = False, tgc: list[str] = TGC):
    """`tgc plan --scrub` with `extra`, or with `--budget` the problem's budget, of the tgc that
    `tgc` runs: (wall, status, cost)."""

    def run(domain: Path, problem: Path, work: Path, limit: float, budget: float) -> tuple:
        command = [*tgc, "plan", domain, problem, "--scrub", "--json", *extra]
        command += ["--budget", f"{budget:.2f}"] if budgeted else []
        wall, done = timed(command, work, limit + 10)
        if done is None or not done.stdout.strip():
            return wall, "timeout" if done is None else "error", None
        report = json.loads(done.stdout)
        return wall, report["status"], report["cost"]

    return run


def fd_alone(domain: Path, scrubbed: tuple[Path, Path], work: Path, limit: float) -> tuple:
    command = [sys.executable, driver(), "--plan-file", "plan", "--alias", "lama-first"]
    wall, done = timed([*command, *scrubbed], work, limit)
    plan = work / "plan"
    if done is None or not plan.is_file():
        status = "timeout" if done is None else ("unsolvable" if proves_unsolvable(done) else "error")
        return wall, status, None
    steps = [line for line in plan.read_text().splitlines() if re.match(r"\s*\(", line)]
    plan.unlink()
    return wall, "solved", len(steps)


def tuned(suite: str, count: int, work: Path, seed: int) -> tuple[Path, list[tuple[Path, tuple[Path, Path]]]]:
    """The shared training problems of `suite`, each with the authors' SCRUB file of it (where
    the benchmark has none, tgc's `authors` mode of it)."""
    domain, scrub = SHARED / f"{suite}.pddl", SHARED / f"{suite}scrub"
    problems = sorted((SHARED / suite).glob("problem*.pddl"), key=lambda p: int(p.stem[7:]))[:count]
    if scrub.is_dir():
        return domain, [(p, (scrub.with_suffix(".pddl"), scrub / p.name)) for p in problems]
    return domain, [(p, authors_scrub(domain, p, work)) for p in problems]


def untuned(suite: str, count: int, work: Path, seed: int) -> tuple[Path, list[tuple[Path, tuple[Path, Path]]]]:
    """`count` problems of `suite`'s sampler on generated medium buildings of `seed`, each with
    tgc's `authors` SCRUB of it (the authors' algorithm) for Fast Downward alone."""
    out = work / f"{suite}-{seed}"
    sample = [*TGC, "sample", suite, "--generate", "medium", "--seed", str(seed), "--out", str(out), "--quiet"]
    subprocess.run([*sample, "--test-problems", str(count), "--train-problems", "1"], check=True, capture_output=True)
    domain = out / "domain.pddl"
    problems = sorted((out / "test").glob("problem*.pddl"), key=lambda p: int(p.stem[7:]))[:count]
    return domain, [(p, authors_scrub(domain, p, work)) for p in problems]


def authors_scrub(domain: Path, problem: Path, work: Path) -> tuple[Path, Path]:
    """The domain and `tgc scrub --mode authors` of `problem`, written under `work`."""
    scrubbed = work / f"{problem.parent.name}-{problem.stem}-authors.pddl"
    command = [*TGC, "scrub", str(domain), str(problem), "--mode", "authors", "--out", str(scrubbed)]
    subprocess.run(command, check=True, capture_output=True)
    return domain, scrubbed


def split_arguments(parser: argparse.ArgumentParser, suites: tuple[str, ...], count: int) -> None:
    """The arguments that choose the problems: the suites, the split, how many, the untuned seed."""
    parser.add_argument("suites", nargs="*", default=suites)
    parser.add_argument("--split", choices=["tuned", "untuned", "both"], default="both")
    parser.add_argument("--count", type=int, default=count)
    parser.add_argument("--seed", type=int, default=9001, help="untuned: the generator's seed (default 9001)")


def problem_sets(args: argparse.Namespace):
    """Per split and suite `args` choose: its title, the domain file and the domain, the problems
    (each with its authors' SCRUB files) and a work folder, removed after."""
    splits = {"tuned": tuned, "untuned": untuned}
    for split in splits if args.split == "both" else (args.split,):
        for suite in args.suites:
            with tempfile.TemporaryDirectory() as tmp:
                work = Path(tmp)
                domain_file, problems = splits[split](suite, args.count, work, args.seed)
                yield f"{suite}, {split}", domain_file, load_domain(str(domain_file)), problems, work


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    split_arguments(parser, SUITES, 10)
    parser.add_argument("--budget", default="fd", help="seconds, or fd: Fast Downward alone's wall on the problem")
    parser.add_argument("--bound", type=float, default=30.0, help="seconds for each problem's lower bound")
    parser.add_argument("--limit", type=float, default=30.0)
    parser.add_argument(
        "--baseline",
        metavar="PYTHON",
        help="an interpreter with another tgc installed (an earlier commit's): its default runs as an arm, "
        "on each problem right after this tgc's",
    )
    args = parser.parse_args()
    limit = ["--timeout", str(args.limit)]
    arms = {
        "tgc plan --scrub --planner fd-lama-first": tgc_arm(["--planner", "fd-lama-first", *limit]),
        DEFAULT: tgc_arm(limit),
    }
    if args.baseline:
        arms[BASELINE] = tgc_arm(limit, tgc=[args.baseline, "-m", "tgc"])
    arms[f"tgc plan --scrub --budget {args.budget}"] = tgc_arm([], budgeted=True)
    for title, domain_file, domain, problems, work in problem_sets(args):
        rows: dict[str, list] = {arm: [] for arm in (FD_ALONE, *arms)}
        bounds = []
        for problem, scrubbed in problems:
            fd = fd_alone(domain_file, scrubbed, work, args.limit)
            rows[FD_ALONE].append(fd)
            budget = fd[0] if args.budget == "fd" else float(args.budget)
            for arm, run in arms.items():
                rows[arm].append(run(domain_file, problem, work, args.limit, budget))
            bounds.append(lower_bound(domain, load_problem(problem, domain), args.bound))
        report(title, rows, bounds)


def report(title: str, rows: dict[str, list], bounds: list) -> None:
    values = [b.value for b in bounds if b.value is not None]
    optima = sum(b.optimum and b.value is not None for b in bounds)
    print(
        f"{title}: {len(bounds)} problems; lower bounds: {len(values)} found ({optima} the optimum), mean "
        f"{statistics.mean(values) if values else float('nan'):.1f}, median "
        f"{statistics.median(b.seconds for b in bounds):.1f} s each"
    )
    base = statistics.median(w for w, _, _ in rows[FD_ALONE])
    for arm, results in rows.items():
        wall = statistics.median(w for w, _, _ in results)
        lengths = [n for _, s, n in results if s == "solved"]
        gaps = [g for (_, s, n), b in zip(results, bounds) if s == "solved" and (g := gap(n, b.value)) is not None]
        others = [s for _, s, _ in results if s != "solved"]
        proofs = [w for w, s, _ in results if s == "unsolvable"]
        mean = f"{statistics.mean(lengths):.1f}" if lengths else "-"
        mean_gap = f"{100 * statistics.mean(gaps):.1f} %" if gaps else "-"
        print(
            f"  {arm:45s} median wall {wall:5.2f} s ({wall / base:.2f}x)   mean length {mean:>6s} "
            f"({len(lengths)})   mean gap {mean_gap:>7s}   not solved {len(others)}"
            + (f" ({', '.join(f'{others.count(s)} {s}' for s in sorted(set(others)))})" if others else "")
            + (f"   unsolvable proved in at most {max(proofs):.2f} s" if proofs else "")
        )
    if BASELINE in rows:
        ratios = [w / b for (w, _, _), (b, _, _) in zip(rows[DEFAULT], rows[BASELINE])]
        print(
            f"  the default's wall against the baseline's, problem by problem: median {statistics.median(ratios):.2f}x"
        )


if __name__ == "__main__":
    main()
