"""Outputs that appear whole or not at all: staged temp files renamed into place (issue 20).

A reader must never find a verdict, dossier or solver output that looks complete but belongs to
a failed or interrupted run. Every file is written under a temporary name in its own folder (so
the rename is atomic on one file system) and renamed only when every file of the set is written;
on failure the temporary files are removed and the earlier run's files are renamed ``*.stale``.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterable
from pathlib import Path

STALE_SUFFIX = ".stale"


def temp_path(final: Path) -> Path:
    """A temporary sibling of ``final`` with the same suffix (writers that look at it still work)."""
    final = Path(final)
    return final.with_name(f".{final.stem}.partial-{os.getpid()}{final.suffix}")


class Staged:
    """Collect temporary files; ``commit()`` renames them all into place.

    Use as a context manager: leaving it by an exception removes every temporary file, so a
    failed set leaves nothing behind under a final name.
    """

    def __init__(self) -> None:
        self._pairs: list[tuple[Path, Path]] = []

    def path(self, final: Path) -> Path:
        """Where to write ``final`` for now (its folder is created)."""
        final = Path(final)
        try:
            final.parent.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise OSError(
                f"cannot write {final}: {final.parent} cannot be created ({err.strerror})"
            ) from None
        if final.is_dir():
            raise OSError(f"cannot write {final}: it is a folder")
        tmp = temp_path(final)
        self._pairs.append((tmp, final))
        return tmp

    def commit(self) -> list[Path]:
        for tmp, final in self._pairs:
            os.replace(tmp, final)
        done = [f for _, f in self._pairs]
        self._pairs = []
        return done

    def discard(self) -> None:
        for tmp, _ in self._pairs:
            tmp.unlink(missing_ok=True)
        self._pairs = []

    def __enter__(self) -> Staged:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is not None:
            self.discard()


def mark_stale(paths: Iterable[Path]) -> list[Path]:
    """Rename each existing file to ``<name>.stale`` (replacing an older one); return the new names.

    Used when a run fails or does not produce a file: an earlier run's verdict must not sit
    under the name the failed run would have written.
    """
    out = []
    for p in paths:
        p = Path(p)
        if p.is_file():
            stale = p.with_name(p.name + STALE_SUFFIX)
            try:
                os.replace(p, stale)
            except OSError:
                continue
            out.append(stale)
    return out


def ensure_writable(folder: Path) -> Path:
    """Create ``folder`` if needed and write and remove a file in it: an OSError naming the folder
    now, not after the compute whose results it would hold."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise OSError(f"cannot write into {folder}: it exists and is not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".pedcert-write-test-"):
            pass
    except OSError as err:
        raise OSError(f"cannot write into {folder}: {err.strerror or err}") from None
    return folder
