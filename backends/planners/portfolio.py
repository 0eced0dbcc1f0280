"""Planners side by side under one limit: a process each, so every core searches.

Each member runs on the same problem in a folder of its own (handed IR or PDDL, with or without
costs, as it takes them); at the limit an anytime member's best plan counts. The portfolio's
plan is the cheapest (else shortest) its members found, checked on the problem it was handed;
a member's proof that there is no plan stops the others at once (an incomplete member may
search to its limit where there is none: bfws on lifted problems without a plan).
"""

from __future__ import annotations

import dataclasses
import threading
from pathlib import Path

from tgc.backends.planners.base import Planner, Result

# the portfolio's status where no member has a plan: the first of these any member has
ORDER = ("solved", "unsolvable", "memout", "timeout", "invalid", "error")


class Portfolio(Planner):
    translates_ir = True  # each member is handed what it takes
    cost_aware = True  # each member's own rule applies to it
    optimal = False
    anytime = True  # it runs to its limit

    def __init__(self, name: str, members: tuple[str, ...]):
        self.name, self.members = name, members
        self.engine = "side by side: " + ", ".join(members)

    def engines(self) -> list[Planner]:
        from tgc.backends.planners import PLANNERS

        return [PLANNERS[m] for m in self.members if PLANNERS[m].unavailable() is None]

    def unavailable(self) -> str | None:
        return None if self.engines() else f"none of {', '.join(self.members)} runs here"

    def solve_ir(self, domain, problem, workdir: Path, timeout: float | None, memory_mb: int | None) -> Result:
        from tgc.attempt import run_engine
        from tgc.backends.planners.runner import stop_all
        from tgc.errors import Source, TgcError
        from tgc.validate import parse_plan, validate_plan

        results: dict[str, Result] = {}

        def run(member: Planner) -> None:
            folder = workdir / member.name
            folder.mkdir()
            try:
                result, _, handed = run_engine(member, domain, problem, folder, timeout, memory_mb)
                if result.plan is not None and (handed.compiled or handed.objects):  # in the problem's own names
                    steps = handed.restore(parse_plan(Source(member.name, result.plan)))
                    result = dataclasses.replace(result, plan="".join(f"{s}\n" for s in steps))
                results[member.name] = result
            except TgcError as refused:  # an optimal member refusing costs, say
                results[member.name] = Result("error", None, 0.0, message=str(refused))
            if results[member.name].status == "unsolvable":
                stop_all()  # the others' runs return now, timed out

        threads = [threading.Thread(target=run, args=(m,), daemon=True) for m in self.engines()]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        found = []
        for name, result in results.items():
            if result.plan is not None:
                verdict = validate_plan(domain, problem, parse_plan(Source(name, result.plan)))
                if verdict:
                    found.append((verdict.cost, name))
        notes = [f"{n}: {r.status}" for n, r in results.items()]
        wall = max((r.wall for r in results.values()), default=0.0)
        if found:
            cost, name = min(found)
            best = results[name]
            return Result("solved", best.plan, wall, best.expansions, f"plan of {name}; " + ", ".join(notes))
        statuses = ["invalid" if r.status == "solved" else r.status for r in results.values()]  # none checked out
        status = min(statuses, key=ORDER.index, default="error")
        message = "; ".join(f"{n}: {r.message}" for n, r in results.items() if r.message)
        return Result(status, None, wall, None, message or ", ".join(notes))
