"""No planner outlives the tgc process that started it, whichever signal ends that process, and
a planner whose parent is gone still stops at its own limit."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import psutil
import pytest

from conftest import OFFICIAL_PDDL, needs_official
from tgc.backends.planners.runner import run_limited

FULL = OFFICIAL_PDDL / "taskographyv2tiny10_test" / "problem40.pddl"  # minutes for an optimal search
SUITE = OFFICIAL_PDDL / "taskographyv2tiny10_test"
SIGNALS = [signal.SIGTERM, signal.SIGINT, signal.SIGHUP, signal.SIGKILL]
SURVIVAL = 2.0  # seconds a planner may outlive its tgc parent


def _default_signals() -> None:
    """In the child: the ending signals as a terminal session has them, whatever this suite
    inherited (`nohup` ignores SIGHUP, a shell's background job SIGINT, and children inherit it)."""
    for sig in (signal.SIGHUP, signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, signal.SIG_DFL)


def start_tgc(*args) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "tgc", *map(str, args)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,  # the signal goes to tgc alone, not to this test's group
        preexec_fn=_default_signals,
    )


def planner_sessions(tgc: subprocess.Popen, planners: int, wait: float = 60) -> set[int]:
    """The sessions of the planners below `tgc` once `planners` of them run (tgc's own
    session excluded)."""
    until = time.monotonic() + wait
    while time.monotonic() < until:
        assert tgc.poll() is None, "tgc ended before its planners started"
        sessions = set()
        for child in psutil.Process(tgc.pid).children(recursive=True):
            try:
                sessions.add(os.getsid(child.pid))
            except ProcessLookupError:
                pass
        sessions.discard(os.getsid(tgc.pid))
        if len(sessions) >= planners:
            return sessions
        time.sleep(0.1)
    raise AssertionError(f"{planners} planner sessions did not start in {wait} s")


def _runs_below(tgc: subprocess.Popen, text: str) -> bool:
    """Whether a process below `tgc` has `text` in its command line."""
    for child in psutil.Process(tgc.pid).children(recursive=True):
        try:
            if text in " ".join(child.cmdline()):
                return True
        except psutil.Error:  # it ended meanwhile
            pass
    return False


def alive_in(sessions: set[int]) -> list[psutil.Process]:
    alive = []
    for process in psutil.process_iter(["status"]):
        try:
            if os.getsid(process.pid) in sessions and process.info["status"] != psutil.STATUS_ZOMBIE:
                alive.append(process)
        except (ProcessLookupError, psutil.Error):
            pass
    return alive


def assert_ends_with(tgc: subprocess.Popen, sig: int, sessions: set[int]) -> None:
    os.kill(tgc.pid, sig)
    tgc.wait(timeout=30)
    until = time.monotonic() + SURVIVAL
    while alive_in(sessions) and time.monotonic() < until:
        time.sleep(0.05)
    left = alive_in(sessions)
    for process in left:  # leave nothing behind for the next test, whatever the outcome
        process.kill()
    assert not left, f"after {signal.Signals(sig).name}: {[p.name() for p in left]} outlived tgc"


@needs_official
@pytest.mark.parametrize("sig", SIGNALS, ids=lambda s: signal.Signals(s).name)
def test_plan_takes_its_planner_along(sig):
    tgc = start_tgc("plan", "rearrangement", FULL, "--planner", "fd-opt-lmcut", "--timeout", "120")
    assert_ends_with(tgc, sig, planner_sessions(tgc, 1))


@needs_official
@pytest.mark.parametrize("sig", SIGNALS, ids=lambda s: signal.Signals(s).name)
def test_a_bound_takes_its_search_and_solver_along(sig):
    """`tgc plan --bound`: A* and the counting bound's solver, each a process of its own, run
    at once (an official courier(10, 7) problem A* does not finish in a minute, and whose bag
    the transport search does not take)."""
    medium = OFFICIAL_PDDL / "taskographyv3medium10bagslots7"
    tgc = start_tgc("plan", f"{medium}.pddl", medium / "problem0.pddl", "--scrub", "--bound", "60")
    until = time.monotonic() + 60
    while not _runs_below(tgc, "tgc.lpbound"):
        assert tgc.poll() is None and time.monotonic() < until, "the counting bound's solver did not start"
        time.sleep(0.1)
    assert_ends_with(tgc, sig, planner_sessions(tgc, 2))


@needs_official
@pytest.mark.parametrize("sig", SIGNALS, ids=lambda s: signal.Signals(s).name)
def test_bench_takes_its_jobs_along(sig, tmp_path):
    tgc = start_tgc(
        "bench", "--suite", SUITE, "--planners", "fd-opt-lmcut", "--limit", "2", "--workers", "2",
        "--timeout", "120", "--db", tmp_path / "r.sqlite", "--quiet",
    )  # fmt: skip
    # two jobs, each a `tgc plan` session with a planner session below it
    assert_ends_with(tgc, sig, planner_sessions(tgc, 4))


def test_an_orphaned_planner_still_stops_at_its_limit():
    """The runner's parent is SIGKILLed: its supervisor ends the planner; and the supervisor's
    own alarm ends a planner whose runner stopped watching (here: SIGSTOPped)."""
    code = (
        "import sys, pathlib; from tgc.backends.planners.runner import run_limited;"
        "run_limited(['sleep', '600'], pathlib.Path('.'), float(sys.argv[1]), None)"
    )
    for stop in (signal.SIGKILL, signal.SIGSTOP):
        runner = subprocess.Popen([sys.executable, "-c", code, "1"], start_new_session=True)
        try:
            sessions = planner_sessions(runner, 1, wait=20)
            os.kill(runner.pid, stop)
            until = time.monotonic() + 1 + 2 + 2 * SURVIVAL  # the limit, the supervisor's slack
            while alive_in(sessions) and time.monotonic() < until:
                time.sleep(0.05)
            assert not alive_in(sessions), signal.Signals(stop).name
        finally:
            runner.kill()
            runner.wait()


def test_what_the_planner_leaves_running_is_killed(tmp_path):
    """A planner that starts a child of its own and exits: the child goes too."""
    marker = tmp_path / "pid"
    run = run_limited(["sh", "-c", f"sleep 600 & echo $! > {marker}"], tmp_path, 10, None)
    assert run.returncode == 0 and not run.timed_out
    time.sleep(0.2)
    pid = int(marker.read_text())
    assert not psutil.pid_exists(pid) or psutil.Process(pid).status() == psutil.STATUS_ZOMBIE


def test_timeouts_and_exit_codes_pass_through(tmp_path):
    run = run_limited(["sh", "-c", "exit 7"], tmp_path, 10, None)
    assert run.returncode == 7 and not run.timed_out
    run = run_limited(["sh", "-c", "kill -SEGV $$"], tmp_path, 10, None)
    assert run.returncode == -signal.SIGSEGV
    start = time.perf_counter()
    run = run_limited(["sh", "-c", "echo started; sleep 600"], tmp_path, 0.5, None)
    assert run.timed_out and run.stdout == "started\n" and time.perf_counter() - start < 3
    run = run_limited(["no-such-planner"], tmp_path, 10, None)
    assert run.returncode == 127 and "cannot run no-such-planner" in run.stderr


def test_a_stop_event_ends_its_run_alone(tmp_path):
    """run_limited's `stop`, set from another thread, ends that run as its limit would, and
    leaves a run beside it going."""
    import threading

    stop, runs = threading.Event(), {}
    for name, event, seconds in (("stopped", stop, 60), ("other", None, 2)):
        command = (["sh", "-c", f"echo started; sleep {seconds}"], tmp_path, 120, None)
        thread = threading.Thread(target=lambda n=name, e=event, c=command: runs.update({n: run_limited(*c, stop=e)}))
        thread.start()
        runs[f"{name} thread"] = thread
    time.sleep(0.5)
    stop.set()
    runs["stopped thread"].join(30)
    stopped = runs["stopped"]  # long before its own minute or its limit, however loaded the machine
    assert stopped.timed_out and stopped.stdout == "started\n" and stopped.wall < 30, stopped
    runs["other thread"].join(30)
    assert not runs["other"].timed_out and runs["other"].returncode == 0 and runs["other"].wall >= 2


def test_stop_all_ends_a_run_whatever_moment_it_comes():
    """stop_all just as a run starts, in a process that handles SIGTERM itself (a server): the
    run ends at once. Its supervisor inherited that handler and ran it in place of its own where
    the signal came before its handlers were set (9 of 60 runs went on for their full time)."""
    import threading
    from pathlib import Path

    from tgc.backends.planners.runner import stop_all

    me, before = psutil.Process(), signal.signal(signal.SIGTERM, lambda *_: None)
    others = {c.pid for c in me.children()}
    sleeper = (["sleep", "30"], Path("/tmp"), 60, None)
    try:
        for _ in range(40):
            done = []
            run = threading.Thread(target=lambda out=done: out.append(run_limited(*sleeper)))
            run.start()
            while not {c.pid for c in me.children()} - others:
                time.sleep(0)
            stop_all()
            run.join(10)
            assert done and done[0].wall < 10, "a run went on after stop_all"
            deadline = time.monotonic() + 5
            while {c.pid for c in me.children()} - others and time.monotonic() < deadline:
                time.sleep(0.01)  # its supervisor reaped: the next run's is the new child
    finally:
        signal.signal(signal.SIGTERM, before)
