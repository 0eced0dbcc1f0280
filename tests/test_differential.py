"""tests/differential.py in CI: generated domains and problems through tgc, Fast Downward and
unified-planning, a few dozen seeds (`python benchmarks/differential.py --cases 1200` on demand)."""

from __future__ import annotations

import pytest

from differential import Generator, check

CASES = 60


@pytest.mark.parametrize("seed", range(CASES))
def test_tgc_agrees_with_fast_downward_and_unified_planning(seed):
    outcome = check(seed)
    assert not outcome.failures, (Generator(seed).case(), outcome.failures)


def test_the_generator_is_seeded_and_varied():
    assert Generator(7).case() == Generator(7).case()
    texts = [Generator(seed).case()[0] for seed in range(CASES)]
    for construct in ("(forall", "(exists", "(when", "(or ", "(:derived", "(increase (total-cost)", "(not (="):
        assert any(construct in text for text in texts), construct
