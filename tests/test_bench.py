"""`tgc bench` and `tgc report`: jobs, resuming, a SIGKILLed runner, a Dask LocalCluster, tables
and plots."""

from __future__ import annotations

import csv
import dataclasses
import json
import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

from conftest import OFFICIAL_PDDL, needs_official, run_tgc

SUITE = OFFICIAL_PDDL / "taskographyv2tiny1scrub_test"


def rows(db) -> list[tuple]:
    with sqlite3.connect(db) as connection:
        return sorted(connection.execute("SELECT suite, problem, planner, scrub, status, length FROM results"))


def bench(db, *extra: str, limit: int = 2):
    args = ["bench", "--suite", SUITE, "--planners", "fd-lama-first", "--limit", str(limit), "--db", db, *extra]
    return run_tgc(*args)


@needs_official
def test_bench_runs_skips_and_reports(tmp_path):
    db = tmp_path / "r.sqlite"
    first = bench(db, "--scrub", "both", "--workers", "2")
    assert first.returncode == 0, first.stderr
    assert "4 jobs: 0 already" in first.stdout and "4 solved" in first.stdout
    assert first.stderr == ""  # no progress bar without a terminal
    stored = rows(db)
    assert len(stored) == 4 and {r[3] for r in stored} == {0, 1} and all(r[4] == "solved" for r in stored)
    again = bench(db, "--scrub", "both")
    assert "4 jobs: 4 already" in again.stdout and rows(db) == stored
    with sqlite3.connect(db) as connection:
        kept, total, validated, version = connection.execute(
            "SELECT objects_kept, objects_total, validated, tgc_version FROM results WHERE scrub = 1"
        ).fetchone()
    assert kept < total and validated == 1 and version
    md = run_tgc("report", "--db", db)
    assert md.returncode == 0 and "| fd-lama-first +scrub |" in md.stdout and "**0.00**" in md.stdout
    latex = run_tgc("report", "--db", db, "--format", "latex", "--plot", tmp_path / "plot.png")
    assert "\\begin{tabular}" in latex.stdout and "\\textbf{" in latex.stdout
    assert (tmp_path / "plot.png").read_bytes()[:4] == b"\x89PNG"
    csv = run_tgc("report", "--db", db, "--format", "csv")
    assert csv.stdout.splitlines()[0] == "suite,planner,jobs,length,time,fail" and len(csv.stdout.splitlines()) == 3


@needs_official
def test_learned_planners_get_the_papers_table_3(tmp_path):
    db = tmp_path / "r.sqlite"
    result = run_tgc("bench", "--suite", SUITE, "--planners", "random,random+seek", "--limit", "2", "--db", db)
    assert result.returncode == 0 and "4 run (4 solved)" in result.stdout, result.stderr
    report = run_tgc("report", "--db", db).stdout
    table = report.split("Learned planners (the paper's Table 3):")[1]
    assert "%Succ." in table and "#Replan" in table and "| random+seek | 1.00 |" in table


@needs_official
def test_a_sigkilled_runner_loses_and_duplicates_nothing(tmp_path):
    db = tmp_path / "r.sqlite"
    command = [sys.executable, "-m", "tgc", "bench", "--suite", str(SUITE), "--planners", "fd-lama-first,sat"]
    command += ["--limit", "6", "--db", str(db), "--quiet"]
    runner = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and (not db.exists() or len(rows(db)) < 3):
        time.sleep(0.2)
    os.kill(runner.pid, signal.SIGKILL)
    runner.wait()
    before = rows(db)
    assert 3 <= len(before) < 12
    resumed = run_tgc(*command[3:])
    assert resumed.returncode == 0, resumed.stderr
    after = rows(db)
    assert len(after) == len(set(r[:4] for r in after)) == 12 and set(before) <= set(after)
    assert f"{len(before)} already" in resumed.stdout


@needs_official
def test_a_dask_local_cluster_gives_the_local_rows(tmp_path):
    pytest.importorskip("dask.distributed")
    local, dask = bench(tmp_path / "local.sqlite"), bench(tmp_path / "dask.sqlite", "--cluster", "local:2")
    assert local.returncode == dask.returncode == 0, dask.stderr
    assert rows(tmp_path / "local.sqlite") == rows(tmp_path / "dask.sqlite")


def test_a_builtin_suite_is_sampled_once(tmp_path):
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache")}
    command = [sys.executable, "-m", "tgc", "bench", "--suite", "taskographyv2tiny1", "--planners", "fd-lama-first"]
    command += ["--limit", "1", "--db", str(tmp_path / "r.sqlite")]
    result = subprocess.run(command, capture_output=True, text=True, env=env)
    assert result.returncode == 0, result.stderr
    ((suite, problem, planner, scrub, status, _),) = rows(tmp_path / "r.sqlite")
    assert (suite, planner, scrub, status) == ("taskographyv2tiny1", "fd-lama-first", 0, "solved")
    assert problem == "test/problem40.pddl"  # the first test problem of the sampled suite
    assert len(list((tmp_path / "cache" / "tgc" / "suites").iterdir())) == 1


@needs_official
def test_bad_input(tmp_path):
    unknown = run_tgc("bench", "--suite", "taskographyv2tiny7", "--planners", "fd-lama-first", "--db", tmp_path / "r")
    assert unknown.returncode == 2 and "neither a suite folder nor a built-in suite" in unknown.stderr
    planner = run_tgc("bench", "--suite", SUITE, "--planners", "fd-lama-frist", "--db", tmp_path / "r")
    assert planner.returncode == 2 and "did you mean fd-lama-first" in planner.stderr
    split = run_tgc(
        "bench", "--suite", SUITE, "--planners", "fd-lama-first", "--split", "train", "--db", tmp_path / "r"
    )
    assert split.returncode == 2 and "pass --split test" in split.stderr
    missing = run_tgc("report", "--db", tmp_path / "none.sqlite")
    assert missing.returncode == 2 and "no results database" in missing.stderr
    (tmp_path / "junk.sqlite").write_text("not a database")
    junk = run_tgc("report", "--db", tmp_path / "junk.sqlite")
    assert junk.returncode == 2 and "not a tgc results database" in junk.stderr
    dead = bench(tmp_path / "r.sqlite", "--cluster", "tcp://127.0.0.1:9")
    assert dead.returncode == 2 and "cannot reach the Dask scheduler" in dead.stderr


@needs_official
def test_two_runners_on_one_database_split_the_jobs(tmp_path):
    db = tmp_path / "r.sqlite"
    command = [sys.executable, "-m", "tgc", "bench", "--suite", str(SUITE), "--planners", "fd-lama-first,sat"]
    command += ["--limit", "3", "--db", str(db), "--quiet"]
    runners = [subprocess.Popen(command, stdout=subprocess.PIPE, text=True) for _ in range(2)]
    outputs = [runner.communicate(timeout=300)[0] for runner in runners]
    assert all(runner.returncode == 0 for runner in runners), outputs
    ran = [int(out.split(", ")[1].split(" run")[0]) for out in outputs]
    assert sum(ran) == 6, outputs  # each job ran once, in one runner or the other
    assert len(rows(db)) == 6
    with sqlite3.connect(db) as connection:
        assert connection.execute("SELECT COUNT(*) FROM claims").fetchone() == (0,)  # released


@needs_official
def test_retry_runs_failed_jobs_again_and_keeps_the_rest(tmp_path):
    db = tmp_path / "r.sqlite"
    assert bench(db, "--timeout", "30", limit=1).returncode == 0
    failed = bench(db, "--timeout", "0.001", limit=3)
    assert "0 already" in failed.stdout and "3 run (3 timeout)" in failed.stdout, (
        failed.stdout
    )  # other limits: new jobs
    solved_first = [r for r in rows(db) if r[4] == "solved"]
    assert "3 already" in bench(db, "--timeout", "0.001", limit=3).stdout  # failed rows count as done without --retry
    retried = bench(db, "--timeout", "30", "--retry", "error,timeout", limit=3)
    assert retried.returncode == 0 and "1 already" in retried.stdout and "2 run (2 solved)" in retried.stdout
    assert set(solved_first) <= set(rows(db))
    bad = bench(db, "--retry", "solved")
    assert bad.returncode == 2 and "not a failed status" in bad.stderr


@needs_official
def test_a_job_is_what_decides_its_result(tmp_path):
    """A rerun under other limits runs again (or reuses, with --reuse, on purpose), and the report
    shows the two set-ups apart instead of averaging a 2 s timeout row into a 100 s one."""
    db = tmp_path / "r.sqlite"
    assert "1 run (1 solved)" in bench(db, "--timeout", "100", limit=1).stdout
    rerun = bench(db, "--timeout", "0.001", limit=1)
    assert "0 already" in rerun.stdout and "1 run (1 timeout)" in rerun.stdout
    assert "1 already" in bench(db, "--timeout", "50", "--reuse", limit=1).stdout
    assert "1 already" in bench(db, "--memory", "3000", "--timeout", "100", "--reuse", limit=1).stdout
    assert "0 already" in bench(db, "--memory", "3000", "--timeout", "100", limit=1).stdout
    report = run_tgc("report", "--db", db, "--format", "csv").stdout
    planners = {row[1] for row in list(csv.reader(report.splitlines()))[1:]}
    assert "fd-lama-first (memory none, timeout 0.001 s)" in planners, planners
    assert len(planners) == 3 and not any(p == "fd-lama-first" for p in planners)


def test_suites_of_one_name_with_other_problems_are_other_jobs(tmp_path):
    """Two seeds (and two values of k) of one sampler both call their suite 'rearrangement':
    the second's jobs run, and `tgc report` keeps the suites apart by their digest."""
    db = tmp_path / "r.sqlite"
    suites = []
    for name, extra in (
        ("k1", ["--seed", "0"]),
        ("k1-seed1", ["--seed", "1"]),
        ("k3", ["--seed", "0", "--param", "k=3"]),
    ):
        out = tmp_path / name
        made = run_tgc(
            "sample", "rearrangement", "--generate", "tiny", "--train-problems", "1", "--test-problems", "1",
            "--out", out, *extra,
        )  # fmt: skip
        assert made.returncode == 0, made.stderr
        suites.append(out)
    for out in suites:
        result = run_tgc("bench", "--suite", out, "--planners", "fd-lama-first", "--scrub", "on", "--db", db)
        assert result.returncode == 0 and "0 already" in result.stdout and "1 run (1 solved)" in result.stdout
    table = run_tgc("report", "--db", db, "--format", "csv").stdout.splitlines()[1:]
    names = {line.split(",")[0] for line in table}
    assert len(names) == 3 and all(n.startswith("rearrangement#") for n in names), names


def test_an_older_database_keeps_its_rows_and_reuses_none(tmp_path):
    """A database of an older tgc, keyed by (suite, problem, planner, scrub), is migrated: its
    rows stay (report shows them), and no new job takes one for its own."""
    from tgc.bench import OLD_KEY, open_db

    db = tmp_path / "old.sqlite"
    with sqlite3.connect(db) as connection:
        connection.execute(
            "CREATE TABLE results (suite TEXT NOT NULL, problem TEXT NOT NULL, planner TEXT NOT NULL, scrub INTEGER "
            "NOT NULL, status TEXT NOT NULL, length INTEGER, validated INTEGER NOT NULL, tgc_version TEXT NOT NULL, "
            f"machine TEXT NOT NULL, timestamp TEXT NOT NULL, PRIMARY KEY ({', '.join(OLD_KEY)}))"
        )
        connection.execute(
            "INSERT INTO results VALUES ('s', 'problem1.pddl', 'fd-lama-first', 0, 'solved', 7, 1, '0.0', 'm', 't')"
        )
    open_db(db).close()
    with sqlite3.connect(db) as connection:
        assert connection.execute("SELECT job_id, length FROM results").fetchall() == [
            ("older tgc: s/problem1.pddl/fd-lama-first/0", 7)
        ]
    assert "| s Len." in run_tgc("report", "--db", db).stdout


@needs_official
@pytest.mark.parametrize("damage", ["garbage", "truncated", "wrong-schema"])
def test_a_damaged_database_is_bad_input(tmp_path, damage):
    db = tmp_path / "r.sqlite"
    if damage == "garbage":
        db.write_bytes(b"SQLite format 3\x00" + os.urandom(4000))
    elif damage == "wrong-schema":
        with sqlite3.connect(db) as connection:
            connection.execute("CREATE TABLE results (x INTEGER PRIMARY KEY, y TEXT)")
    else:
        assert bench(db, limit=2).returncode == 0
        db.write_bytes(db.read_bytes()[:3000])
    for command in (bench(db, limit=2), run_tgc("report", "--db", db)):
        assert command.returncode == 2 and "Traceback" not in command.stderr, command.stderr
        assert str(db) in command.stderr and "error:" in command.stderr


@needs_official
def test_improved_and_budget_rows_stand_apart_from_the_planners(tmp_path):
    """`--improve` and `--budget` run `tgc plan` that way; their rows are NAME+improve and
    NAME@Ss beside NAME's own, never shorter than the improved plans."""
    db = tmp_path / "r.sqlite"
    for extra in ((), ("--improve",), ("--budget", "2")):
        result = bench(db, "--scrub", "on", *extra, limit=1)
        assert result.returncode == 0 and "1 solved" in result.stdout, result.stderr
    lengths = {planner: length for _, _, planner, _, status, length in rows(db) if status == "solved"}
    assert lengths.keys() == {"fd-lama-first", "fd-lama-first+improve", "fd-lama-first@2s"}
    assert lengths["fd-lama-first@2s"] <= lengths["fd-lama-first+improve"] <= lengths["fd-lama-first"]
    assert "| fd-lama-first+improve +scrub |" in run_tgc("report", "--db", db).stdout


@needs_official
def test_jobs_that_end_in_errors_make_bench_fail(tmp_path):
    """A model file that is not one: every job errors, and bench says so and exits 1."""
    (tmp_path / "junk.pt").write_text("junk")
    result = run_tgc(
        "bench", "--suite", SUITE, "--planners", "relational-policy", "--model", tmp_path / "junk.pt",
        "--limit", "2", "--db", tmp_path / "r.sqlite", "--json",
    )  # fmt: skip
    assert result.returncode == 1 and "2 of 2 jobs ended in an error" in result.stderr
    summary = json.loads(result.stdout)
    assert summary["jobs"] == summary["run"] == 2 and summary["statuses"] == {"error": 2} and summary["skipped"] == 0


@needs_official
def test_dask_workers_are_checked_before_any_job_is_sent(tmp_path):
    """Suite paths are absolute (a worker elsewhere has another working directory), and a file
    a worker cannot read is a clear error before the jobs go out, not an error row per job."""
    pytest.importorskip("dask.distributed")
    from tgc.bench import bench as run_bench
    from tgc.bench import jobs_for, resolve_suite
    from tgc.errors import TgcError

    suite = resolve_suite(os.path.relpath(SUITE), "test")
    jobs = jobs_for([suite], ["fd-lama-first"], "off", 30, None, 1)
    assert os.path.isabs(jobs[0].path)
    lost = [dataclasses.replace(jobs[0], path=str(tmp_path / "gone.pddl"))]
    with pytest.raises(TgcError, match="cannot read .*gone.pddl .1 of the 1 files"):
        list(run_bench(lost, tmp_path / "r.sqlite", 1, "local:1", True, frozenset()))
    assert rows(tmp_path / "r.sqlite") == []


def result_row(planner, problem, status, seconds=None, length=None, scrub=0, suite="s1", kept=None):
    return {
        "suite": suite, "problem": problem, "planner": planner, "scrub": scrub, "status": status,
        "planner_seconds": seconds, "length": length, "objects_kept": kept, "objects_total": 10 if kept else None,
    }  # fmt: skip


@pytest.mark.parametrize(("low", "high"), [(0.031, 0.058), (0.02, 3.0), (0.004, 1200.0)])
def test_time_axes_are_labelled_in_plain_seconds_that_fit(low, high):
    """Log time axes say 0.05 or 20, not 5x10^-2, and no more labels than fit, at any range."""
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from tgc.report import _seconds

    figure, ax = plt.subplots(figsize=(6, 5))
    ax.set(xscale="log", xlim=(low, high))
    _seconds(ax.xaxis, [low, high])
    figure.canvas.draw()
    labels = [t.get_text() for t in ax.get_xticklabels() if t.get_text() and low <= t.get_position()[0] <= high]
    plt.close(figure)
    assert 2 <= len(labels) <= 12, labels
    assert all(float(text) > 0 and "10^" not in text and "$" not in text for text in labels), labels


def test_plots_draw_the_panels_the_results_have(tmp_path):
    """Coverage, time/length and failures always; A-vs-B per problem where two planners share
    problems; SCRUB's share only with SCRUB jobs; a legend only of planners with points."""
    pytest.importorskip("matplotlib")
    from tgc.errors import TgcError
    from tgc.report import plot

    rows = [result_row("a", f"p{i}", "solved", 0.1 * (i + 1), 10 + i) for i in range(4)]
    rows += [result_row("b", f"p{i}", "solved" if i % 2 else "timeout", 0.2 * (i + 1), 9 + i) for i in range(4)]
    rows += [result_row("c", "p0", "timeout")]  # never solves: no points, no legend entry
    titles = plot(rows, tmp_path / "p.png")
    assert titles == [
        "coverage against time",
        "time against plan length",
        "failures per planner and suite",
        "time per problem",
        "plan length per problem",
    ]
    assert (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"
    scrubbed = rows + [result_row("a", "p0", "solved", 0.05, 10, scrub=1, kept=3)]
    assert plot(scrubbed, tmp_path / "q.png", ("a", "a +scrub"))[-1] == "objects SCRUB kept"
    assert plot(rows[:4], tmp_path / "r.png") == titles[:3]  # one planner: nothing to compare
    with pytest.raises(TgcError, match="no planner 'z'"):
        plot(rows, tmp_path / "s.png", ("a", "z"))


def test_a_legend_lists_only_planners_with_points(tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from tgc.report import _cactus, _time_and_length

    rows = [result_row("a", "p0", "solved", 0.1, 10), result_row("c", "p0", "timeout")]
    solved = {"a": rows[:1], "c": []}
    for panel in (_cactus, _time_and_length):
        figure, ax = plt.subplots()
        panel(ax, planners=["a", "c"], solved=solved)
        assert [t.get_text() for t in ax.get_legend().get_texts()] == ["a"]
        plt.close(figure)


@needs_official
def test_a_job_whose_supervisor_is_killed_says_what_ended_it(tmp_path):
    """The row of a job whose process was killed from outside says by what, not nothing."""
    psutil = pytest.importorskip("psutil")
    db = tmp_path / "r.sqlite"
    full = OFFICIAL_PDDL / "taskographyv2tiny10_test"  # full problems: the optimal search takes its time
    command = [sys.executable, "-m", "tgc", "bench", "--suite", str(full), "--planners", "fd-opt-lmcut"]
    command += ["--limit", "1", "--db", str(db), "--quiet", "--timeout", "120"]
    runner = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        supervisors = []
        while time.monotonic() < deadline and not supervisors:
            supervisors = psutil.Process(runner.pid).children()
            time.sleep(0.2)
        assert supervisors, "the job never started"
        time.sleep(1.0)
        supervisors[0].kill()
        runner.wait(timeout=120)
    finally:
        runner.kill()
    with sqlite3.connect(db) as connection:
        ((status, message),) = connection.execute("SELECT status, message FROM results").fetchall()
    assert status == "error" and message == "the job's process was killed by SIGKILL and left no report"


@needs_official
def test_bound_rows_give_each_planner_its_gap_to_the_best_bound(tmp_path):
    """`bench --bound` stores each problem's lower bound beside its plan; report's Gap measures
    every planner's plans of a problem against the largest bound any row found."""
    db = tmp_path / "r.sqlite"
    result = run_tgc(
        "bench", "--suite", SUITE, "--planners", "fd-lama-first,ff", "--scrub", "on", "--limit", "2",
        "--bound", "10", "--db", db,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    with sqlite3.connect(db) as connection:
        stored = connection.execute("SELECT problem, planner, cost, lower_bound, lower_bound_optimum FROM results")
        stored = stored.fetchall()
    assert len(stored) == 4 and all(bound is not None and bound <= cost for _, _, cost, bound, _ in stored)
    table = json.loads(run_tgc("report", "--db", db, "--json").stdout)["table"]
    best = {problem: max(b for p, _, _, b, _ in stored if p == problem) for problem, *_ in stored}
    for cell in table:
        mine = [(p, cost) for p, planner, cost, _, _ in stored if f"{planner} +scrub" == cell["planner"]]
        own = [(cost - best[p]) / best[p] for p, cost in mine]
        assert cell["gap"] == pytest.approx(sum(own) / len(own))
    md = run_tgc("report", "--db", db).stdout
    assert "Gap %" in md.splitlines()[0]


def test_report_takes_each_problems_largest_bound():
    from tgc.report import best_bounds, cells

    def row(planner, problem, cost, bound):
        named = {"suite": "s", "problem": problem, "problem_hash": problem, "planner": planner, "scrub": 1}
        return named | {"status": "solved", "length": cost, "cost": cost, "planner_seconds": 1.0, "lower_bound": bound}

    rows = [row("a", "p1", 12, 10), row("b", "p1", 11, 8), row("a", "p2", 5, None), row("b", "p2", 6, 5)]
    assert best_bounds(rows) == {("s", "p1"): 10, ("s", "p2"): 5}
    _, _, table = cells(rows)
    assert table[("a +scrub", "s")].gap == pytest.approx((0.2 + 0.0) / 2)
    assert table[("b +scrub", "s")].gap == pytest.approx((0.1 + 0.2) / 2)
