"""The per-user cache of compiled built-in domains: hits equal fresh builds, edits miss it, and
an unusable cache is skipped."""

from __future__ import annotations

import os

from tgc import cache
from tgc.loading import load_domain


def test_a_cached_domain_equals_a_fresh_build(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    first = load_domain("courier", {"max_item_slots": "2"})
    assert len(list((tmp_path / "tgc").glob("domain-*.pickle"))) == 1
    again = load_domain("courier", {"max_item_slots": "2"})
    monkeypatch.setenv("TGC_CACHE", "0")
    fresh = load_domain("courier", {"max_item_slots": "2"})
    assert first == again == fresh and again.relations == fresh.relations
    assert load_domain("courier") != fresh  # the parameters are part of the key


def test_a_changed_fingerprint_misses(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    builds = []
    cache.cached("test", "k", lambda: builds.append(1) or "old")
    assert cache.cached("test", "k", lambda: builds.append(1) or "new") == "old" and len(builds) == 1
    monkeypatch.setattr(cache, "_fingerprint", lambda: "edited tgc")
    assert cache.cached("test", "k", lambda: "new") == "new"


def test_a_corrupt_or_unwritable_cache_is_skipped(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    cache.cached("test", "k", lambda: "value")
    (entry,) = (tmp_path / "tgc").glob("test-*.pickle")
    entry.write_bytes(b"not a pickle")
    assert cache.cached("test", "k", lambda: "rebuilt") == "rebuilt"
    blocked = tmp_path / "file"
    blocked.write_text("")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocked))  # a file where the folder should be
    assert cache.cached("test", "k", lambda: "built") == "built"
    assert os.listdir(tmp_path / "tgc") == [entry.name]
