"""`tgc report`: the paper's Table 1 from a results database (Len., Time, Fail per planner and
suite, the best of each column marked) as Markdown, LaTeX or CSV, and plots; where learned
planners ran, also its Table 3 (%Succ., Len., %Used, Time, #Replan).

Len. and Time are means over the solved jobs (Time: the planner's seconds; Table 3: the whole
job's wall seconds, as the paper's), Fail the share of jobs not solved, %Used the mean share of
objects the last attempt planned on, #Replan the planner calls beyond the first, summed; a
planner run with SCRUB is its own row (`planner +scrub`). Where `tgc bench --bound` found lower
bounds, Gap is the mean of (cost - bound) / bound over the solved jobs, each against the best
bound of its problem.
"""

from __future__ import annotations

import csv
import io
import json
import sqlite3
import statistics
from dataclasses import dataclass
from pathlib import Path

from tgc.errors import TgcError, warn


@dataclass(frozen=True)
class Cell:
    length: float | None
    time: float | None
    fail: float
    jobs: int
    gap: float | None = None  # the mean gap of the solved jobs' costs to their problems' best lower bounds


def best_bounds(rows: list[dict]) -> dict[tuple, int]:
    """Each problem's best lower bound on its optimal cost (`bench --bound`), the largest any of
    its rows found: every one is sound, so the largest is too, and every planner's plan of the
    problem is measured against the same number."""
    best: dict[tuple, int] = {}
    for r in rows:
        bound = r.get("lower_bound")
        if isinstance(bound, int) and not isinstance(bound, bool):
            key = _problem(r)
            best[key] = max(best.get(key, bound), bound)
    return best


def _problem(row: dict) -> tuple:
    return row["suite"], row.get("problem_hash") or row["problem"]


def _gap(row: dict, bounds: dict[tuple, int]) -> float | None:
    from tgc.bounds import gap

    cost = row.get("cost") if row.get("cost") is not None else row.get("length")
    return gap(cost, bounds.get(_problem(row)))


def read_rows(db_path: str | Path) -> list[dict]:
    """The database's rows, named apart: suites and planners as `tgc report` shows them."""
    if not Path(db_path).is_file():
        raise TgcError(f"no results database at {db_path}", hint="run `tgc bench ... --db FILE` first")
    try:
        with sqlite3.connect(f"file:{Path(db_path).resolve()}?mode=ro", uri=True) as db:  # report writes nothing
            db.row_factory = sqlite3.Row
            rows = [dict(r) for r in db.execute("SELECT * FROM results ORDER BY suite, planner, scrub, problem")]
    except sqlite3.DatabaseError as error:
        raise TgcError(f"{db_path}: not a tgc results database ({error})") from None
    return named_apart(_typed(rows, db_path))


def _typed(rows: list[dict], db_path) -> list[dict]:
    """Rows whose values have the types a table needs: a hand-edited or foreign database's
    (a text length, a planner name stored as bytes, NULL seconds) become text, or no value
    where a number was meant; a warning says how many."""
    from tgc.bench import COLUMNS

    text = {name for name, kind in COLUMNS.items() if kind.startswith("TEXT")}
    wrong = 0
    for r in rows:
        for key, value in r.items():
            if key in text or key not in COLUMNS:
                if value is not None and not isinstance(value, str):
                    wrong += 1
                    r[key] = value.decode("utf-8", "replace") if isinstance(value, bytes) else str(value)
            elif value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))):
                wrong += 1
                r[key] = None
        for key in ("suite", "problem", "planner", "status"):
            if r.get(key) is None:
                wrong += 1
                r[key] = "?"
    if wrong:
        warn(f"{wrong} value(s) of the wrong type in {db_path} were left out of the tables", where=str(db_path))
    return rows


def named_apart(rows: list[dict]) -> list[dict]:
    """Rows whose names say what they are of: two suites of one name with other problems (a
    sampler's other parameters, another seed) become `NAME#ID` (the suite's digest, first six),
    and one planner run under other limits or another tgc `NAME (timeout 2 s)`; so no table
    cell averages rows of different problems or set-ups."""
    ids: dict[str, set] = {}
    for r in rows:
        ids.setdefault(r["suite"], set()).add(r.get("suite_id") or "older")
    configs: dict[tuple, set] = {}
    for r in rows:
        configs.setdefault((r["suite"], r.get("suite_id"), r["planner"]), set()).add(r.get("config") or "{}")
    out = []
    for r in rows:
        differing = configs[(r["suite"], r.get("suite_id"), r["planner"])]
        r = dict(r)
        if len(ids[r["suite"]]) > 1:
            r["suite"] = f"{r['suite']}#{(r.get('suite_id') or 'older')[:6]}"
        if len(differing) > 1:
            r["planner"] += f" ({_difference(json.loads(r.get('config') or '{}'), [json.loads(c) for c in differing])})"
        out.append(r)
    return out


CONFIG_WORDS = {
    "timeout": ("timeout", " s"),
    "memory_mb": ("memory", " MB"),
    "budget": ("budget", " s"),
    "bound": ("bound", " s"),
}


def _difference(config: dict, all_configs: list[dict]) -> str:
    """What of `config` sets it apart from the others: 'timeout 2 s', 'tgc 0.1.0'."""
    said = []
    for key in sorted({k for c in all_configs for k in c}):
        if len({json.dumps(c.get(key)) for c in all_configs}) > 1:
            word, unit = CONFIG_WORDS.get(key, (key.replace("tgc_version", "tgc"), ""))
            value = config.get(key)
            said.append(
                f"{word} {'none' if value is None else f'{value:g}' if isinstance(value, float) else value}"
                + ("" if value is None else unit)
            )
    return ", ".join(said) or "an older tgc"


def label(row: dict) -> str:
    return row["planner"] + (" +scrub" if row["scrub"] else "")


def cells(rows: list[dict]) -> tuple[list[str], list[str], dict[tuple[str, str], Cell]]:
    planners = sorted({label(r) for r in rows})
    suites = sorted({r["suite"] for r in rows})
    bounds = best_bounds(rows)
    table = {}
    for p in planners:
        for s in suites:
            jobs = [r for r in rows if label(r) == p and r["suite"] == s]
            if not jobs:
                continue
            solved = [r for r in jobs if r["status"] == "solved"]
            table[(p, s)] = Cell(
                _mean(r["length"] for r in solved),
                _mean(r["planner_seconds"] for r in solved),
                1 - len(solved) / len(jobs),
                len(jobs),
                _mean(_gap(r, bounds) for r in solved),
            )
    return planners, suites, table


def _attributes(table: dict) -> tuple[str, ...]:
    """The table's columns per suite: Len., Time, Fail, and Gap where some job has a bound."""
    return ("length", "time", "fail") + (("gap",) if any(c.gap is not None for c in table.values()) else ())


HEADINGS = {"length": "Len.", "time": "Time", "fail": "Fail", "gap": "Gap %"}
SHOWN = {"gap": 100}  # the tables show the gap in per cent (--json and CSV: the share)


def _mean(values) -> float | None:
    """The mean of the numbers among `values` (a row an older tgc or a hand left without one
    has none to give), None where there are none."""
    numbers = [v for v in values if isinstance(v, (int, float)) and not isinstance(v, bool)]
    return statistics.mean(numbers) if numbers else None


def _best(table: dict, suite: str, attribute: str):
    values = [getattr(c, attribute) for (_, s), c in table.items() if s == suite and getattr(c, attribute) is not None]
    return min(values) if values else None


def render(rows: list[dict], fmt: str) -> str:
    planners, suites, table = cells(rows)
    attributes = _attributes(table)
    if fmt == "csv":
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["suite", "planner", "jobs", *attributes])
        for (p, s), c in sorted(table.items(), key=lambda item: (item[0][1], item[0][0])):
            gap = [_number(c.gap)] if "gap" in attributes else []
            writer.writerow([s, p, c.jobs, _number(c.length), _number(c.time), f"{c.fail:.2f}", *gap])
        return out.getvalue()
    mark = (lambda text: f"**{text}**") if fmt == "md" else (lambda text: f"\\textbf{{{text}}}")
    lines = []
    header = ["Planner"] + [f"{s} {HEADINGS[a]}" for s in suites for a in attributes]
    for p in planners:
        row = [p]
        for s in suites:
            c = table.get((p, s))
            for attribute in attributes:
                value = getattr(c, attribute) if c else None
                text = "-" if value is None else f"{value * SHOWN.get(attribute, 1):.2f}"
                best = value is not None and value == _best(table, s, attribute)
                row.append(mark(text) if best else text)
        lines.append(row)
    if fmt == "md":
        escaped = [[c.replace("|", "\\|") for c in r] for r in [header, ["---"] * len(header), *lines]]
        return "\n".join("| " + " | ".join(r) + " |" for r in escaped) + "\n"
    body = [" & ".join([latex(r[0]), *r[1:]]) + r" \\" for r in lines]
    spec = "l" + "r" * len(attributes) * len(suites)
    multi = " & ".join(f"\\multicolumn{{{len(attributes)}}}{{c}}{{{latex(s)}}}" for s in suites)
    return (
        "\n".join(
            [
                f"\\begin{{tabular}}{{{spec}}}",
                "\\toprule",
                f" & {multi} \\\\",
                "Planner & " + " & ".join([" & ".join(latex(HEADINGS[a]) for a in attributes)] * len(suites)) + r" \\",
                "\\midrule",
                *body,
                "\\bottomrule",
                "\\end{tabular}",
            ]
        )
        + "\n"
    )


LATEX_SPECIAL = {c: "\\" + c for c in "&%$#_{}"} | {"\\": r"\textbackslash{}", "~": r"\textasciitilde{}", "^": r"\^{}"}


def latex(text: str) -> str:
    """`text` (a planner's or suite's name) as LaTeX prints it: its special characters escaped."""
    return "".join(LATEX_SPECIAL.get(c, c) for c in text)


def failures(rows: list[dict]) -> list[dict]:
    """The jobs that did not solve, with what ended them (the message's first line)."""
    return [
        {
            "suite": r["suite"],
            "problem": r["problem"],
            "planner": label(r),
            "status": r["status"],
            "message": next((line for line in (r.get("message") or "").splitlines() if line.strip()), ""),
        }
        for r in rows
        if r["status"] != "solved"
    ]


def render_failures(failed: list[dict], fmt: str) -> str:
    """The failures as a table in `fmt` (md, latex, csv)."""
    header = ["suite", "problem", "planner", "status", "message"]
    if fmt == "csv":
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(header)
        writer.writerows([f[k] for k in header] for f in failed)
        return out.getvalue()
    if fmt == "latex":
        body = [" & ".join(latex(f[k]) for k in header) + r" \\" for f in failed]
        return (
            "\n".join([r"\begin{tabular}{lllll}", " & ".join(header) + r" \\", r"\midrule", *body, r"\end{tabular}"])
            + "\n"
        )
    rows = [header, ["---"] * len(header), *([f[k].replace("|", "\\|") for k in header] for f in failed)]
    return "\n".join("| " + " | ".join(r) + " |" for r in rows) + "\n"


def as_json(rows: list[dict]) -> dict:
    """`tgc report --json`: every cell of the table, and the failures."""
    _, _, table = cells(rows)
    return {
        "table": [
            {"suite": s, "planner": p, "jobs": c.jobs, "length": c.length, "time": c.time, "fail": c.fail, "gap": c.gap}
            for (p, s), c in sorted(table.items(), key=lambda item: (item[0][1], item[0][0]))
        ],
        "failures": failures(rows),
    }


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


def plot(rows: list[dict], out: str | Path, compare: tuple[str, str] | None = None) -> list[str]:
    """The panels the results have something for, in one figure: coverage against time (a
    cactus plot), time against plan length, failures per planner and suite, two planners per
    problem (time and length; those of `compare`, else the two that share the most problems) and
    the share of objects SCRUB kept. Their titles, in order."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise TgcError("--plot needs matplotlib", hint="pip install 'tgc[draw]'") from None
    planners, suites, table = cells(rows)
    solved = {p: [r for r in rows if label(r) == p and r["status"] == "solved"] for p in planners}
    panels = [_cactus, _time_and_length, _failures]
    pair = _pair(rows, planners, compare)
    if pair:
        panels += [_versus_time, _versus_length]
    if any(r["scrub"] and r["objects_total"] for r in rows):
        panels.append(_scrub_kept)
    columns = min(3, len(panels))
    lines = -(-len(panels) // columns)
    figure, axes = plt.subplots(lines, columns, figsize=(6 * columns, 5 * lines), squeeze=False)
    titles = []
    for ax, panel in zip(axes.flat, panels):
        titles.append(panel(ax, rows=rows, planners=planners, suites=suites, table=table, solved=solved, pair=pair))
    for ax in list(axes.flat)[len(panels) :]:
        ax.set_visible(False)
    figure.tight_layout()
    save_figure(figure, out, dpi=120)
    plt.close(figure)
    return titles


def save_figure(figure, out: str | Path, **options) -> None:
    """A matplotlib figure written all or none (tgc.files), in the format `out`'s suffix names."""
    from tgc.files import write_files

    out = Path(out)
    buffer = io.BytesIO()
    figure.savefig(buffer, format=out.suffix[1:] or "png", **options)
    write_files(out.parent, {out.name: buffer.getvalue()})


def _legend(ax) -> None:
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)


def _seconds(axis, seconds: list[float]) -> None:
    """A log axis of seconds labelled as plain numbers (0.03, 0.5, 20), as many as fit:
    matplotlib's own labels are powers of ten, crowded where the range is under a decade."""
    import math

    from matplotlib import ticker

    positive = [s for s in seconds if s > 0]
    decades = math.log10(max(positive) / min(positive)) if positive else 0.0
    subs = range(1, 10) if decades <= 1 else (1, 2, 5) if decades <= 2 else (1, 3) if decades <= 4 else (1,)
    axis.set_major_locator(ticker.LogLocator(subs=[float(k) for k in subs]))
    axis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(ticker.NullFormatter())


def _cactus(ax, planners, solved, **_) -> str:
    for p in planners:
        times = sorted(r["planner_seconds"] for r in solved[p])
        if times:
            ax.plot(times, range(1, len(times) + 1), drawstyle="steps-post", marker=".", label=p)
    ax.set(xscale="log", xlabel="planner time (s)", ylabel="problems solved within it", title="coverage against time")
    _seconds(ax.xaxis, [r["planner_seconds"] for p in planners for r in solved[p]])
    ax.set_ylim(bottom=0)
    ax.yaxis.get_major_locator().set_params(integer=True)
    _legend(ax)
    return ax.get_title()


def _time_and_length(ax, planners, solved, **_) -> str:
    for p in planners:
        if solved[p]:
            ax.scatter([r["length"] for r in solved[p]], [r["planner_seconds"] for r in solved[p]], label=p, s=12)
    ax.set(xlabel="plan length", ylabel="planner time (s)", yscale="log", title="time against plan length")
    _seconds(ax.yaxis, [r["planner_seconds"] for p in planners for r in solved[p]])
    _legend(ax)
    return ax.get_title()


def _failures(ax, planners, suites, table, **_) -> str:
    """Bars of the failure rate; a rate of 0 is written on the axis, a pair that never ran has
    no bar and says so."""
    width = 0.8 / max(len(planners), 1)
    for i, p in enumerate(planners):
        xs = [j + i * width for j, s in enumerate(suites) if (p, s) in table]
        rates = [table[(p, s)].fail for s in suites if (p, s) in table]
        bars = ax.bar(xs, rates, width, label=p)
        for x, rate, bar in zip(xs, rates, bars):
            if rate == 0:
                ax.text(x, 0.01, "0", ha="center", va="bottom", fontsize=7, color=bar.get_facecolor())
        for j, s in enumerate(suites):
            if (p, s) not in table:
                ax.text(j + i * width, 0.01, "n/a", ha="center", va="bottom", fontsize=6, rotation=90, color="grey")
    ax.set_xticks([j + 0.4 - width / 2 for j in range(len(suites))], suites, rotation=30, ha="right", fontsize=7)
    ax.set(ylabel="failure rate", ylim=(0, 1), title="failures per planner and suite")
    _legend(ax)
    return ax.get_title()


def _pair(rows: list[dict], planners: list[str], compare: tuple[str, str] | None) -> tuple[str, str] | None:
    """The two planners to compare per problem: `compare`, else the two that ran the most
    problems in common (None where fewer than two planners share one)."""
    if compare is not None:
        for name in compare:
            if name not in planners:
                from tgc.errors import did_you_mean

                raise TgcError(f"--compare: no planner '{name}' in the results", hint=did_you_mean(name, planners))
        return compare
    problems = {p: {(r["suite"], r["problem"]) for r in rows if label(r) == p} for p in planners}
    pairs = [(len(problems[a] & problems[b]), a, b) for i, a in enumerate(planners) for b in planners[i + 1 :]]
    shared, a, b = max(pairs, default=(0, None, None))
    return (a, b) if shared else None


def _per_problem(rows: list[dict], pair: tuple[str, str]) -> list[tuple[dict, dict]]:
    by = {p: {(r["suite"], r["problem"]): r for r in rows if label(r) == p} for p in pair}
    return [(by[pair[0]][key], by[pair[1]][key]) for key in sorted(by[pair[0]].keys() & by[pair[1]].keys())]


def _versus_time(ax, rows, pair, **_) -> str:
    """Time of one planner against the other's per problem, log-log; a problem one did not
    solve sits on the 'not solved' line above every time."""
    both = _per_problem(rows, pair)
    times = [r["planner_seconds"] for a, b in both for r in (a, b) if r["status"] == "solved"] or [1.0]
    low, ceiling = min(times) / 2, max(times) * 4
    time = lambda r: r["planner_seconds"] if r["status"] == "solved" else ceiling
    ax.scatter([time(a) for a, _ in both], [time(b) for _, b in both], s=14)
    ax.plot([low, ceiling], [low, ceiling], color="grey", linewidth=0.8)
    for line in (ax.axhline, ax.axvline):
        line(ceiling, color="red", linewidth=0.6, linestyle="--")
    ax.text(low, ceiling, "not solved", color="red", fontsize=7, va="bottom")
    ax.set(xscale="log", yscale="log", xlabel=f"{pair[0]}: time (s)", ylabel=f"{pair[1]}: time (s)")
    _seconds(ax.xaxis, [low, ceiling])
    _seconds(ax.yaxis, [low, ceiling])
    ax.set(title="time per problem")
    return ax.get_title()


def _versus_length(ax, rows, pair, **_) -> str:
    both = [(a, b) for a, b in _per_problem(rows, pair) if a["status"] == b["status"] == "solved"]
    xs, ys = [a["length"] for a, _ in both], [b["length"] for _, b in both]
    ax.scatter(xs, ys, s=14)
    if both:
        top = max(xs + ys) * 1.05
        ax.plot([0, top], [0, top], color="grey", linewidth=0.8)
    else:
        ax.text(0.5, 0.5, "no problem both solved", ha="center", va="center", transform=ax.transAxes, color="grey")
    ax.set(xlabel=f"{pair[0]}: plan length", ylabel=f"{pair[1]}: plan length", title="plan length per problem")
    return ax.get_title()


def _scrub_kept(ax, rows, suites, **_) -> str:
    shares = {
        s: [
            r["objects_kept"] / r["objects_total"]
            for r in rows
            if r["scrub"] and r["objects_total"] and r["suite"] == s
        ]
        for s in suites
    }
    shown = [s for s in suites if shares[s]]
    ax.boxplot([shares[s] for s in shown], tick_labels=shown)
    ax.tick_params(axis="x", rotation=30, labelsize=7)
    ax.set(ylabel="objects kept / total", ylim=(0, 1), title="objects SCRUB kept")
    return ax.get_title()
