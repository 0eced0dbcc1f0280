"""Source positions and the one error type every frontend and pass raises.

A `TgcError` carries a `Span` into the text it came from, so the CLI can print
`file:line:col`, the offending line with a caret, and a hint, instead of a traceback.
"""

from __future__ import annotations

import bisect
import logging
import os
import re
import stat
import unicodedata
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Iterable


@dataclass(frozen=True, eq=False)
class Source:
    """A text that IR nodes point into (a YAML spec, a PDDL file, a --param value)."""

    name: str
    text: str

    @cached_property
    def _line_starts(self) -> list[int]:
        return [0] + [m.end() for m in re.finditer("\n", self.text)]

    def position(self, index: int) -> tuple[int, int]:
        """1-based line and column of a character index."""
        line = bisect.bisect_right(self._line_starts, index) - 1
        return line + 1, index - self._line_starts[line] + 1

    def line(self, number: int) -> str:
        lines = self.text.splitlines()
        return lines[number - 1] if 0 < number <= len(lines) else ""


def read_source(path: str | Path) -> Source:
    """A text file, read whole once `input_file` allows it."""
    from tgc.limits import max_input_bytes

    path = Path(path)
    input_file(path)
    limit = max_input_bytes()
    try:
        with open(path, "rb") as f:
            data = f.read(limit + 1)  # a pipe, or a file that grows meanwhile, is read no further
        if len(data) > limit:
            raise TgcError(_too_large(path, limit), hint="raise the limit with TGC_MAX_INPUT_MB=N (docs/input.md)")
        return Source(str(path), data.decode("utf-8"))
    except OSError as exc:
        raise TgcError(f"cannot read {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise TgcError(f"cannot read {path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None


def input_file(path: Path) -> None:
    """A TgcError unless `path` is a file (or a pipe: `<(tgc plan ...)`) within tgc's input limit
    (limits.MAX_INPUT_MB, TGC_MAX_INPUT_MB overrides it): a device such as /dev/zero, or a folder,
    is refused before a byte is read; a pipe is read no further than the limit."""
    from tgc.limits import max_input_bytes

    try:
        found = path.stat()
    except FileNotFoundError:
        raise TgcError(f"no such file: {path}") from None
    except OSError as exc:
        raise TgcError(f"cannot read {path}: {exc.strerror or exc}") from None
    if not (stat.S_ISREG(found.st_mode) or stat.S_ISFIFO(found.st_mode)):
        kind = "a folder" if stat.S_ISDIR(found.st_mode) else "a device or socket"
        raise TgcError(f"{path} is {kind}, not a file", hint="give a regular file")
    limit = max_input_bytes()
    if found.st_size > limit:
        raise TgcError(_too_large(path, limit), hint="raise the limit with TGC_MAX_INPUT_MB=N (docs/input.md)")


def _too_large(path: Path, limit: int) -> str:
    return f"{path} is larger than {limit / 2**20:g} MB, the most tgc reads of an input file"


@dataclass(frozen=True)
class Span:
    """A 1-based line and column in a `Source`, with the length to underline."""

    source: Source = field(compare=False)
    line: int
    column: int
    length: int = 1

    def __str__(self) -> str:
        return f"{self.source.name}:{self.line}:{self.column}"


class TgcError(Exception):
    """A problem in the user's input: shown as one message, never as a traceback."""

    def __init__(self, message: str, span: Span | None = None, hint: str | None = None, where: str | None = None):
        super().__init__(message)
        self.message = message
        self.span = span
        self.hint = hint
        self.where = where

    @classmethod
    def in_file(cls, where, message: str, hint: str | None = None) -> "TgcError":
        """An error about a whole file or an entity in it (a scene), where no line applies."""
        return cls(message, hint=hint, where=str(where) if where else None)

    def __str__(self) -> str:
        return self.render()

    def render(self, level: str = "error") -> str:
        """The message, the offending line with a caret, the hint; characters that would change
        how a terminal shows the text (bidi overrides such as U+202E, other controls) escaped."""
        where = f"{self.span}: " if self.span else f"{self.where}: " if self.where else ""
        out = [printable(f"{where}{level}: {self.message}")]
        if self.span:
            text = self.span.source.line(self.span.line)
            if text:
                line, column = _escaped(text.expandtabs(1), self.span.column)
                shown, column = _clipped(line, column)
                out.append(f"  {shown}")
                out.append("  " + " " * (column - 1) + "^" * max(1, min(self.span.length, len(shown) - column + 1)))
        if self.hint:
            out.append(printable(f"hint: {self.hint}"))
        return "\n".join(out)


def _unsafe(c: str) -> bool:
    return unicodedata.category(c) in ("Cc", "Cf", "Zl", "Zp") and c != "\n"


def printable(text: str) -> str:
    """`text` with control and format characters (bidi overrides, zero-width ones) as \\uXXXX."""
    return "".join(f"\\u{ord(c):04x}" if _unsafe(c) else c for c in text)


def _escaped(line: str, column: int) -> tuple[str, int]:
    """`line` made printable, and where `column` lies in it."""
    shown = printable(line[: column - 1])
    return shown + printable(line[column - 1 :]), len(shown) + 1


SHOWN_LINE = 120  # characters of the offending line an error shows, around the caret


def _clipped(line: str, column: int) -> tuple[str, int]:
    """At most SHOWN_LINE characters of `line` around `column` ('...' where cut), and the
    column within them."""
    if len(line) <= SHOWN_LINE:
        return line, column
    start = max(0, min(column - 1 - SHOWN_LINE // 2, len(line) - SHOWN_LINE))
    head = "..." if start else ""
    tail = "..." if start + SHOWN_LINE < len(line) else ""
    return head + line[start : start + SHOWN_LINE] + tail, column - start + len(head)


STRICT_VARIABLE = "TGC_STRICT"  # set by `--strict`; the environment carries it to tgc's own children
_warned: set[str] = set()
_warnings_given = 0  # every warn() call, said or not: what a cache checks before it stores a value


def strict() -> bool:
    """Whether warnings are errors (`--strict`, or TGC_STRICT=1)."""
    return os.environ.get(STRICT_VARIABLE) == "1"


def forget_warnings() -> None:
    """Warnings said before are said again (a new command in the same process)."""
    _warned.clear()


def warnings_given() -> int:
    """How many warnings were given in this process so far (said, or said before and not again)."""
    return _warnings_given


def warn(message: str, span: Span | None = None, hint: str | None = None, where: str | None = None) -> None:
    """Input tgc can go on with but the user should know about, printed once on stderr at its
    position; under --strict it is a TgcError instead."""
    global _warnings_given
    _warnings_given += 1
    problem = TgcError(message, span, hint, where)
    if strict():
        problem.hint = ((hint + "; ") if hint else "") + "an error because of --strict"
        raise problem
    text = problem.render("warning")
    if text not in _warned:
        _warned.add(text)
        logging.getLogger("tgc").warning("%s", text)


def did_you_mean(name: str, known: Iterable[str]) -> str | None:
    """The hint for an unknown name: the nearest known names, or the known ones if few."""
    import difflib  # only where a name is unknown: not on every start

    known = sorted(set(known))
    close = difflib.get_close_matches(name, known, n=3, cutoff=0.6)
    if close:
        return "did you mean " + " or ".join(close) + "?"
    if 0 < len(known) <= 8:
        return "known: " + ", ".join(known)
    return None
