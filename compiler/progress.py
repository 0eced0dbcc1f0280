"""One progress bar for the long commands (sample, bench, train): tqdm on stderr, shown on a
terminal only and never with --quiet, so pipes and logs stay clean."""

from __future__ import annotations

import sys


def progress_bar(total: int | None, unit: str, quiet: bool = False, **options):
    """A tqdm bar (a silent one where it is not shown): update(), set_postfix() and close() work either way."""
    from tqdm import tqdm

    shown = not quiet and sys.stderr.isatty()
    return tqdm(total=total, unit=unit, file=sys.stderr, dynamic_ncols=True, disable=not shown, **options)
