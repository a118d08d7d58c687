"""Which folders sailopt may replace, and one writer per result folder at a time.

The rule: sailopt replaces or deletes only what it wrote. A result folder carries a marker file
(:data:`MARKER_NAME`) written with it; ``run``, ``regenerate`` and ``report`` replace a folder only
if it is missing, empty, or carries the marker. They refuse a symlink, a folder that is not a
sailopt result, and any folder that holds the working directory, the home folder, the study file
or sailopt's own installation (``--out .`` or ``--out ..`` would otherwise be a request to delete
them). The hidden folders beside a result (the staging folder, the running study's points, the
lock file) are created by sailopt and carry the marker too, so they are removed only when they do.

Two runs into one folder at once: the second is refused while the first holds the folder's lock
(an OS advisory lock on a hidden file beside the result, released by the OS when the holding
process ends, also after SIGKILL), so no point file of the first run is lost or overwritten.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from .._version import __version__
from ..errors import StudyInputError

MARKER_NAME = ".sailopt-result"
"""File a result folder carries to say that sailopt wrote it (JSON: sailopt version, study)."""


def marker_text(study_name: str) -> str:
    """Content of the marker file: which program wrote the folder and for which study."""
    return json.dumps({"written_by": "sailopt", "sailopt": __version__, "study": study_name},
                      sort_keys=True) + "\n"


def is_owned(folder: Path) -> bool:
    """True when ``folder`` is a real folder (not a symlink) with sailopt's marker file in it."""
    marker = folder / MARKER_NAME
    if folder.is_symlink() or not folder.is_dir() or marker.is_symlink() or not marker.is_file():
        return False
    try:
        return json.loads(marker.read_text(encoding="utf-8")).get("written_by") == "sailopt"
    except (OSError, ValueError, AttributeError):
        return False


def _protected_folders(study_path: Path | None) -> list[Path]:
    """Folders no result folder may be, or contain: a result folder is deleted when replaced."""
    package = Path(__file__).resolve().parents[1]  # sailopt's own folder, without importing it
    found = [Path.cwd(), Path.home(), package, Path("/")]
    if study_path is not None:
        found.append(Path(study_path).resolve().parent)
    return [p.resolve() for p in found]


def _contains(folder: Path, inner: Path) -> bool:
    return inner == folder or folder in inner.parents


def check_output_folder(out: str | Path, option: str = "--out",
                        study_path: str | Path | None = None) -> Path:
    """Check that ``out`` is a folder sailopt may (re)write and return its absolute path.

    Parameters
    ----------
    out : str or Path
        The result folder asked for.
    option : str
        The option or field the user gave it with (named in the error).
    study_path : str or Path, optional
        The study file: a result folder may not contain it.

    Raises
    ------
    StudyInputError
        (exit 2) naming ``option``, the folder and what to do, when the folder is a symlink, not a
        folder, a non-empty folder without sailopt's marker, or holds a protected folder.
    """
    given = Path(out)
    if given.is_symlink():
        raise StudyInputError(f"{str(out)!r} is a symbolic link; sailopt writes a result only into "
                              "a real folder it owns: give the folder's own path or a new one",
                              option)
    path = Path(os.path.abspath(given))
    resolved = given.resolve()
    for protected in _protected_folders(Path(study_path) if study_path else None):
        if _contains(resolved, protected):
            raise StudyInputError(
                f"{str(out)!r} holds {str(protected)!r}; a result folder is replaced as a whole, "
                "so it must be a folder of its own: give a new folder such as results/<name>",
                option)
    if path.exists():
        if not path.is_dir():
            raise StudyInputError(f"{str(out)!r} exists and is not a folder", option)
        if any(path.iterdir()) and not is_owned(path):
            raise StudyInputError(
                f"{str(out)!r} is a folder that sailopt did not write (no {MARKER_NAME} marker) "
                "and is not empty; sailopt never replaces it: give a new or empty folder, or move "
                "its files away yourself", option)
    return path


def hidden_sibling(out: Path, suffix: str) -> Path:
    """A hidden path beside the result folder (``.<name>.<suffix>``), owned by sailopt."""
    return out.parent / f".{out.name}.{suffix}"


class OutputLock:
    """Exclusive lock on one result folder, held by a run while it computes and writes.

    An OS advisory lock (``fcntl.flock``; ``msvcrt.locking`` on Windows) on the hidden file
    ``.<name>.lock`` beside the folder, removed on release: the OS releases the lock when the
    process ends, however it ends, so a file left by a killed run is no stale lock. A second
    run is refused at once (exit 2), before it computes anything."""

    def __init__(self, out: Path, option: str = "--out"):
        self.out = Path(out)
        self.path = hidden_sibling(self.out, "lock")
        self.option = option
        self._fd: int | None = None

    def __enter__(self) -> OutputLock:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        while True:
            if self.path.is_symlink():
                raise StudyInputError(f"lock file {self.path.name!r} is a symbolic link; "
                                      "remove it", self.option)
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                _lock(fd)
            except OSError:
                os.close(fd)
                raise StudyInputError(
                    f"another sailopt run is writing {str(self.out)!r}; wait for it to finish or "
                    "give another folder", self.option) from None
            # the holder before us unlinks the file on release: a lock on an unlinked file
            # guards nothing, so take the lock again on the file now at the path
            try:
                if os.stat(self.path).st_ino == os.fstat(fd).st_ino:
                    self._fd = fd
                    return self
            except FileNotFoundError:
                pass
            _unlock(fd)
            os.close(fd)

    def __exit__(self, *exc) -> None:
        if self._fd is not None:
            try:  # removed while still held, so a newcomer creates (and locks) a fresh file
                os.unlink(self.path)
            except OSError:
                pass
            _unlock(self._fd)
            os.close(self._fd)
            self._fd = None


def _lock(fd: int) -> None:
    try:
        import fcntl
    except ImportError:  # Windows
        import msvcrt

        msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
        return
    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)


def _unlock(fd: int) -> None:
    try:
        import fcntl
    except ImportError:
        import msvcrt

        msvcrt.locking(fd, msvcrt.LK_UNLCK, 1)
        return
    fcntl.flock(fd, fcntl.LOCK_UN)
