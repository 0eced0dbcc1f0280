"""MkDocs hook: the command reference of docs/cli.md is `tgc COMMAND --help` of every command,
generated from tgc's own parser at build time, so it cannot drift from the CLI."""

from __future__ import annotations

import os
import sys
from pathlib import Path

MARKER = "<!-- every command's --help -->"


def reference() -> str:
    os.environ["COLUMNS"] = "100"  # argparse wraps to the terminal; the page is one width
    from tgc.cli import build_parser, leaf_commands

    sections = []
    for name, parser in leaf_commands(build_parser()):
        sections.append(f"### `{name}`\n\n```text\n{parser.format_help().rstrip()}\n```\n")
    return "\n".join(sections)


def on_page_markdown(markdown: str, page, config, files) -> str:
    return markdown.replace(MARKER, reference()) if MARKER in markdown else markdown


def on_startup(command, dirty):
    """Run as the `mkdocs` script, Python puts the script's folder first on the path, and in a
    virtual environment that folder holds the `tgc` script, which the API pages' loader would
    take for the package: leave such folders out."""
    sys.path[:] = [entry for entry in sys.path if not (Path(entry or ".") / "tgc").is_file()]
