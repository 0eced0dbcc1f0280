"""The per-user cache of compiled built-in domains: hits equal fresh builds, edits miss it, an
unusable cache is skipped, and a cache is data: a planted file runs nothing and builds nothing
but IR, and a folder others may write to is not read."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys

import pytest

from tgc import cache, ir
from tgc.ir import serialize
from tgc.loading import load_domain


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
