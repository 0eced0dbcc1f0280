"""Running a planner process under hard limits.

The planner runs in a session of its own, so at the timeout its whole process tree is killed
(os.killpg), and with an address-space limit that its children inherit, so `--memory` is a
hard cap. What happened is one of: finished, timeout, memout (the limit was hit), crashed.
"""

from __future__ import annotations

import os
import resource
import signal
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path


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


def run_limited(command: list[str], cwd: Path, timeout: float | None, memory_mb: int | None) -> Run:
    def limit():  # in the child, before exec
        os.setsid()
        if memory_mb:
            cap = memory_mb * 1024 * 1024
            resource.setrlimit(resource.RLIMIT_AS, (cap, cap))

    start = time.perf_counter()
    process = subprocess.Popen(
        command, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=limit
    )
    try:
        out, err = process.communicate(timeout=timeout)
        timed_out = False
    except subprocess.TimeoutExpired:
        try:
            os.killpg(process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        out, err = process.communicate()
        timed_out = True
    return Run(process.returncode, out, err, time.perf_counter() - start, timed_out)
