"""Writing output files the way the CLI does: all at once, never over an input."""

from __future__ import annotations

import os
import secrets
import stat
from typing import Iterable, Optional

from . import _core


def _same_file(a: str, b: str) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def refuse_input(path: str, inputs: Iterable[Optional[str]], what: str) -> None:
    """Raises ConfigError when ``path`` is one of the ``inputs`` (users' files are sacred)."""
    for source in inputs:
        if source and _same_file(path, source):
            raise _core.ConfigError(f"{path}: {what} would overwrite its input file {source}")


def write_file(path: str, data: bytes) -> None:
    """Writes ``data`` to ``path`` so that nobody sees a partial file.

    A regular file (or a new one) is written beside its target and renamed over it; through a
    symlink the file it points to is the target. A FIFO or a device is written to directly.
    Failures raise mrpp.Error with the CLI's message (``PATH: cannot open for writing``).
    """
    target = os.path.realpath(path)
    try:
        mode = os.stat(target).st_mode
    except FileNotFoundError:
        mode = None
    except OSError as e:
        raise _core.Error(f"{path}: cannot open for writing ({e.strerror})") from e
    if mode is not None and not stat.S_ISREG(mode):
        try:
            with open(target, "wb") as out:
                out.write(data)
        except OSError as e:
            raise _core.Error(f"{path}: cannot open for writing ({e.strerror})") from e
        return
    folder, name = os.path.split(target)
    temp = os.path.join(folder, f".{name}.{os.getpid()}-{secrets.token_hex(4)}.partial")
    try:
        # 0o666 less the umask, as for any new file; an existing file's mode is kept below.
        fd = os.open(temp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    except OSError as e:
        raise _core.Error(f"{path}: cannot open for writing ({e.strerror})") from e
    try:
        with os.fdopen(fd, "wb") as out:
            out.write(data)
        if mode is not None:
            os.chmod(temp, stat.S_IMODE(mode))
        os.replace(temp, target)
    except OSError as e:
        try:
            os.unlink(temp)
        except OSError:
            pass
        raise _core.Error(f"{path}: write failed ({e.strerror})") from e
    except BaseException:
        try:
            os.unlink(temp)
        except OSError:
            pass
        raise
