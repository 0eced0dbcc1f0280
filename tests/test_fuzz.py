"""Every reader of untrusted input, fuzzed by tests/fuzzing.py (a bounded run here; docs/input.md's
figure comes from `python tests/fuzzing.py --inputs 10000`): each mutated input compiles or gets
one located error, exit 2; never a traceback, an internal error or a hang."""

from __future__ import annotations

import pytest

from fuzzing import fuzz, readers

CI_INPUTS = 250  # per reader: about 30 s for all of them on two cores


@pytest.mark.parametrize("reader", readers(), ids=lambda reader: reader.name)
def test_a_fuzzed_reader_keeps_the_contract(reader):
    outcomes, failures = fuzz(reader, CI_INPUTS)
    assert not failures, "\n".join(f"{detail}\n  input: {str(data)[:500]!r}" for data, detail in failures[:3])
    assert outcomes["bad input"] and outcomes["ok"], outcomes  # the mutations reach both sides
