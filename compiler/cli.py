"""The `tgc` command line: the commands of tgc.commands, registered in the order `tgc --help`
lists them. Heavy libraries (unified_planning) are imported by the commands that need them
only, and a run of one command registers (and imports) that command alone, so `tgc --help`
and `tgc plan` start fast."""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import sys

from tgc import __version__
from tgc.commands.common import EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_OK
from tgc.errors import STRICT_VARIABLE, TgcError, did_you_mean, forget_warnings

OUT_OF_MEMORY = (
    b"tgc: out of memory (exit 3)\nhint: a larger input than this machine (or its ulimit -v) holds; "
    b"SCRUB the problem, or give tgc more memory\n"
)
_RESERVE: bytearray | None = bytearray(1 << 22)  # freed to say so when memory has run out

# each module of tgc.commands registers the command of its name
COMMANDS = (
    "compile", "scene", "sample", "plan", "validate", "scrub", "planners", "sat", "bench", "train", "report", "suites",
    "serve",
)  # fmt: skip


class Parser(argparse.ArgumentParser):
    """argparse's parser, but a mistyped option is one line naming the nearest ones of the
    command given, not the whole usage text (argparse's own abbreviations still work)."""

    def parse_args(self, args=None, namespace=None):
        given = list(sys.argv[1:] if args is None else args)
        for _, command in leaf_commands(self):  # what a command's own error looks for mistyped options in
            command.given = given
        parsed, extra = self.parse_known_args(args, namespace)
        if extra:
            command = getattr(parsed, "command_parser", self)
            if not command.unknown_option(extra):
                command.error(f"unrecognized arguments: {' '.join(extra)}")
        return parsed

    def error(self, message: str):
        if message.startswith("the following arguments are required"):  # a mistyped one, most likely
            self.unknown_option(getattr(self, "given", []))
        super().error(message)

    def unknown_option(self, words: list[str]) -> bool:
        """Exit 2 with one line where `words` hold an option this command does not know."""
        known = {o for action in self._actions for o in action.option_strings}
        unknown = [w for w in words if w.startswith("-") and w.split("=")[0] not in known and w != "--"]
        unknown = [w for w in unknown if not any(k.startswith(w.split("=")[0]) for k in known)]  # abbreviations pass
        if not unknown:
            return False
        hint = did_you_mean(unknown[0].split("=")[0], known) or f"see {self.prog} --help"
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: unknown option {unknown[0]}; {hint}\n")
        return True


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The parser of every command, or where `argv` names a command first, of that one alone
    (what parses `argv` the same: a command's options are its own)."""
    parser = Parser(
        prog="tgc",
        description="tgc, the Taskography compiler: planning domains in YAML or PDDL, compiled through "
        "one IR to PDDL and unified-planning problems.",
    )
    parser.add_argument("--version", action="version", version=f"tgc {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    commands.required = True
    named = [argv[0]] if argv and argv[0] in COMMANDS else COMMANDS
    for name in named:
        importlib.import_module(f"tgc.commands.{name}").register(commands)
    _add_common_options(parser)
    for _, command in leaf_commands(parser):
        command.set_defaults(command_parser=command)
    return parser


def leaf_commands(parser: argparse.ArgumentParser, prefix: str = "tgc"):
    """(name, parser) of every command that takes no subcommand (`tgc plan`, `tgc scene info`),
    in the order --help lists them; argparse has no public walk of its subparsers."""
    groups = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not groups:
        yield prefix, parser
    for group in groups:
        for name, sub in group.choices.items():
            yield from leaf_commands(sub, f"{prefix} {name}")


def _add_common_options(parser: argparse.ArgumentParser) -> None:
    """-v/--verbose and --strict on every command."""
    for _, command in leaf_commands(parser):
        command.add_argument(
            "-v", "--verbose", action="count", default=0, help="say on stderr what tgc does (-vv: also what it runs)"
        )
        command.add_argument(
            "--strict", action="store_true", help="make every warning an error (exit 2): for CI and benchmarks"
        )


def _logging(verbosity: int) -> None:
    """tgc's log on stderr: warnings only by default, -v what it does, -vv the commands it runs."""
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("tgc: %(message)s"))
    root = logging.getLogger("tgc")
    root.handlers[:] = [handler]
    root.setLevel({0: logging.WARNING, 1: logging.INFO}.get(verbosity, logging.DEBUG))
    root.propagate = False


def run() -> None:
    """The `tgc` process (its console script and `python -m tgc`): main, its process ending as
    soon as the command's output is out (commands.common.finished)."""
    from tgc.commands import common

    common.ENDS_PROCESS = True
    sys.exit(main())


def main(argv: list[str] | None = None) -> int:
    try:
        args = build_parser(sys.argv[1:] if argv is None else argv).parse_args(argv)
    except TgcError as exc:  # an argument type's own check (an --out tgc cannot write)
        print(exc.render(), file=sys.stderr)
        return EXIT_BAD_INPUT
    _logging(getattr(args, "verbose", 0))
    forget_warnings()  # each command says its warnings once, also where main runs again in one process
    was_strict = os.environ.get(STRICT_VARIABLE)
    if getattr(args, "strict", False):
        os.environ[STRICT_VARIABLE] = "1"  # tgc's own children (bench's jobs) are strict too
    try:
        return args.run(args)
    except TgcError as exc:
        print(exc.render(), file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except MemoryError:  # said with memory set aside for it: the handler must not run out too
        global _RESERVE
        _RESERVE = None
        os.write(2, OUT_OF_MEMORY)
        return EXIT_INTERNAL
    except BrokenPipeError:  # the reader went away (tgc suites | head): not an error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except Exception as exc:  # a bug in tgc, not in the input: say so in one line
        if os.environ.get("TGC_DEBUG"):
            raise
        print(
            f"tgc: internal error: {type(exc).__name__}: {exc}\n"
            "hint: this is a bug in tgc; rerun with TGC_DEBUG=1 for the traceback and report it",
            file=sys.stderr,
        )
        return EXIT_INTERNAL
    finally:  # main called in a process that goes on (tests, a notebook) leaves it as it was
        if was_strict is None:
            os.environ.pop(STRICT_VARIABLE, None)
        else:
            os.environ[STRICT_VARIABLE] = was_strict
