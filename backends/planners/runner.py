"""Running a planner process under hard limits, never outliving the tgc process that started it.

Each run forks a *supervisor*: a session of its own whose one job is the planner, forked from
it in a process group of its own. Linux's parent-death signal (prctl PR_SET_PDEATHSIG) ties the
two to their parents: when tgc dies by any signal, SIGKILL included, the supervisor gets
SIGTERM and kills the planner's whole group, and the planner gets SIGKILL should its
supervisor go first. The supervisor also keeps the time limit itself (an alarm shortly past
it), so a planner stops at its limit even where nothing above it is left to stop it. Inside,
an address-space limit that the planner's children inherit makes `--memory` a hard cap.
What happened is one of: finished, timeout, memout (the limit was hit), crashed.

The planner is a fork of ours, so work that must count against the planner's limits can run in
it before it becomes the planner: `prepare` (tgc's own translation for Fast Downward) runs in
the child, under the time limit and with the memory cap on top of what the child inherited (a
process that has loaded torch has a large address space), and returns the command to exec,
which gets the cap itself.
"""

from __future__ import annotations

import ctypes
import logging
import math
import os
import resource
import selectors
import signal
import sys
import threading
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

log = logging.getLogger(__name__)

PREPARE_FAILED = 125  # the child's exit code when `prepare` raised (its message is on stderr)
NOT_FOUND = 127
SUPERVISOR_SLACK = 2.0  # seconds past the limit after which the supervisor stops the planner itself
KILL_GRACE = 1.0  # seconds the supervisor has to stop its planner when asked, before SIGKILL
STOP_POLL = 0.05  # seconds between looks at a run's stop event
_PR_SET_PDEATHSIG = 1
# resolved once here, not after a fork in a threaded runner (tgc bench)
_prctl = ctypes.CDLL(None, use_errno=True).prctl if sys.platform.startswith("linux") else None
_ENDING_SIGNALS = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP, signal.SIGALRM)
_running: set[int] = set()  # the supervisors of this process's runs, for stop_all
_forking = threading.RLock()  # a supervisor forked and entered in _running, as one step for stop_all


@dataclass
class Run:
    returncode: int | None
    stdout: str
    stderr: str
    wall: float
    timed_out: bool

    def tail(self, lines: int = 15) -> str:
        text = (self.stderr.strip() or self.stdout.strip()).splitlines()
        return "\n".join(text[-lines:])


def run_limited(
    command: list[str] | Callable[[], tuple[list[str], Path | None]],
    cwd: Path,
    timeout: float | None,
    memory_mb: int | None,
    stop: threading.Event | None = None,
) -> Run:
    """Run `command` (or the (command, stdin file) that `command()` returns in the child) under
    the limits and a supervisor, collecting its output. `stop`, set by another thread, ends the
    run as its time limit would (Run.timed_out)."""
    start = time.perf_counter()
    log.debug(
        "running %s in %s (limit %s s, %s MB)",
        command if isinstance(command, list) else "a prepared command",
        cwd,
        timeout,
        memory_mb,
    )
    out_read, out_write = os.pipe()
    err_read, err_write = os.pipe()
    parent = os.getpid()
    # the ending signals wait until the supervisor has its handlers (else one that came at once
    # would run this process's handler there, and the planner would start regardless), and
    # stop_all waits until the supervisor is in _running (else it would miss one just forked)
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, _ENDING_SIGNALS)
    try:
        with _forking:
            pid = os.fork()
            if pid == 0:  # the supervisor: never returns
                _supervise(command, cwd, timeout, memory_mb, parent, out_write, err_write, (out_read, err_read), mask)
            _running.add(pid)
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
    os.close(out_write)
    os.close(err_write)
    status = None
    try:
        deadline = None if timeout is None else start + timeout
        output, status = _collect(pid, {out_read: bytearray(), err_read: bytearray()}, deadline, stop)
        timed_out = status is not None
        if not timed_out:
            status = _wait(pid, deadline)
        if status is None:  # the pipes closed, but the planner outlived the deadline
            timed_out = True
            status = _stop(pid)
    finally:
        if status is None:  # interrupted (KeyboardInterrupt): the planner goes with us
            _stop(pid)
        _running.discard(pid)
    return Run(
        os.waitstatus_to_exitcode(status),
        output[out_read].decode(errors="replace"),
        output[err_read].decode(errors="replace"),
        time.perf_counter() - start,
        timed_out,
    )


def stop_all() -> None:
    """Stop every run in flight (other threads' too): their run_limited calls return, timed out."""
    with _forking:
        supervisors = list(_running)
    for supervisor in supervisors:
        try:
            os.kill(supervisor, signal.SIGTERM)
        except ProcessLookupError:
            pass


def _die_with_parent(sig: int, parent: int) -> None:
    """Have the kernel send `sig` when the parent goes; exit now if it has gone already."""
    if _prctl is not None:
        _prctl(_PR_SET_PDEATHSIG, sig, 0, 0, 0)
    if os.getppid() != parent:
        os._exit(128 + signal.SIGTERM)


def _supervise(command, cwd: Path, timeout, memory_mb, parent: int, out_write: int, err_write: int, unused, mask):
    """In the forked supervisor: a session of its own, the planner forked in a group of its own,
    its wait status passed on as ours. Its parent's death, a signal or the alarm past the limit
    kill the planner's group."""
    planner = None

    def end(*_):
        if planner:
            _kill_group(planner)
        os.kill(os.getpid(), signal.SIGKILL)  # the wait status of a killed run, as without a supervisor

    try:
        os.setsid()
        for sig in _ENDING_SIGNALS:
            signal.signal(sig, end)
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)  # what came since the fork ends us now
        _die_with_parent(signal.SIGTERM, parent)
        if timeout is not None:
            signal.alarm(math.ceil(timeout + SUPERVISOR_SLACK))
        supervisor = os.getpid()
        planner = os.fork()
        if planner == 0:
            _become(command, cwd, memory_mb, supervisor, out_write, err_write, unused)
        try:  # from both sides, closing the race with the planner's own call
            os.setpgid(planner, planner)
        except OSError:  # it has exec'd (EACCES) or ended already
            pass
        for fd in (out_write, err_write, *unused):
            os.close(fd)
        status = os.waitpid(planner, 0)[1]  # a signal here ends us through `end`
        _kill_group(planner)  # whatever the planner left running in its group
        planner = None
        if os.WIFSIGNALED(status):
            sig = os.WTERMSIG(status)
            signal.signal(sig, signal.SIG_DFL)
            signal.alarm(0)
            os.kill(os.getpid(), sig)
        os._exit(os.waitstatus_to_exitcode(status) if os.WIFEXITED(status) else 128 + os.WTERMSIG(status))
    except BaseException:
        end()


def _become(command, cwd: Path, memory_mb: int | None, supervisor: int, out_write: int, err_write: int, unused):
    """In the forked planner: its group, output to the pipes, limits, `prepare` if any, exec."""
    try:
        os.setpgid(0, 0)
        for sig in _ENDING_SIGNALS:
            signal.signal(sig, signal.SIG_DFL)
        _die_with_parent(signal.SIGKILL, supervisor)
        for fd in unused:
            os.close(fd)
        os.dup2(out_write, 1)
        os.dup2(err_write, 2)
        os.chdir(cwd)
        cap = memory_mb * 1024 * 1024 if memory_mb else None
        stdin = None
        if callable(command):
            if cap:  # `prepare` has the cap beyond the address space forked from us
                inherited = int(Path("/proc/self/statm").read_text().split()[0]) * resource.getpagesize()
                resource.setrlimit(resource.RLIMIT_AS, (inherited + cap, inherited + cap))
            command, stdin = command()
        os.dup2(os.open(stdin if stdin is not None else os.devnull, os.O_RDONLY), 0)
        if cap:
            resource.setrlimit(resource.RLIMIT_AS, (cap, cap))
    except MemoryError:
        os.write(2, b"MemoryError in tgc's translation\n")
        os._exit(PREPARE_FAILED)
    except OSError as failed:  # the planner's input could not be written: a full disk, ulimit -f
        os.write(2, f"cannot write the planner's input in {cwd}: {failed.strerror or failed}\n".encode())
        os._exit(PREPARE_FAILED)
    except BaseException:
        os.write(2, traceback.format_exc().encode())
        os._exit(PREPARE_FAILED)
    try:
        os.execvp(command[0], command)
    except OSError as failed:
        os.write(2, f"cannot run {command[0]}: {failed}\n".encode())
    os._exit(NOT_FOUND)


def _collect(pid: int, buffers: dict[int, bytearray], deadline: float | None, stop) -> tuple[dict, int | None]:
    """Read the child's pipes until both close (None) or the deadline passes or `stop` is set
    (the wait status of the supervisor, stopped then)."""
    selector = selectors.DefaultSelector()
    for fd in buffers:
        selector.register(fd, selectors.EVENT_READ)
    open_fds = set(buffers)
    timed_out = False
    status = None
    try:
        while open_fds:
            left = None if deadline is None else deadline - time.perf_counter()
            if (left is not None and left <= 0) or (stop is not None and stop.is_set()):
                timed_out = True
                break
            if stop is not None:  # looked at again this often
                left = STOP_POLL if left is None else min(left, STOP_POLL)
            for key, _ in selector.select(left):
                chunk = os.read(key.fd, 65536)
                if chunk:
                    buffers[key.fd] += chunk
                else:
                    selector.unregister(key.fd)
                    open_fds.discard(key.fd)
        if timed_out:
            status = _stop(pid)
            for fd in open_fds:  # the killed tree's pipes close: read what it left
                while chunk := os.read(fd, 65536):
                    buffers[fd] += chunk
    finally:
        selector.close()
        for fd in buffers:
            os.close(fd)
    return buffers, status


def _wait(pid: int, deadline: float | None) -> int | None:
    """The child's wait status, or None if it still runs at the deadline."""
    while True:
        done, status = os.waitpid(pid, 0 if deadline is None else os.WNOHANG)
        if done:
            return status
        if time.perf_counter() >= deadline:
            return None
        time.sleep(0.002)


def _stop(supervisor: int) -> int:
    """Ask the supervisor to kill its planner's group (SIGTERM), SIGKILL it past KILL_GRACE
    (the planner then dies by its parent-death signal), and reap it: its wait status."""
    try:
        os.kill(supervisor, signal.SIGTERM)
    except ProcessLookupError:
        pass
    until = time.perf_counter() + KILL_GRACE
    while time.perf_counter() < until:
        done, status = os.waitpid(supervisor, os.WNOHANG)
        if done:
            return status
        time.sleep(0.002)
    _kill_group(supervisor)
    return os.waitpid(supervisor, 0)[1]


def _kill_group(pid: int) -> None:
    """SIGKILL to the process group `pid` leads, and to `pid` should it not lead one yet."""
    for kill in (os.killpg, os.kill):
        try:
            kill(pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
