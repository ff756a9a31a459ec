"""Files written whole: a temporary file next to the target, then a rename, so a reader (a restart, a
parallel run sharing a cache) sees the old file or the new one, never half of one."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO


def _process_umask() -> int:
    """The umask, read once at import (os.umask sets it while reading it, for the whole process)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


_UMASK = _process_umask()


def write_atomically(path: Path, write: Callable[[BinaryIO], None]) -> None:
    """`write` fills the temporary file; it then takes `path`'s place, with an ordinary new file's
    permissions (mkstemp makes it private). An OSError leaves no temporary file behind."""
    path = Path(path)
    fd, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
        os.chmod(temporary, 0o666 & ~_UMASK)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
