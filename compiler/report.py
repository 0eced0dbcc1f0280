"""`tgc report`: the paper's Table 1 from a results database (Len., Time, Fail per planner and
suite, the best of each column marked) as Markdown, LaTeX or CSV, and plots; where learned
planners ran, also its Table 3 (%Succ., Len., %Used, Time, #Replan).

Len. and Time are means over the solved jobs (Time: the planner's seconds; Table 3: the whole
job's wall seconds, as the paper's), Fail the share of jobs not solved, %Used the mean share of
objects the last attempt planned on, #Replan the planner calls beyond the first, summed; a
planner run with SCRUB is its own row (`planner +scrub`).
"""

from __future__ import annotations

import csv
import io
import sqlite3
import statistics
from dataclasses import dataclass
from pathlib import Path

from tgc.errors import TgcError


@dataclass(frozen=True)
class Cell:
    length: float | None
    time: float | None
    fail: float
    jobs: int


def read_rows(db_path: str | Path) -> list[dict]:
    if not Path(db_path).is_file():
        raise TgcError(f"no results database at {db_path}", hint="run `tgc bench ... --db FILE` first")
    try:
        with sqlite3.connect(db_path) as db:
            db.row_factory = sqlite3.Row
            return [dict(r) for r in db.execute("SELECT * FROM results ORDER BY suite, planner, scrub, problem")]
    except sqlite3.DatabaseError as error:
        raise TgcError(f"{db_path}: not a tgc results database ({error})") from None


def label(row: dict) -> str:
    return row["planner"] + (" +scrub" if row["scrub"] else "")


def cells(rows: list[dict]) -> tuple[list[str], list[str], dict[tuple[str, str], Cell]]:
    planners = sorted({label(r) for r in rows})
    suites = sorted({r["suite"] for r in rows})
    table = {}
    for p in planners:
        for s in suites:
            jobs = [r for r in rows if label(r) == p and r["suite"] == s]
            if not jobs:
                continue
            solved = [r for r in jobs if r["status"] == "solved"]
            table[(p, s)] = Cell(
                statistics.mean(r["length"] for r in solved) if solved else None,
                statistics.mean(r["planner_seconds"] for r in solved) if solved else None,
                1 - len(solved) / len(jobs),
                len(jobs),
            )
    return planners, suites, table


def _best(table: dict, suite: str, attribute: str):
    values = [getattr(c, attribute) for (_, s), c in table.items() if s == suite and getattr(c, attribute) is not None]
    return min(values) if values else None


def render(rows: list[dict], fmt: str) -> str:
    planners, suites, table = cells(rows)
    if fmt == "csv":
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["suite", "planner", "jobs", "length", "time", "fail"])
        for (p, s), c in sorted(table.items(), key=lambda item: (item[0][1], item[0][0])):
            writer.writerow([s, p, c.jobs, _number(c.length), _number(c.time), f"{c.fail:.2f}"])
        return out.getvalue()
    mark = (lambda text: f"**{text}**") if fmt == "md" else (lambda text: f"\\textbf{{{text}}}")
    lines = []
    header = ["Planner"] + [f"{s} {m}" for s in suites for m in ("Len.", "Time", "Fail")]
    for p in planners:
        row = [p]
        for s in suites:
            c = table.get((p, s))
            for attribute in ("length", "time", "fail"):
                value = getattr(c, attribute) if c else None
                text = "-" if value is None else f"{value:.2f}"
                best = value is not None and value == _best(table, s, attribute)
                row.append(mark(text) if best else text)
        lines.append(row)
    if fmt == "md":
        return "\n".join("| " + " | ".join(r) + " |" for r in [header, ["---"] * len(header), *lines]) + "\n"
    body = [" & ".join(r) + r" \\" for r in lines]
    spec = "l" + "rrr" * len(suites)
    multi = " & ".join(f"\\multicolumn{{3}}{{c}}{{{s}}}" for s in suites)
    return (
        "\n".join(
            [
                f"\\begin{{tabular}}{{{spec}}}",
                "\\toprule",
                f" & {multi} \\\\",
                "Planner & " + " & ".join(["Len. & Time & Fail"] * len(suites)) + r" \\",
                "\\midrule",
                *body,
                "\\bottomrule",
                "\\end{tabular}",
            ]
        ).replace("_", "\\_")
        + "\n"
    )


def learned_table(rows: list[dict]) -> str:
    """Table 3 in Markdown for the jobs of learned planners (those with replanning steps)."""
    learned = [r for r in rows if r.get("replanning_steps") is not None]
    if not learned:
        return ""
    suites = sorted({r["suite"] for r in learned})
    header = ["Planner"] + [f"{s} {m}" for s in suites for m in ("%Succ.", "Len.", "%Used", "Time", "#Replan")]
    lines = [header, ["---"] * len(header)]
    for p in sorted({label(r) for r in learned}):
        row = [p]
        for s in suites:
            jobs = [r for r in learned if label(r) == p and r["suite"] == s]
            solved = [r for r in jobs if r["status"] == "solved"]
            if not jobs:
                row += ["-"] * 5
                continue
            mean = lambda values: f"{statistics.mean(values):.2f}" if values else "-"
            row += [
                f"{len(solved) / len(jobs):.2f}",
                mean([r["length"] for r in solved]),
                mean([r["objects_used"] / r["objects_total"] for r in solved if r["objects_total"]]),
                mean([r["wall_seconds"] for r in solved]),
                str(sum(max(r["replanning_steps"] - 1, 0) for r in jobs)),
            ]
        lines.append(row)
    return "\n".join("| " + " | ".join(r) + " |" for r in lines) + "\n"


def _number(value: float | None) -> str:
    return "" if value is None else f"{value:.3f}"


def plot(rows: list[dict], out: str | Path) -> None:
    """Three panels: time against plan length per planner, failure rate per planner and suite,
    and the share of objects SCRUB kept per suite."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise TgcError("--plot needs matplotlib", hint="pip install 'tgc[draw]'") from None
    planners, suites, table = cells(rows)
    figure, (scatter, bars, kept) = plt.subplots(1, 3, figsize=(18, 5))
    for p in planners:
        solved = [r for r in rows if label(r) == p and r["status"] == "solved"]
        scatter.scatter([r["length"] for r in solved], [r["planner_seconds"] for r in solved], label=p, s=12)
    scatter.set(xlabel="plan length", ylabel="planner time (s)", yscale="log", title="time against plan length")
    scatter.legend(fontsize=7)
    width = 0.8 / max(len(planners), 1)
    for i, p in enumerate(planners):
        xs = [j + i * width for j in range(len(suites))]
        bars.bar(xs, [table[(p, s)].fail if (p, s) in table else 0 for s in suites], width, label=p)
    bars.set_xticks([j + 0.4 - width / 2 for j in range(len(suites))], suites, rotation=30, ha="right", fontsize=7)
    bars.set(ylabel="failure rate", ylim=(0, 1), title="failures per planner and suite")
    scrubbed = [r for r in rows if r["scrub"] and r["objects_total"]]
    shares = [[r["objects_kept"] / r["objects_total"] for r in scrubbed if r["suite"] == s] for s in suites]
    kept.boxplot([x or [0] for x in shares], tick_labels=suites)
    kept.tick_params(axis="x", rotation=30, labelsize=7)
    kept.set(ylabel="objects kept / total", ylim=(0, 1), title="objects SCRUB kept")
    figure.tight_layout()
    figure.savefig(out, dpi=120)
    plt.close(figure)
