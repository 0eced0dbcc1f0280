"""Running a planner process under hard limits.

The planner runs in a session of its own, so at the timeout its whole process tree is killed
(os.killpg), and with an address-space limit that its children inherit, so `--memory` is a
hard cap. What happened is one of: finished, timeout, memout (the limit was hit), crashed.

The process is a fork of ours, so work that must count against the planner's limits can run in
it before it becomes the planner: `prepare` (tgc's own translation for Fast Downward) runs in
the child, under the time limit and with the memory cap on top of what the child inherited (a
process that has loaded torch has a large address space), and returns the command to exec,
which gets the cap itself.
"""

from __future__ import annotations

import os
import resource
import selectors
import signal
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

PREPARE_FAILED = 125  # the child's exit code when `prepare` raised (its message is on stderr)
NOT_FOUND = 127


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
) -> Run:
    """Run `command` (or the (command, stdin file) that `command()` returns in the child) in its
    own session under the limits, collecting its output."""
    start = time.perf_counter()
    out_read, out_write = os.pipe()
    err_read, err_write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: never returns
        _become(command, cwd, memory_mb, out_write, err_write, (out_read, err_read))
    os.close(out_write)
    os.close(err_write)
    deadline = None if timeout is None else start + timeout
    output, timed_out = _collect(pid, {out_read: bytearray(), err_read: bytearray()}, deadline)
    status = _wait(pid, deadline) if not timed_out else None
    if status is None:
        timed_out = True
        _kill(pid)
        status = os.waitpid(pid, 0)[1]
    return Run(
        os.waitstatus_to_exitcode(status),
        output[out_read].decode(errors="replace"),
        output[err_read].decode(errors="replace"),
        time.perf_counter() - start,
        timed_out,
    )


def _become(command, cwd: Path, memory_mb: int | None, out_write: int, err_write: int, unused: tuple[int, int]):
    """In the forked child: its session, output to the pipes, limits, `prepare` if any, exec."""
    try:
        os.setsid()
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
    except BaseException:
        os.write(2, traceback.format_exc().encode())
        os._exit(PREPARE_FAILED)
    try:
        os.execvp(command[0], command)
    except OSError as failed:
        os.write(2, f"cannot run {command[0]}: {failed}\n".encode())
    os._exit(NOT_FOUND)


def _collect(pid: int, buffers: dict[int, bytearray], deadline: float | None) -> tuple[dict[int, bytearray], bool]:
    """Read the child's pipes until both close (False) or the deadline passes (True)."""
    selector = selectors.DefaultSelector()
    for fd in buffers:
        selector.register(fd, selectors.EVENT_READ)
    open_fds = set(buffers)
    timed_out = False
    while open_fds:
        left = None if deadline is None else deadline - time.perf_counter()
        if left is not None and left <= 0:
            timed_out = True
            break
        for key, _ in selector.select(left):
            chunk = os.read(key.fd, 65536)
            if chunk:
                buffers[key.fd] += chunk
            else:
                selector.unregister(key.fd)
                open_fds.discard(key.fd)
    if timed_out:
        _kill(pid)
        for fd in open_fds:  # the killed tree's pipes close: read what it left
            while chunk := os.read(fd, 65536):
                buffers[fd] += chunk
    selector.close()
    for fd in buffers:
        os.close(fd)
    return buffers, timed_out


def _wait(pid: int, deadline: float | None) -> int | None:
    """The child's wait status, or None if it still runs at the deadline."""
    while True:
        done, status = os.waitpid(pid, 0 if deadline is None else os.WNOHANG)
        if done:
            return status
        if time.perf_counter() >= deadline:
            return None
        time.sleep(0.002)


def _kill(pid: int) -> None:
    """The child's session, and the child itself should it not have made its session yet."""
    for kill in (os.killpg, os.kill):
        try:
            kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
