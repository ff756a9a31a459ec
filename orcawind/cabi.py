"""orcawind's C libraries through cffi's ABI mode: the declarations come from the installed header's
block between `/* cffi-begin */` and `/* cffi-end */`, so that header and binding cannot drift apart."""

from __future__ import annotations

import re
from pathlib import Path

import cffi


def load(header: Path, library: str | Path) -> tuple[cffi.FFI, object]:
    """The FFI declared from `header` and the library opened at `library`."""
    block = re.search(r"/\* cffi-begin \*/(.*)/\* cffi-end \*/", Path(header).read_text(), re.S)
    if block is None:
        raise RuntimeError(f"{header}: no cffi-begin/cffi-end block")
    ffi = cffi.FFI()
    ffi.cdef(block.group(1))
    return ffi, ffi.dlopen(str(library))
