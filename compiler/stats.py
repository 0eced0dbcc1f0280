"""Size statistics of a problem, as in the paper's Fig. 4: objects, initial facts, and the
ground operators and state variables Fast Downward's translator makes of it."""

from __future__ import annotations

import re
import tempfile
from pathlib import Path

from tgc import ir


def problem_stats(domain: ir.Domain, problem: ir.Problem, timeout: float = 600) -> dict[str, int | str]:
    from tgc.backends.pddl import write_pddl
    from tgc.backends.planners.fast_downward import translator
    from tgc.backends.planners.runner import run_limited

    stats: dict[str, int | str] = {"objects": len(problem.objects), "initial facts": len(problem.init)}
    with tempfile.TemporaryDirectory(prefix="tgc-stats-") as tmp:
        work = Path(tmp)
        log = run_limited(translator(*write_pddl(domain, problem, work)), work, timeout, None).stdout
    for key, pattern in (
        ("ground operators", r"Translator operators: (\d+)"),
        ("state variables", r"Translator variables: (\d+)"),
    ):
        found = re.search(pattern, log)
        stats[key] = int(found.group(1)) if found else "n/a"
    return stats
