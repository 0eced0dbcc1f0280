"""What a user or the machine does to tgc's outputs and inputs: a folder it may not write to, a
file where a folder is meant, a full disk (`ulimit -f`), a kill between two renames, /dev/zero,
too little memory (`ulimit -v`), a model or a results database from elsewhere, a spec naming a
file outside, labels in two Unicode forms. Each is exit 2 (3 for memory) with one message that
names the path and the reason, before the work where it can be, and nothing half-written."""

from __future__ import annotations

import json
import os
import resource
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import OFFICIAL_PDDL, ROOT, TINY_SAMPLE, assert_bad_input, needs_official, tgc_in_process

APARTMENT = ROOT / "examples" / "apartment" / "problem.pddl"
NEGATIVE = ROOT / "tests" / "data" / "features" / "negative.pddl"
NEGATIVE_PROBLEM = ROOT / "tests" / "data" / "features" / "negative-problem.pddl"
# as root: no CAP_DAC_OVERRIDE, so a folder's mode is obeyed (run as any other user does)
UNPRIVILEGED = ["setpriv", "--inh-caps=-dac_override,-dac_read_search", "--bounding-set=-dac_override,-dac_read_search"]


def _tgc(*args, limits=(), env=None) -> subprocess.CompletedProcess:
    """tgc in a fresh process, with rlimits set in it first ((resource, soft) pairs)."""

    def apply():
        for which, soft in limits:
            resource.setrlimit(which, (soft, resource.getrlimit(which)[1]))

    prefix = UNPRIVILEGED if os.geteuid() == 0 else []
    return subprocess.run(
        [*prefix, sys.executable, "-m", "tgc", *map(str, args)],
        capture_output=True,
        text=True,
        preexec_fn=apply,
        env={**os.environ, **(env or {})},
        timeout=300,
    )


def _bad(result: subprocess.CompletedProcess, *expected: str) -> None:
    assert_bad_input(result.returncode, result.stderr, *expected)


@pytest.fixture
def read_only(tmp_path):
    folder = tmp_path / "read-only"
    folder.mkdir()
    folder.chmod(0o555)
    yield folder
    folder.chmod(0o755)


@pytest.mark.parametrize(
    "command",
    [
        ("compile", "rearrangement", "--problem", APARTMENT, "--out", "{ro}/out"),
        ("plan", NEGATIVE, NEGATIVE_PROBLEM, "--out", "{ro}/plan.txt"),
        (*TINY_SAMPLE, "--out", "{ro}/suite"),
        ("scene", "draw", ROOT / "examples" / "scenes" / "flat.yaml", "--out", "{ro}/flat.png"),
        ("scene", "generate", "--preset", "tiny", "--out", "{ro}/scene.yaml"),
        ("scrub", "rearrangement", APARTMENT, "--out", "{ro}/small.pddl"),
        ("train", "taskographyv2tiny1", "--out", "{ro}/model.pt"),
    ],
    ids=lambda c: c[0] if c[0] != "scene" else f"scene-{c[1]}",
)
def test_an_unwritable_out_is_refused_before_any_work(read_only, command):
    result = _tgc(*(str(a).replace("{ro}", str(read_only)) for a in command))
    _bad(result, f"--out {read_only}", "cannot write in", "Permission denied")
    assert result.stdout == ""  # nothing planned, sampled or trained first
    assert not any(read_only.iterdir())


@pytest.mark.parametrize(
    "args, expected",
    [
        (("plan", NEGATIVE, NEGATIVE_PROBLEM, "--out", "."), "it is a folder, and a file is meant"),
        (("plan", NEGATIVE, NEGATIVE_PROBLEM, "--out", "/dev/null"), "not a regular file"),
        (("compile", "rearrangement", "--out", str(APARTMENT)), "it is a file, and a folder is meant"),
        (("scene", "generate", "--preset", "tiny", "--out", f"{APARTMENT}/scene.yaml"), "is not a folder"),
    ],
)
def test_an_out_of_the_wrong_kind_is_refused(args, expected):
    code, out, err = tgc_in_process(*args)
    assert_bad_input(code, err, expected)
    assert out == ""


def _sample(out: Path, seed: int, limits=()) -> subprocess.CompletedProcess:
    return _tgc(
        "sample", "taskographyv2tiny1", "--generate", "tiny", "--seed", seed, "--train-problems", "2",
        "--test-problems", "3", "--out", out, limits=limits,
    )  # fmt: skip


def _contents(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_a_suite_is_replaced_whole_or_not_at_all(tmp_path):
    """The new suite is staged beside the old one and swapped in with one rename: a full disk
    (ulimit -f) leaves the old suite as it was and no staged file; a planted folder where a
    problem goes does not matter; a run killed between the two renames is put right by the next."""
    out = tmp_path / "suite"
    assert _sample(out, 0).returncode == 0
    before = _contents(out)
    last = out / json.loads((out / "manifest.json").read_text())["problems"][-1]["file"]
    last.unlink()
    last.mkdir()  # what made the old, per-file write stop halfway
    before = _contents(out)
    full = _sample(out, 1, limits=[(resource.RLIMIT_FSIZE, 4096)])
    _bad(full, f"cannot write {out}", "ulimit -f", "nothing was written")
    assert _contents(out) == before and last.is_dir()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["suite"]  # no staged folder left
    assert _sample(out, 1).returncode == 0
    seed1 = _contents(out)
    assert seed1 != before and json.loads(seed1["manifest.json"])["seed"] == 1
    # killed after the old folder moved aside, before the new one moved in: the old comes back
    aside = tmp_path / ".suite.999999.old"
    out.rename(aside)
    (tmp_path / ".suite.999999.abc.tmp").mkdir()
    assert _sample(out, 1).returncode == 0 and _contents(out) == seed1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["suite"]


def test_sample_refuses_a_folder_of_other_files(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    _bad(_sample(out, 0), "holds files tgc did not write")
    assert (out / "notes.txt").read_text() == "keep me"


def test_a_full_disk_leaves_no_staged_file(tmp_path):
    out = tmp_path / "scene.yaml"
    result = _tgc("scene", "generate", "--preset", "tiny", "--out", out, limits=[(resource.RLIMIT_FSIZE, 1024)])
    _bad(result, f"cannot write {tmp_path}", "ulimit -f")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "args",
    [
        ("plan", "rearrangement", "/dev/zero"),
        ("validate", "rearrangement", APARTMENT, "/dev/zero"),
        ("scene", "info", "/dev/zero"),
        ("compile", "rearrangement", "--relations", "/dev/zero"),
        ("plan", "/dev/zero", APARTMENT),
    ],
    ids=["plan-problem", "validate-plan", "scene-info", "relations", "plan-domain"],
)
def test_a_device_where_a_file_is_meant_is_refused(args):
    code, _, err = tgc_in_process(*args, deadline=10)
    expected = (
        "is neither a built-in domain nor a file" if args[1] == "/dev/zero" else "/dev/zero is a device or socket"
    )
    assert_bad_input(code, err, expected)


def test_input_files_are_capped_and_the_cap_can_be_raised(tmp_path):
    big = tmp_path / "problem.pddl"
    big.write_text(APARTMENT.read_text() + " " * (2 * 2**20))
    args = ("compile", "rearrangement", "--problem", big, "--out", tmp_path / "o")
    _bad(_tgc(*args, env={"TGC_MAX_INPUT_MB": "1"}), "larger than 1 MB, the most tgc reads", "TGC_MAX_INPUT_MB")
    assert _tgc(*args, env={"TGC_MAX_INPUT_MB": "8"}).returncode == 0
    _bad(_tgc(*args, env={"TGC_MAX_INPUT_MB": "nan"}), "must be a positive number")
    piped = subprocess.run(  # a pipe is read to the limit, then refused
        f"head -c 3000000 /dev/zero | {sys.executable} -m tgc plan rearrangement /dev/stdin",
        shell=True,
        capture_output=True,
        text=True,
        env={**os.environ, "TGC_MAX_INPUT_MB": "1"},
    )
    _bad(piped, "larger than 1 MB")


def test_out_of_memory_is_one_line_and_exit_3(tmp_path):
    """A 7 MB problem under ulimit -v: not a traceback, not exit 1 (which means no plan)."""
    big = tmp_path / "big.pddl"
    objects = " ".join(f"item{i} - item" for i in range(400_000))
    big.write_text(f"(define (problem big) (:domain rearrangement) (:objects {objects}) (:init) (:goal (and)))")
    result = _tgc(
        "compile",
        "rearrangement",
        "--problem",
        big,
        "--out",
        tmp_path / "o",
        limits=[(resource.RLIMIT_AS, 300 * 2**20)],
    )
    assert result.returncode == 3, result.stderr[-2000:]
    assert result.stderr.startswith("tgc: out of memory") and "Traceback" not in result.stderr


def _model():
    """An untrained model of the rearrangement domain (what `tgc train` saves, without the training)."""
    from tgc.learning.graphs import Vocabulary
    from tgc.learning.model import Model, Scorer
    from tgc.loading import load_domain

    vocabulary = Vocabulary.of(load_domain("rearrangement"))
    scorers = [Scorer(vocabulary.node_features, vocabulary.edge_features) for _ in range(2)]
    return Model(vocabulary, *scorers, "room", None)


def test_a_model_is_checked_field_by_field(tmp_path):
    torch = pytest.importorskip("torch")
    from tgc.learning.model import Model

    good = tmp_path / "good.pt"
    _model().save(good)
    saved = torch.load(good, weights_only=True)
    cases = {
        "no-room-type": ({k: v for k, v in saved.items() if k != "room_type"}, "it has no room_type"),
        "nan": (
            {**saved, "objects": {k: torch.full_like(v, float("nan")) for k, v in saved["objects"].items()}},
            "not finite",
        ),
        "a-list": ([1, 2, 3], "it holds a list"),
    }
    for name, (value, why) in cases.items():
        path = tmp_path / f"{name}.pt"
        torch.save(value, path)
        code, _, err = tgc_in_process("plan", "rearrangement", APARTMENT, "--planner", "ploi", "--model", path)
        assert_bad_input(code, err, "not a model written by `tgc train`", why)
    assert Model.load(good).room_type == "room"


def test_a_model_is_written_all_or_none(tmp_path):
    """`tgc train --out` under ulimit -f: the earlier model stays, and nothing staged is left."""
    pytest.importorskip("torch")
    from tgc.errors import TgcError

    path = tmp_path / "model.pt"
    path.write_bytes(b"the earlier model")
    limits = resource.getrlimit(resource.RLIMIT_FSIZE)
    resource.setrlimit(resource.RLIMIT_FSIZE, (20 * 1024, limits[1]))
    try:
        with pytest.raises(TgcError, match="ulimit -f"):
            _model().save(path)
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, limits)
    assert path.read_bytes() == b"the earlier model" and [p.name for p in tmp_path.iterdir()] == ["model.pt"]


def _database(path: Path, rows: list[tuple]) -> None:
    from tgc.bench import open_db

    open_db(path).close()
    with sqlite3.connect(path) as db:
        for job, planner, length, seconds in rows:
            db.execute(
                "INSERT INTO results (job_id, suite, problem, planner, scrub, status, length, planner_seconds, "
                "validated, tgc_version, machine, timestamp) VALUES (?, 's&$#_%', 'p', ?, 0, 'solved', ?, ?, 1, 'v', "
                "'m', 't')",
                (job, planner, length, seconds),
            )


def test_a_foreign_or_hand_edited_database_is_reported(tmp_path):
    db = tmp_path / "r.sqlite"
    _database(db, [("a", "fd", "ten", None), ("b", b"\xffbytes", 5, 0.5), ("c", "x\\y&z", 7, "slow")])
    code, out, err = tgc_in_process("report", "--db", db, "--format", "latex")
    assert code == 0 and "wrong type" in err, err
    assert r"s\&\$\#\_\%" in out and r"x\textbackslash{}y\&z" in out and "&z" not in out.replace(r"\&z", "")
    assert tgc_in_process("report", "--db", db)[0] == 0


@needs_official
def test_a_read_only_database_says_so(tmp_path):
    from tgc.bench import open_db

    db = tmp_path / "r.sqlite"
    open_db(db).close()
    db.chmod(0o444)
    suite = OFFICIAL_PDDL / "taskographyv2tiny1scrub_test"
    result = _tgc("bench", "--suite", suite, "--planners", "fd-lama-first", "--limit", "1", "--db", db)
    _bad(result, "read-only", "give a --db you can write to")
    assert "corrupt" not in result.stderr
    assert "holds no results yet" in _tgc("report", "--db", db).stderr  # report reads it: it writes nothing


def test_a_spec_or_sampler_naming_a_file_outside_echoes_none_of_it(tmp_path):
    secret = tmp_path / "secret"
    secret.write_text("root:$6$hash:19000:0:99999:7:::\n")
    spec = tmp_path / "spec" / "s.yaml"
    spec.parent.mkdir()
    spec.write_text("domain: x\nextends: ../secret\ntypes: [a]\n")
    code, _, err = tgc_in_process("compile", spec, "--out", tmp_path / "o")
    assert_bad_input(code, err, "is not a tgc spec")
    assert "hash" not in err
    sampler = tmp_path / "spec" / "sampler.yaml"
    sampler.write_text(
        "sampler: s\ndomain: ../secret\nsplit: grounded\nstart: {input: start}\n"
        "goal: {literal: 'inreceptacle(i, r)', choose: {i: item, r: receptacle}, count: 1}\n"
    )
    code, _, err = tgc_in_process("sample", sampler, "--generate", "tiny", "--out", tmp_path / "suite")
    assert_bad_input(code, err, "is not a tgc spec (a YAML mapping with a 'domain:' key) nor a PDDL domain")
    assert "hash" not in err


def test_a_manifest_cannot_name_files_outside_its_suite(tmp_path):
    out = tmp_path / "suite"
    assert _sample(out, 0).returncode == 0
    manifest = json.loads((out / "manifest.json").read_text())
    manifest["problems"][-1]["file"] = "../../../etc/passwd"
    (out / "manifest.json").write_text(json.dumps(manifest))
    code, _, err = tgc_in_process("bench", "--suite", out, "--planners", "fd-lama-first", "--db", tmp_path / "r.sqlite")
    assert_bad_input(code, err, "lies outside the suite folder")


def test_labels_in_two_unicode_forms_are_one_name_and_controls_are_escaped(tmp_path):
    from tgc.errors import Source, Span, TgcError
    from tgc.scenes.vocabulary import pddl_name

    assert pddl_name("caf\u00e9 table") == pddl_name("cafe\u0301 table")
    shown = TgcError("bad \u202ename", Span(Source("f", "x: \u202eevil\n"), 1, 4)).render()
    assert "\u202e" not in shown and "\\u202e" in shown


def test_a_json_scene_of_20000_objects_is_read_as_json():
    """A legal 20,000-object JSON scene (no aliases): read at JSON speed, not refused by a budget
    meant for YAML aliases; a YAML alias bomb still is."""
    from fuzzing import _big_scene
    from tgc.errors import Source, TgcError
    from tgc.scenes.scenefile import read_scene_file

    scene = read_scene_file(Source("big.json", _big_scene(20_000)))
    assert len(scene.objects) == 20_000
    bomb = "tgc_scene: 1\na: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join([f'*{chr(97 + i)}'] * 10)}]\n" for i in range(8)
    )
    with pytest.raises(TgcError, match="aliases expand it by more than"):
        read_scene_file(Source("bomb.yaml", bomb))


def test_a_killed_job_says_what_ended_it():
    from tgc.bench import _what_ended

    assert _what_ended(-9) == "the job's process was killed by SIGKILL and left no report"
    assert "exited with code 1" in _what_ended(1)
