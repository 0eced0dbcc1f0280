"""`tgc bench`: run planners over suites, every job in its own process under hard limits, with
results in SQLite.

A job is a problem, a planner and how it runs: its row is keyed by a digest of everything that
decides the result (the problem file's content, the domain's, the planner and its options,
SCRUB, the limits, the budget, the model's content and tgc's version), so a suite sampled with
other parameters, another seed, or a run with other limits is a new job, never a row reused for
it; `--reuse` takes a finished row of the same problem, domain, planner and SCRUB whatever its
limits. Each runs as `tgc plan ... --json` in a child process of its own (the planner a
grandchild with tgc's limits), so a crash, a hang or a leak takes nothing else down. Only the
runner writes the database, one committed row per finished job: running the same command again
skips finished jobs, and a runner killed at any moment loses no finished row and duplicates none.
Jobs run on a local pool, or on a Dask cluster (`--cluster tcp://HOST:PORT`, or `local:N` for a
LocalCluster) whose workers run the same function.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import platform
import signal
import sqlite3
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from tgc import __version__
from tgc.backends.planners.runner import run_limited, stop_all
from tgc.errors import TgcError, read_source
from tgc.limits import read_json
from tgc.progress import progress_bar

SATISFICING_TIMEOUT, OPTIMAL_TIMEOUT = 30.0, 600.0  # the paper's limits
GRACE = 60.0  # beyond the planner's limit, for compiling, SCRUB and validation

COLUMNS = {
    "job_id": "TEXT NOT NULL",  # the digest of what decides the result
    "reuse_id": "TEXT",  # the digest of the problem, domain, planner and SCRUB alone (--reuse)
    "suite_id": "TEXT",  # the digest of the suite's domain and every problem's content
    "problem_hash": "TEXT",
    "config": "TEXT",  # JSON: the limits, budget, model, domain and tgc version the job ran with
    "suite": "TEXT NOT NULL",
    "problem": "TEXT NOT NULL",
    "planner": "TEXT NOT NULL",
    "scrub": "INTEGER NOT NULL",
    "status": "TEXT NOT NULL",
    "length": "INTEGER",
    "wall_seconds": "REAL",
    "compile_seconds": "REAL",
    "planner_seconds": "REAL",
    "validate_seconds": "REAL",
    "expansions": "INTEGER",
    "objects_kept": "INTEGER",
    "objects_total": "INTEGER",
    "validated": "INTEGER NOT NULL",
    "replanning_steps": "INTEGER",
    "objects_used": "INTEGER",
    "message": "TEXT",
    "cost": "INTEGER",  # the plan's cost where the problem is judged by cost, else its length
    "lower_bound": "INTEGER",  # with --bound: a lower bound on the problem's optimal cost (tgc.bounds)
    "lower_bound_optimum": "INTEGER",  # 1: that bound is the optimum
    "lower_bound_source": "TEXT",
    "tgc_version": "TEXT NOT NULL",
    "machine": "TEXT NOT NULL",
    "timestamp": "TEXT NOT NULL",
}
KEY = ("job_id",)
OLD_KEY = ("suite", "problem", "planner", "scrub")  # an older tgc's: its rows are kept, never reused


@dataclass(frozen=True)
class Suite:
    name: str
    domain: str  # a built-in domain name or a spec / PDDL path, as `tgc plan` takes it
    params: dict[str, str]
    problems: tuple[tuple[str, str], ...]  # (name in the suite, path)

    @functools.cached_property
    def domain_hash(self) -> str:
        """The domain as tgc plans it (PDDL, SCRUB relations, parameters applied): a change to
        any file it comes from that changes it changes this."""
        from tgc.backends.pddl import render_domain
        from tgc.loading import load_domain

        domain = load_domain(self.domain, self.params)
        return digest(render_domain(domain), repr(domain.relations))

    @functools.cached_property
    def id(self) -> str:
        return digest(self.domain_hash, sorted((name, file_digest(path)) for name, path in self.problems))


@dataclass(frozen=True)
class Job:
    suite: str
    problem: str
    path: str
    domain: str
    params: dict[str, str] = field(hash=False)
    planner: str
    scrub: bool
    timeout: float
    memory_mb: int | None
    model: str | None = None
    budget: float | None = None  # `tgc plan --budget`: the best plan within this wall
    improve: bool = False  # `tgc plan --improve`: the planner's plan improved
    bound: float | None = None  # `tgc plan --bound S`: a lower bound found in S seconds beside the plan
    problem_hash: str = ""
    domain_hash: str = ""
    suite_id: str = ""

    @property
    def label(self) -> str:
        """The planner as results name it, its rows apart from NAME's: with a budget `NAME@Bs`,
        improved `NAME+improve`."""
        if self.budget is not None:
            return f"{self.planner}@{self.budget:g}s"
        return f"{self.planner}+improve" if self.improve else self.planner

    @property
    def reuse_id(self) -> str:
        """What the result is of: the problem, the domain, the planner as run, SCRUB, the model."""
        model = file_digest(self.model) if self.model else None
        return digest(self.problem_hash, self.domain_hash, self.label, self.scrub, model)

    @property
    def config(self) -> dict:
        """How it ran, beyond what reuse_id says: the limits and tgc's version (and the digests)."""
        limits = {"timeout": self.timeout, "memory_mb": self.memory_mb}
        bound = {"bound": self.bound} if self.bound is not None else {}  # rows of older runs keep their keys
        return {**limits, "budget": self.budget, **bound, "domain": self.domain_hash[:12], "tgc_version": __version__}

    @property
    def key(self) -> str:
        """The job's identity: what decides its result."""
        return digest(self.reuse_id, self.config)


# ----------------------------------------------------------------- suites


def digest(*parts) -> str:
    return hashlib.sha256(json.dumps(parts, sort_keys=True, default=str).encode()).hexdigest()


@functools.lru_cache(maxsize=None)
def file_digest(path: str) -> str:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError as error:
        raise TgcError(f"cannot read {path}: {error.strerror or error}") from None


OFFICIAL_DOMAINS = {
    "1": "flat-rearrangement",
    "2": "rearrangement",
    "3": "courier",
    "4": "lifted-rearrangement",
    "5": "lifted-courier",
}


def resolve_suite(ref: str, split: str) -> Suite:
    """A folder written by `tgc sample` (manifest.json), an official folder of problem*.pddl
    (taskographyv<N>..., its domain the built-in of version N), or a built-in suite name, sampled
    from generated scenes (seed 0) into the user cache the first time."""
    path = Path(ref)
    if not path.is_dir():
        from tgc.suites import suites

        if ref not in suites():
            raise TgcError(
                f"'{ref}' is neither a suite folder nor a built-in suite",
                hint="give a folder written by `tgc sample`, an official folder, or a name of `tgc suites`",
            )
        path = _sampled(ref)
    path = path.resolve()  # workers elsewhere (a Dask cluster) have another working directory
    manifest = path / "manifest.json"
    if manifest.is_file():
        from tgc.dsl.sampler import load_sampler
        from tgc.resources import builtin_domains

        info = _manifest(manifest)
        files = [p["file"] for p in info["problems"] if p["split"] == split]
        outside = next((f for f in files if not (path / f).resolve().is_relative_to(path)), None)
        if outside is not None:
            raise TgcError.in_file(manifest, f"problem file '{outside}' lies outside the suite folder")
        problems = tuple((f, str(path / f)) for f in files)
        if "domain_ref" in info:  # the folder names its own domain: it stands alone
            ref = info["domain_ref"]
            domain = ref if ref in builtin_domains() else str((path / ref).resolve())
            return Suite(info["suite"], domain, {k: str(v) for k, v in info["domain_params"].items()}, problems)
        sampler = load_sampler(info["sampler"], {k: str(v) for k, v in info["params"].items()})  # an older folder
        return Suite(info["suite"], sampler.domain, sampler.domain_params, problems)
    problems = sorted(path.glob("problem*.pddl"), key=lambda p: (len(p.stem), p.stem))
    version = path.name[len("taskographyv") : len("taskographyv") + 1] if path.name.startswith("taskographyv") else ""
    if not problems or version not in OFFICIAL_DOMAINS:
        raise TgcError(f"{path}: neither a `tgc sample` folder (manifest.json) nor an official taskographyv<N> folder")
    folder_split = "test" if path.name.endswith("_test") else "train"
    if folder_split != split:
        raise TgcError(f"{path} holds {folder_split} problems, not {split}", hint=f"pass --split {folder_split}")
    return Suite(path.name, OFFICIAL_DOMAINS[version], {}, tuple((p.name, str(p)) for p in problems))


MANIFEST_SCHEMA = {  # the parts of a `tgc sample` manifest that bench reads
    "type": "object",
    "required": ["suite", "sampler", "params", "problems"],
    "properties": {
        "suite": {"type": "string"},
        "sampler": {"type": "string"},
        "domain_ref": {"type": "string"},
        "domain_params": {"type": "object"},
        "params": {"type": "object"},
        "problems": {
            "type": "array",
            "items": {
                "type": "object",
                "required": ["file", "split"],
                "properties": {"file": {"type": "string"}, "split": {"type": "string"}},
            },
        },
    },
}


def _manifest(path: Path) -> dict:
    import jsonschema

    info = read_json(read_source(path))
    try:
        jsonschema.validate(info, MANIFEST_SCHEMA)
    except jsonschema.ValidationError as error:
        where = "/".join(map(str, error.absolute_path)) or "the top level"
        raise TgcError.in_file(path, f"not a `tgc sample` manifest: at {where}, {error.message}") from None
    return info


def _sampled(name: str) -> Path:
    from tgc.cache import cache_dir
    from tgc.suites import sample, suites

    root = cache_dir() or Path(".tgc-cache")
    out = root / "suites" / f"{name}-seed0-{__version__}"
    if not (out / "manifest.json").is_file():
        sample(name, out, seed=0, generate=suites()[name].split)
    return out


def jobs_for(
    suites: list[Suite],
    planners: list[str],
    scrub: str,
    timeout: float | None,
    memory_mb: int | None,
    limit: int | None,
    model: str | None = None,
    budget: float | None = None,
    improve: bool = False,
    bound: float | None = None,
) -> list[Job]:
    from tgc.backends.planners import planner

    modes = {"both": (False, True), "on": (True,), "off": (False,)}[scrub]
    engines = {name: planner(name) for name in planners}  # unknown or unavailable: a clear error now
    return [
        Job(
            suite.name,
            problem,
            path,
            suite.domain,
            suite.params,
            name,
            mode,
            budget or timeout or (OPTIMAL_TIMEOUT if engines[name].optimal else SATISFICING_TIMEOUT),
            memory_mb,
            str(Path(model).resolve()) if model else None,
            budget,
            improve,
            bound,
            file_digest(path),
            suite.domain_hash,
            suite.id,
        )
        for suite in suites
        for problem, path in suite.problems[:limit]
        for name in planners
        for mode in modes
        if not (mode and engines[name].chooses_objects)  # a learned planner picks its own objects
    ]


# ------------------------------------------------------------------- jobs


def run_job(job: Job) -> dict:
    """One `tgc plan --json` process for `job` (tgc's runner: its own session, killed with its
    process group past the limit)."""
    command = [sys.executable, "-m", "tgc", "plan", job.domain, job.path, "--planner", job.planner, "--json"]
    command += ["--timeout", str(job.timeout)] if job.budget is None else ["--budget", str(job.budget)]
    command += ["--improve"] if job.improve else []
    command += ["--bound", str(job.bound)] if job.bound is not None else []
    command += ["--memory", str(job.memory_mb)] if job.memory_mb else []
    command += ["--scrub"] if job.scrub else []
    command += ["--model", job.model] if job.model else []
    for key, value in sorted(job.params.items()):
        command += ["--param", f"{key}={value}"]
    start = time.perf_counter()
    limit = job.timeout + GRACE + (job.bound or 0)  # the planner's own limits, and the bound's, are inside
    run = run_limited(command, Path.cwd(), limit, None)
    out, err = run.stdout, run.stderr
    if run.timed_out:
        out = json.dumps({"status": "timeout", "message": f"killed past {limit:.0f} s"})
    try:
        report = json.loads(out)
    except ValueError:  # no report (a crash, a message): the job's row says what it printed
        report = None
    if not isinstance(report, dict):
        report = {"status": "error", "message": (err or out).strip()[-2000:] or _what_ended(run.returncode)}
    row = {column: report.get(column) for column in COLUMNS}
    row.update(
        job_id=job.key,
        reuse_id=job.reuse_id,
        suite_id=job.suite_id,
        problem_hash=job.problem_hash,
        config=json.dumps(job.config, sort_keys=True),
        suite=job.suite,
        problem=job.problem,
        planner=job.label,
        scrub=int(job.scrub),
        wall_seconds=round(time.perf_counter() - start, 4),
        validated=int(report.get("status") == "solved"),  # tgc plan validates every plan on the full problem
        tgc_version=__version__,
        machine=f"{platform.node()} ({platform.machine()}, {os.cpu_count()} CPUs)",
        timestamp=time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    )
    return row


def _what_ended(returncode: int | None) -> str:
    """What ended a job that printed nothing, for its row's message."""
    if returncode is not None and returncode < 0:
        try:
            name = signal.Signals(-returncode).name
        except ValueError:
            name = f"signal {-returncode}"
        return f"the job's process was killed by {name} and left no report"
    return f"the job's process exited with code {returncode} and printed nothing"


# -------------------------------------------------------------- database


def open_db(path: str | Path) -> sqlite3.Connection:
    """The results database (made where there is none), in autocommit mode; a file that is no
    tgc results database is a TgcError saying what is wrong with it."""
    try:
        # the pool's threads claim through this connection, one at a time (bench's lock)
        db = sqlite3.connect(path, timeout=60, isolation_level=None, check_same_thread=False)
        columns = ", ".join(f"{name} {kind}" for name, kind in COLUMNS.items())
        db.execute(f"CREATE TABLE IF NOT EXISTS results ({columns}, PRIMARY KEY ({', '.join(KEY)}))")
        db.execute(f"CREATE TABLE IF NOT EXISTS claims ({CLAIM_COLUMNS}, PRIMARY KEY ({', '.join(KEY)}))")
        key = _primary_key(db)
        if key == list(OLD_KEY):
            _migrate(db)
            key = _primary_key(db)
        if key != list(KEY):
            raise TgcError(
                f"{path}: its 'results' table is keyed by {', '.join(key) or 'nothing'}, not {', '.join(KEY)}",
                hint="this is not a tgc results database: give another --db",
            )
        present = {row[1] for row in db.execute("PRAGMA table_info(results)")}
        for name, kind in COLUMNS.items():  # a database of an older tgc: add what it lacks
            if name not in present:
                db.execute(f"ALTER TABLE results ADD COLUMN {name} {kind.replace(' NOT NULL', '')}")
    except sqlite3.DatabaseError as error:
        raise database_error(path, error) from None
    return db


def _primary_key(db: sqlite3.Connection) -> list[str]:
    return [row[1] for row in sorted(db.execute("PRAGMA table_info(results)"), key=lambda r: r[5]) if row[5]]


def _migrate(db: sqlite3.Connection) -> None:
    """An older tgc's database, keyed by (suite, problem, planner, scrub): its rows move to the
    new table with ids of their own (no new job matches one; report shows them apart)."""
    old = [row[1] for row in db.execute("PRAGMA table_info(results)")]
    db.execute("BEGIN IMMEDIATE")
    db.execute("ALTER TABLE results RENAME TO results_before_job_ids")
    columns = ", ".join(f"{name} {kind}" for name, kind in COLUMNS.items())
    db.execute(f"CREATE TABLE results ({columns}, PRIMARY KEY ({', '.join(KEY)}))")
    kept = [c for c in old if c in COLUMNS and c != "job_id"]
    legacy = "'older tgc: ' || suite || '/' || problem || '/' || planner || '/' || scrub"
    names = ", ".join(kept)
    db.execute(f"INSERT INTO results (job_id, {names}) SELECT {legacy}, {names} FROM results_before_job_ids")
    db.execute("DROP TABLE results_before_job_ids")
    db.execute("DROP TABLE IF EXISTS claims")
    db.execute(f"CREATE TABLE claims ({CLAIM_COLUMNS}, PRIMARY KEY ({', '.join(KEY)}))")
    db.execute("COMMIT")


def database_error(path: str | Path, error: sqlite3.Error) -> TgcError:
    if "readonly" in str(error) or "unable to open" in str(error):
        return TgcError(
            f"{path}: cannot write the results database ({error})",
            hint="the file or its folder is read-only: give a --db you can write to",
        )
    return TgcError(
        f"{path}: not a usable tgc results database ({error})",
        hint="is the file corrupt or truncated? give another --db, or move this one away",
    )


def finished(db: sqlite3.Connection, retry: frozenset[str] = frozenset(), reuse: bool = False) -> set[str]:
    """The ids of the jobs with a row, but those whose status is to be retried; with `reuse`,
    the reuse ids of the rows too (a row of the same problem, domain, planner and SCRUB)."""
    done = set()
    for job_id, reuse_id, status in db.execute("SELECT job_id, reuse_id, status FROM results"):
        if status not in retry:
            done.add(job_id)
            if reuse and reuse_id:
                done.add(reuse_id)
    return done


def store(db: sqlite3.Connection, row: dict) -> None:
    """One committed row per job (replacing the failed row a retry ran again), its claim gone."""
    names = list(COLUMNS)
    db.execute("BEGIN IMMEDIATE")
    db.execute(
        f"INSERT OR REPLACE INTO results ({', '.join(names)}) VALUES ({', '.join('?' * len(names))})",
        [row[n] for n in names],
    )
    db.execute(f"DELETE FROM claims WHERE {_KEY_MATCH}", [row[k] for k in KEY])
    db.execute("COMMIT")  # one transaction per row: a kill loses no finished row


# ---------------------------------------------------------------- claims
# A runner claims each job in the database before it starts it, so two runners on one database
# split the jobs instead of each running all. A claim is live while its runner is (same
# machine: the process is there; another machine: until the job's limit and grace have passed).

CLAIM_COLUMNS = "job_id TEXT, machine TEXT, pid INTEGER, expires REAL"
_KEY_MATCH = " AND ".join(f"{k} = ?" for k in KEY)


def _runner_alive(machine: str, pid: int, expires: float) -> bool:
    if time.time() > expires:
        return False
    if machine != platform.node():
        return True
    from tgc.files import process_alive

    return process_alive(pid)


def claim(db: sqlite3.Connection, job: Job, retry: frozenset[str]) -> bool:
    """Claim `job` for this runner: False where it has a row meanwhile, or another live runner
    claimed it."""
    key = [job.key]
    db.execute("BEGIN IMMEDIATE")
    try:
        done = db.execute(f"SELECT status FROM results WHERE {_KEY_MATCH}", key).fetchone()
        held = db.execute(f"SELECT machine, pid, expires FROM claims WHERE {_KEY_MATCH}", key).fetchone()
        if (done and done[0] not in retry) or (held and held[1] != os.getpid() and _runner_alive(*held)):
            return False
        expires = time.time() + job.timeout + 2 * GRACE
        db.execute("INSERT OR REPLACE INTO claims VALUES (?, ?, ?, ?)", [*key, platform.node(), os.getpid(), expires])
        return True
    finally:
        db.execute("COMMIT")


def release_claims(db: sqlite3.Connection) -> None:
    db.execute("DELETE FROM claims WHERE machine = ? AND pid = ?", [platform.node(), os.getpid()])


# ---------------------------------------------------------------- runner


def _completed(jobs: list[Job], workers: int, cluster: str | None, claimed: Callable[[Job], bool]):
    """(job, row) as each job finishes, or (job, None) where another runner has it, on a
    local pool (claiming each job as it starts) or a Dask cluster (claiming all first)."""
    if cluster is None:

        def run_claimed(job: Job) -> dict | None:
            return run_job(job) if claimed(job) else None

        with ThreadPoolExecutor(max_workers=workers) as pool:  # each thread waits on its own process
            futures = {pool.submit(run_claimed, job): job for job in jobs}
            try:
                for future in as_completed(futures):
                    yield futures[future], future.result()
            except BaseException:  # interrupted: the jobs in flight stop, the others never start
                pool.shutdown(wait=False, cancel_futures=True)
                stop_all()
                raise
        return
    try:
        from dask.distributed import Client, LocalCluster
        from dask.distributed import as_completed as dask_completed
    except ImportError:
        raise TgcError("--cluster needs Dask", hint="pip install 'tgc[dask]'") from None
    local = cluster.startswith("local:")
    if local and not cluster[6:].isdigit():
        raise TgcError(f"--cluster {cluster}: local:N takes a number of workers, e.g. local:4")
    mine = []
    for job in jobs:
        if claimed(job):
            mine.append(job)
        else:
            yield job, None
    spawned = LocalCluster(n_workers=int(cluster[6:]), threads_per_worker=1, processes=True) if local else None
    try:
        with Client(spawned or cluster, timeout="10s") as client:
            _check_workers(client, mine)
            futures = client.map(run_job, mine, pure=False)
            by_key = {f.key: job for f, job in zip(futures, mine)}
            for future in dask_completed(futures):
                yield by_key[future.key], future.result()
    except OSError as error:
        raise TgcError(f"cannot reach the Dask scheduler at {cluster}: {error}") from None
    finally:
        if spawned is not None:
            spawned.close()


def unreadable(paths: list[str]) -> list[str]:
    """Run on each Dask worker: the paths of `paths` it cannot read."""
    return [path for path in paths if not os.access(path, os.R_OK)]


def _check_workers(client, jobs: list[Job]) -> None:
    """Every worker can import tgc and read every job's files, or a clear error before any
    job is sent (else each job would come back an error row)."""
    paths = sorted({job.path for job in jobs} | {job.domain for job in jobs if Path(job.domain).suffix})
    try:
        answers = client.run(unreadable, paths)
    except Exception as error:  # the function is tgc's: a worker without tgc cannot unpickle it
        raise TgcError(
            f"the Dask workers cannot run tgc: {error}", hint="install tgc (the same version) on every worker"
        ) from None
    for worker, missing in sorted(answers.items()):
        if missing:
            raise TgcError(
                f"Dask worker {worker} cannot read {missing[0]} "
                f"({len(missing)} of the {len(paths)} files the jobs need)",
                hint="the workers need the suite at the same absolute paths (a shared file system)",
            )


@dataclass
class Summary:
    total: int
    skipped: int
    done: int = 0
    failed: int = 0
    elsewhere: int = 0  # jobs another runner on the database was running
    statuses: dict[str, int] = field(default_factory=dict)


def bench(
    jobs: list[Job],
    db_path: str | Path,
    workers: int,
    cluster: str | None,
    quiet: bool = False,
    retry: frozenset[str] = frozenset(),
    reuse: bool = False,
) -> Summary:
    """Run the jobs the database has no row for (or a row of a status in `retry`); with
    `reuse`, a row of the same problem, domain, planner and SCRUB under other limits counts."""
    db = open_db(db_path)
    lock = threading.Lock()  # the claims of the pool's threads go through this one connection

    def claimed(job: Job) -> bool:
        with lock:
            return claim(db, job, retry)

    bar = progress_bar(len(jobs), "job", quiet)
    try:
        done_before = finished(db, retry, reuse)
        todo = [job for job in jobs if job.key not in done_before and not (reuse and job.reuse_id in done_before)]
        summary = Summary(len(jobs), len(jobs) - len(todo))
        bar.update(summary.skipped)
        for _, row in _completed(todo, workers, cluster, claimed):
            if row is None:
                summary.elsewhere += 1
                continue
            with lock:
                store(db, row)
            summary.done += 1
            summary.statuses[row["status"]] = summary.statuses.get(row["status"], 0) + 1
            summary.failed += row["status"] != "solved"
            bar.set_postfix(failed=summary.failed)
            bar.update()
    except sqlite3.DatabaseError as error:
        raise database_error(db_path, error) from None
    finally:
        bar.close()
        with lock:
            try:
                release_claims(db)
            except sqlite3.Error:
                pass
            db.close()
    return summary
