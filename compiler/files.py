"""Writing outputs so that a failure never leaves a half-written file behind."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def _mode() -> int:
    """What an ordinary open() would give a new file: 0666 less the umask (mkstemp's 0600 would
    hide a user's outputs from the group the umask shares them with). The umask is read from
    /proc where Linux shows it: setting it to read it back would hand a thread that creates a
    file meanwhile (the planners' forks) a umask of 0."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return 0o666 & ~int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def write_files(out_dir: Path, files: dict[str, str]) -> None:
    """Write all files (names may hold subfolders) or none of them: each goes to a temporary
    file beside its destination first, and all are renamed into place at the end."""
    staged, mode = [], _mode()
    try:
        for name, text in files.items():
            final = out_dir / name
            final.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=final.parent, prefix=f".{final.name}.", suffix=".tmp")
            os.fchmod(fd, mode)
            with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
                f.write(text)
            staged.append((tmp, final))
        for tmp, final in staged:
            os.replace(tmp, final)
    finally:
        for tmp, _ in staged:
            if os.path.exists(tmp):
                os.unlink(tmp)
