"""Mutated specs and PDDL files either compile or get a clear error: never a traceback, never a hang."""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import OFFICIAL_PDDL, assert_bad_input, needs_official, tgc_in_process
from tgc.resources import builtin_domains

INTERESTING = list("()[]{}:,;#?-=!\"' \n\t.") + [
    "and",
    "not",
    "forall(x: item): ",
    "{n}",
    "for k in 1..n",
    "&a",
    "*a",
    "!!python/name:os.system",
    "(either a b)",
    "- object",
    "?x",
    "0",
    "-1",
    "99999",
]
HANG_SECONDS = 20


def mutations():
    """A list of edits: (position fraction, kind, payload)."""
    edit = st.tuples(
        st.floats(0, 1),
        st.sampled_from(["insert", "delete", "replace", "duplicate-line", "swap-words"]),
        st.sampled_from(INTERESTING),
        st.integers(1, 12),
    )
    return st.lists(edit, min_size=1, max_size=4)


def mutate(text: str, edits) -> str:
    for fraction, kind, payload, size in edits:
        at = int(fraction * len(text))
        if kind == "insert":
            text = text[:at] + payload + text[at:]
        elif kind == "delete":
            text = text[:at] + text[at + size :]
        elif kind == "replace":
            text = text[:at] + payload + text[at + size :]
        elif kind == "duplicate-line":
            lines = text.splitlines(keepends=True)
            i = min(int(fraction * len(lines)), len(lines) - 1)
            lines.insert(i, lines[i])
            text = "".join(lines)
        else:
            words = text.split(" ")
            i = min(int(fraction * len(words)), len(words) - 1)
            j = (i + size) % len(words)
            words[i], words[j] = words[j], words[i]
            text = " ".join(words)
    return text


def compile_and_check(args: list[str], out: Path) -> None:
    """Run `tgc compile` in-process: exit 0 with output, or exit 2 with a located message."""
    code, _, message = tgc_in_process(*args, "--out", out, deadline=HANG_SECONDS)
    assert code in (0, 2), message
    if code == 2:
        assert_bad_input(code, message)
        assert not (out / "domain.pddl").exists() or (out / "domain.pddl").stat().st_size > 0
    else:
        assert (out / "domain.pddl").is_file()


FUZZ = settings(
    max_examples=120,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
    derandomize=True,
)


@pytest.mark.parametrize("name", sorted(builtin_domains()))
@FUZZ
@given(edits=mutations())
def test_mutated_builtin_specs(name, edits):
    text = mutate(builtin_domains()[name].read_text(), edits)
    with tempfile.TemporaryDirectory() as tmp:
        spec = Path(tmp) / f"{name}.yaml"
        spec.write_text(text)
        compile_and_check(["compile", str(spec)], Path(tmp) / "out")


@needs_official
@FUZZ
@given(edits=mutations())
def test_mutated_official_domain(edits):
    text = mutate((OFFICIAL_PDDL / "taskographyv3tiny10bagslots3.pddl").read_text(), edits)
    with tempfile.TemporaryDirectory() as tmp:
        domain = Path(tmp) / "domain.pddl"
        domain.write_text(text)
        compile_and_check(["compile", str(domain)], Path(tmp) / "out")


@needs_official
@FUZZ
@given(edits=mutations())
def test_mutated_official_problem(edits):
    text = mutate((OFFICIAL_PDDL / "taskographyv2tiny1scrub_test" / "problem90.pddl").read_text(), edits)
    with tempfile.TemporaryDirectory() as tmp:
        problem = Path(tmp) / "problem.pddl"
        problem.write_text(text)
        compile_and_check(
            ["compile", str(OFFICIAL_PDDL / "taskographyv2tiny1scrub.pddl"), "--problem", str(problem)],
            Path(tmp) / "out",
        )
