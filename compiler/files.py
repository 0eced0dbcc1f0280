"""Writing outputs all or none: a failure (a full disk, `ulimit -f`, a read-only folder, a kill)
never leaves a half-written file or a mix of two runs' files behind, and says what went wrong.

Every file is staged beside its destination (`.NAME.PID.XXXX.tmp`) and renamed into place; a
folder tgc owns whole (a suite of `tgc sample`) is staged as a sibling folder and swapped in
with one rename. What a killed run left (its staged files, a swapped-out folder) is cleaned up
by the next run that writes there."""

from __future__ import annotations

import errno
import os
import shutil
import tempfile
from pathlib import Path

from tgc.errors import TgcError

STAGED = ".tmp"


def _mode(folder: bool = False) -> int:
    """What an ordinary open() (mkdir()) would give: 0666 (0777) less the umask (mkstemp's 0600
    would hide a user's outputs from the group the umask shares them with). The umask is read
    from /proc where Linux shows it: setting it to read it back would hand a thread that creates
    a file meanwhile (the planners' forks) a umask of 0."""
    full = 0o777 if folder else 0o666
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return full & ~int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    umask = os.umask(0)
    os.umask(umask)
    return full & ~umask


def cannot_write(path: Path, error: OSError) -> TgcError:
    reason = "the file would be larger than this process may write (ulimit -f)" if error.errno == errno.EFBIG else None
    return TgcError(
        f"cannot write {path}: {reason or error.strerror or error}",
        hint="nothing was written; give another --out, or free the space or permission it needs",
    )


def check_output(path: str | Path, folder: bool) -> Path:
    """`path` as an output tgc can write (a file, or a `folder`), checked before any work: its
    folder exists or can be made, and a file can be created there; else a TgcError naming the
    path and why. An existing folder where a file is meant (`plan --out .`), a file or a device
    where a folder is, and a device where a file is (`/dev/null`) are refused."""
    path = Path(path)
    if path.exists() or path.is_symlink():
        if folder and not path.is_dir():
            raise TgcError(f"--out {path}: it is a file, and a folder is meant", hint="give a folder (new or existing)")
        if not folder and path.is_dir():
            raise TgcError(
                f"--out {path}: it is a folder, and a file is meant", hint=f"give a file name, e.g. {path}/out"
            )
        if not folder and not path.is_file():
            raise TgcError(f"--out {path}: not a regular file (a device or a pipe)", hint="give a file to write")
    where = path if folder and path.is_dir() else path.parent
    existing = where
    while not existing.exists():  # what will be made: its nearest existing ancestor must be a writable folder
        existing = existing.parent
    if not existing.is_dir():
        raise TgcError(f"--out {path}: {existing} is not a folder")
    try:
        fd, probe = tempfile.mkstemp(dir=existing, prefix=".tgc-probe.", suffix=STAGED)
        os.close(fd)
        os.unlink(probe)
    except OSError as error:
        raise TgcError(
            f"--out {path}: cannot write in {existing}: {error.strerror or error}",
            hint="give an --out in a folder you can write to",
        ) from None
    return path


def process_alive(pid: int) -> bool:
    """Whether a process of this machine with that id runs (one of another user counts)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass
    return True


def _own_leftovers(folder: Path, name: str) -> list[Path]:
    """What runs of tgc that are gone left staged beside `name` in `folder`."""
    found = []
    for path in folder.glob(f".{name}.*"):
        parts = path.name[len(name) + 2 :].split(".")
        if (
            parts
            and parts[0].isdigit()
            and not process_alive(int(parts[0]))
            and (path.name.endswith(STAGED) or ".old" in path.name)
        ):
            found.append(path)
    return found


def _stage(path: Path, content: str | bytes, mode: int) -> Path:
    """`content` in a staged file beside `path` (removed again where writing fails)."""
    fd, staged = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.{os.getpid()}.", suffix=STAGED)
    try:
        os.fchmod(fd, mode)
        with os.fdopen(fd, "wb") as f:
            f.write(content.encode("utf-8") if isinstance(content, str) else content)
            f.flush()
            os.fsync(f.fileno())
    except BaseException:
        os.unlink(staged)
        raise
    return Path(staged)


def write_files(out_dir: Path, files: dict[str, str | bytes]) -> None:
    """Write all `files` (names may hold subfolders) below `out_dir`, or none of them: staged
    beside their destinations, then renamed into place; where a rename fails, those renamed
    already are put back as they were. A TgcError says what failed."""
    try:
        _write(Path(out_dir), files)
    except OSError as error:
        raise cannot_write(Path(out_dir), error) from None


def _write(out_dir: Path, files: dict[str, str | bytes]) -> None:
    mode = _mode()
    staged: list[tuple[Path, Path]] = []
    backups: list[tuple[Path, Path]] = []  # (final, its earlier content moved aside)
    try:
        for name, content in files.items():
            final = out_dir / name
            final.parent.mkdir(parents=True, exist_ok=True)
            for leftover in _own_leftovers(final.parent, final.name):
                leftover.unlink(missing_ok=True)
            staged.append((_stage(final, content, mode), final))
        if len(staged) == 1:  # one rename replaces it whole: nothing to put back
            os.replace(*staged[0])
            staged.clear()
            return
        for _, final in staged:
            if final.exists() and not final.is_dir():
                backup = final.with_name(f".{final.name}.{os.getpid()}.old{STAGED}")
                os.replace(final, backup)
                backups.append((final, backup))
        for tmp, final in staged:
            os.replace(tmp, final)
        staged.clear()
    except OSError:
        for final, backup in backups:  # the earlier files, as they were
            os.replace(backup, final)
        backups.clear()
        raise
    finally:
        for tmp, _ in staged:
            tmp.unlink(missing_ok=True)
        for _, backup in backups:
            backup.unlink(missing_ok=True)


def write_folder(out: Path, files: dict[str, str | bytes]) -> None:
    """A folder tgc owns whole (a sampled suite), replaced at once: staged as a sibling folder and
    swapped in with one rename, so the old folder stays whole until the new one is complete. A
    folder that is not one tgc wrote (no manifest.json) and not empty is refused."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    for leftover in _own_leftovers(out.parent, out.name):
        if ".old" in leftover.name and not out.exists():
            os.replace(leftover, out)  # a run killed between its two renames: the old folder comes back
        else:
            shutil.rmtree(leftover, ignore_errors=True)
    if out.is_dir() and any(out.iterdir()) and not (out / "manifest.json").is_file():
        raise TgcError(
            f"--out {out}: the folder holds files tgc did not write (no manifest.json)",
            hint="give a new or empty folder, or a suite folder of an earlier `tgc sample`",
        )
    staged = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}.{os.getpid()}.", suffix=STAGED))
    old = out.with_name(f".{out.name}.{os.getpid()}.old")
    try:
        os.chmod(staged, _mode(folder=True))
        _write(staged, files)
        if out.exists():
            os.replace(out, old)
        try:
            os.replace(staged, out)
        except OSError:
            if old.exists():
                os.replace(old, out)
            raise
    except OSError as error:
        raise cannot_write(out, error) from None
    finally:
        shutil.rmtree(staged, ignore_errors=True)
        shutil.rmtree(old, ignore_errors=True)
