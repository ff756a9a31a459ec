"""Checkpoint files: the whole state of a run at one host step, with the case it belongs to.

A checkpoint is one uncompressed NumPy .npz archive (read without pickle): the resolved case as JSON,
the host's loop and body states, and one opaque byte string per backend (its `checkpoint()`).
Written atomically: a temporary file next to the target, then a rename."""

from __future__ import annotations

import io
import json
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .errors import OrcawindError
from .io.atomic import write_atomically

FORMAT = 3  # 3: the turbine loads held over the last step; 2: the host's and the lumped mooring's states per
# group of bodies and of lines
FREE_SECTIONS = ("output",)  # what a restart may change: where and what it records


class CheckpointError(OrcawindError):
    """A checkpoint cannot be written, read, or does not belong to the case."""


def pack(values: Mapping[str, Any]) -> bytes:
    """Arrays and numbers as bytes (a backend's state), every value kept bit for bit."""
    buffer = io.BytesIO()
    np.savez(buffer, **{k: np.asarray(v) for k, v in values.items()})
    return buffer.getvalue()


def unpack(data: bytes) -> dict[str, np.ndarray]:
    with np.load(io.BytesIO(data), allow_pickle=False) as archive:
        return {k: archive[k] for k in archive.files}


def case_text(data: Mapping) -> str:
    """The resolved case as canonical JSON: what a checkpoint stores and compares."""
    return json.dumps(data, sort_keys=True, default=str)


def write(path: Path, case_data: Mapping, arrays: Mapping[str, np.ndarray]) -> None:
    """Writes the checkpoint atomically: a reader sees the old file or the new one, never half of one."""
    path = Path(path)
    content = {"format": np.array(FORMAT), "case": np.frombuffer(case_text(case_data).encode(), np.uint8)}
    content.update(arrays)
    try:
        write_atomically(path, lambda f: np.savez(f, **content))
    except OSError as exc:
        raise CheckpointError(f"cannot write the checkpoint {path}: {exc.strerror or exc}") from None


def read(path: Path) -> dict[str, np.ndarray]:
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as archive:
            content = {k: archive[k] for k in archive.files}
    except FileNotFoundError:
        raise CheckpointError(f"no checkpoint file {path}") from None
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise CheckpointError(f"{path}: not an orcawind checkpoint ({exc})") from None
    if "format" not in content or "case" not in content:
        raise CheckpointError(f"{path}: not an orcawind checkpoint (no format and case entries)")
    if int(content["format"]) != FORMAT:
        raise CheckpointError(f"{path}: checkpoint format {int(content['format'])}, this orcawind reads {FORMAT}")
    return content


def _flat(node: Any, prefix: str = "") -> dict[str, Any]:
    if isinstance(node, dict):
        out: dict[str, Any] = {}
        for k, v in node.items():
            out.update(_flat(v, f"{prefix}.{k}" if prefix else str(k)))
        return out
    if isinstance(node, list) and any(isinstance(v, dict) for v in node):
        out = {}
        for i, v in enumerate(node):
            out.update(_flat(v, f"{prefix}[{i}]"))
        return out
    return {prefix: node}


def check_case(path: Path, saved_case: np.ndarray, data: Mapping, file: str) -> None:
    """Refuses to continue a checkpoint with another case, naming the keys that differ."""
    saved = {k: v for k, v in _flat(json.loads(saved_case.tobytes().decode())).items()}
    now = _flat(json.loads(case_text(data)))

    def kept(key: str) -> bool:
        return key.split(".")[0].split("[")[0] not in FREE_SECTIONS

    differ = sorted(k for k in set(saved) | set(now) if kept(k) and saved.get(k, "(unset)") != now.get(k, "(unset)"))
    if differ:
        shown = "; ".join(
            f"{k}: checkpoint {saved.get(k, '(unset)')!r}, case {now.get(k, '(unset)')!r}" for k in differ[:5]
        )
        more = f" (and {len(differ) - 5} more)" if len(differ) > 5 else ""
        raise CheckpointError(f"{path} was written by another case than {file}: {shown}{more}")
