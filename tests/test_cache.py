"""The per-user cache of compiled domains (built-ins and PDDL files): hits equal fresh builds,
edits miss it, what warned is not kept, an unusable cache is skipped, it lets go of old entries,
and a cache is data: a planted file runs nothing and builds nothing but IR, and a folder others
may write to is not read."""

from __future__ import annotations

import logging
import os
import pickle
import subprocess
import sys

import pytest

from conftest import OFFICIAL_PDDL, ROOT, needs_official
from tgc import cache, ir, loading
from tgc.errors import warnings_given
from tgc.ir import serialize
from tgc.loading import load_domain

DATA = ROOT / "tests" / "data"


def test_a_cached_domain_equals_a_fresh_build(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    first = load_domain("courier", {"max_item_slots": "2"})
    assert len(list((tmp_path / "tgc").glob("domain-*.json"))) == 1
    again = load_domain("courier", {"max_item_slots": "2"})
    monkeypatch.setenv("TGC_CACHE", "0")
    fresh = load_domain("courier", {"max_item_slots": "2"})
    assert first == again == fresh and again.relations == fresh.relations and again.scene == fresh.scene
    assert load_domain("courier") != fresh  # the parameters are part of the key


def test_the_ir_round_trips_through_json_with_its_spans():
    domain = load_domain("lifted-courier")
    back = serialize.loads(serialize.dumps(domain))
    assert back == domain and back.scene == domain.scene and back.relations == domain.relations
    action = back.actions[0]
    assert action.span is not None and action.span.source.text == domain.actions[0].span.source.text
    assert str(action.span) == str(domain.actions[0].span)


def test_a_changed_fingerprint_misses(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    builds = []
    old, new = ir.Type("old"), ir.Type("new")
    cache.cached("test", "k", lambda: builds.append(1) or old, ir.Type)
    assert cache.cached("test", "k", lambda: builds.append(1) or new, ir.Type) == old and len(builds) == 1
    monkeypatch.setattr(cache, "_fingerprint", lambda: "edited tgc")
    assert cache.cached("test", "k", lambda: new, ir.Type) == new


def _entry(tmp_path):
    cache.cached("test", "k", lambda: ir.Type("value"), ir.Type)
    (entry,) = (tmp_path / "tgc").glob("test-*.json")
    return entry


@pytest.mark.parametrize(
    "planted",
    [
        b"not json",
        pickle.dumps(ir.Type("a pickle")),
        b'{"sources": [], "value": {"": "Domain", "nme": "x"}}',  # no such field
        b'{"sources": [], "value": {"": "Popen", "args": ["touch", "PWNED"]}}',  # no IR class
        b'{"sources": [], "value": {"": "Predicate", "name": "p"}}',  # IR, but not what is asked for
    ],
)
def test_a_planted_or_corrupt_entry_is_skipped(tmp_path, monkeypatch, planted):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.chdir(tmp_path)
    _entry(tmp_path).write_bytes(planted)
    assert cache.cached("test", "k", lambda: ir.Type("rebuilt"), ir.Type) == ir.Type("rebuilt")
    assert not (tmp_path / "PWNED").exists()


def test_a_planted_pickle_runs_no_code_on_compile(tmp_path):
    """A pickle at the cache's predictable name would have run `touch PWNED` on `tgc compile`."""

    class Evil:
        def __reduce__(self):
            return (os.system, (f"touch {tmp_path / 'PWNED'}",))

    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path)}
    out = tmp_path / "out"
    subprocess.run([sys.executable, "-m", "tgc", "compile", "rearrangement", "--out", out], env=env, check=True)
    for entry in (tmp_path / "tgc").iterdir():
        entry.write_bytes(pickle.dumps(Evil()))
        entry.with_suffix(".pickle").write_bytes(pickle.dumps(Evil()))
    again = subprocess.run(
        [sys.executable, "-m", "tgc", "compile", "rearrangement", "--out", out, "-v"],
        env=env,
        capture_output=True,
        text=True,
    )
    assert again.returncode == 0 and not (tmp_path / "PWNED").exists()
    assert "cannot be used" in again.stderr  # the -v note


def test_a_folder_others_may_write_to_is_not_read(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    entry = _entry(tmp_path)
    entry.write_text(serialize.dumps(ir.Type("planted by another user")))
    os.chmod(tmp_path / "tgc", 0o777)
    assert cache.cached("test", "k", lambda: ir.Type("built"), ir.Type) == ir.Type("built")
    os.chmod(tmp_path / "tgc", 0o700)
    assert cache.cached("test", "k", lambda: ir.Type("built"), ir.Type) == ir.Type("planted by another user")


def test_an_unwritable_cache_is_skipped(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    entry = _entry(tmp_path)
    blocked = tmp_path / "file"
    blocked.write_text("")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocked))  # a file where the folder should be
    assert cache.cached("test", "k", lambda: ir.Type("built"), ir.Type) == ir.Type("built")
    assert os.listdir(tmp_path / "tgc") == [entry.name]


def _grammar_imported(domain, cache_home) -> bool:
    """Whether reading `domain` in a fresh process imported the PDDL grammar (and lark)."""
    read = "import sys; from tgc.loading import load_domain; load_domain(sys.argv[1]); "
    read += "print('tgc.pddl.grammar' in sys.modules, 'lark' in sys.modules)"
    env = {**os.environ, "XDG_CACHE_HOME": str(cache_home)}
    out = subprocess.run([sys.executable, "-c", read, str(domain)], env=env, capture_output=True, text=True, check=True)
    return out.stdout.split() == ["True", "True"]


def test_a_pddl_domain_file_is_parsed_once(tmp_path, monkeypatch):
    domain = tmp_path / "choice.pddl"
    domain.write_text((DATA / "choice" / "domain.pddl").read_text())
    assert _grammar_imported(domain, tmp_path) and not _grammar_imported(domain, tmp_path)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    again = load_domain(str(domain))
    monkeypatch.setenv("TGC_CACHE", "0")
    fresh = load_domain(str(domain))
    assert again == fresh and str(again.actions[0].span) == str(fresh.actions[0].span)
    assert again.actions[0].span.source.name == str(domain)  # errors still point into the file
    monkeypatch.delenv("TGC_CACHE")
    domain.write_text(domain.read_text().replace("(:action ", "(:action renamed-", 1))  # an edit misses
    assert _grammar_imported(domain, tmp_path) and load_domain(str(domain)) != fresh
    elsewhere = tmp_path / "copy.pddl"
    elsewhere.write_text(domain.read_text())  # the same text elsewhere: its own spans
    assert load_domain(str(elsewhere)).actions[0].span.source.name == str(elsewhere)


def test_a_domain_whose_reading_warned_is_not_stored(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    domain = ROOT / "examples" / "pddl" / "either.pddl"  # a predicate repeats a parameter name
    for _ in range(2):
        before = warnings_given()
        load_domain(str(domain))
        assert warnings_given() > before  # warned again: it was read again
    assert not list((tmp_path / "tgc").glob("pddl-domain-*.json"))


class _Said(logging.Handler):
    """What tgc's log said, whatever a CLI run in this process did to its handlers."""

    def __init__(self):
        super().__init__(logging.INFO)
        self.lines: list[str] = []

    def emit(self, record):
        self.lines.append(record.getMessage())


@needs_official
def test_a_cached_official_domain_file_is_still_said_to_be_its_builtin(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    said, log = _Said(), logging.getLogger("tgc")
    level = log.level
    log.setLevel(logging.INFO)  # setLevel, not the attribute: it clears the loggers' cached answers
    log.addHandler(said)
    try:
        for _ in range(2):  # read, then read back from the cache
            loading._told.clear()
            domain = load_domain(str(OFFICIAL_PDDL / "taskographyv2tiny1scrub.pddl"))
            assert domain.relations == load_domain("rearrangement").relations
            assert sum("is the built-in domain 'rearrangement'" in line for line in said.lines) == 1
            said.lines.clear()
    finally:
        log.removeHandler(said)
        log.setLevel(level)
    assert list((tmp_path / "tgc").glob("pddl-domain-*.json"))


def test_the_cache_lets_go_of_the_entries_used_longest_ago(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setattr(cache, "ENTRIES", 8)
    for key in range(8):
        cache.cached("test", str(key), lambda key=key: ir.Type(f"t{key}"), ir.Type)
    (tmp_path / "tgc" / "unrelated.txt").write_text("")  # not the cache's: kept
    used = cache.cached("test", "0", lambda: ir.Type("rebuilt"), ir.Type)  # the oldest, used again
    assert used == ir.Type("t0") and len(list((tmp_path / "tgc").glob("*.json"))) == 8
    cache.cached("test", "new", lambda: ir.Type("new"), ir.Type)  # a 9th: down to 6, t0 among them
    assert len(list((tmp_path / "tgc").glob("*.json"))) == 6 and (tmp_path / "tgc" / "unrelated.txt").exists()
    assert cache.cached("test", "0", lambda: ir.Type("rebuilt"), ir.Type) == ir.Type("t0")
    assert cache.cached("test", "1", lambda: ir.Type("rebuilt"), ir.Type) == ir.Type("rebuilt")


@pytest.mark.parametrize("planted", [(ir.Type("a type"),), (ir.Domain("one of five"),)])
def test_a_planted_vocabularies_entry_of_the_wrong_items_is_rebuilt(tmp_path, monkeypatch, planted):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    loading._builtin_vocabularies.cache_clear()
    right = loading._builtin_vocabularies()
    (entry,) = (tmp_path / "tgc").glob("vocabularies-*.json")
    entry.write_text(serialize.dumps(planted))  # IR, a tuple, but not the built-ins' names
    loading._builtin_vocabularies.cache_clear()
    try:
        assert loading._builtin_vocabularies() == right and len(right) == 5
    finally:
        loading._builtin_vocabularies.cache_clear()


def test_forget_lets_go_of_one_kind_alone(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    cache.cached("test", "k", lambda: ir.Type("kept"), ir.Type)
    cache.cached("other", "k", lambda: ir.Type("kept"), ir.Type)
    cache.forget("test")
    assert cache.cached("test", "k", lambda: ir.Type("rebuilt"), ir.Type) == ir.Type("rebuilt")
    assert cache.cached("other", "k", lambda: ir.Type("rebuilt"), ir.Type) == ir.Type("kept")
