"""Atomic file writes: a temporary file in the target's directory, fsync, then a rename."""

from __future__ import annotations

import contextlib
import os
import secrets
from pathlib import Path

from domain.errors import StoreError


def new_temp(target: Path) -> tuple[int, Path]:
    """A new empty file beside ``target`` (mode 0666 less the umask, as ``open`` would give),
    opened for writing: (file descriptor, path)."""
    for _ in range(100):
        tmp = target.parent / f".{target.name}.{secrets.token_hex(4)}.tmp"
        try:
            return os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666), tmp
        except FileExistsError:
            continue
    raise FileExistsError(f"no free temporary name beside {target}")


def write_atomic(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and ``os.replace``: the target is
    either its old content or the new one, never a mixture, and is left alone on failure.
    An existing target keeps its permissions."""
    target = Path(path)
    try:
        mode = target.stat().st_mode & 0o777 if target.exists() else None
        fd, tmp = new_temp(target)
    except OSError as e:
        raise StoreError(f"cannot write {target}: {e}") from e
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        if mode is not None:
            os.chmod(tmp, mode)
        os.replace(tmp, target)
    except OSError as e:
        raise StoreError(f"cannot write {target}: {e}; the file was left unchanged") from e
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
    fsync_dir(target.parent)


def fsync_dir(directory: Path) -> None:
    """Make a rename in ``directory`` durable (best effort: not every platform allows it)."""
    with contextlib.suppress(OSError):
        fd = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
