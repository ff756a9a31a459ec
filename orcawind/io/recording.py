"""MCAP recordings: one JSON message per output time on topic /channels, channel units and the
resolved case as metadata, so a recording alone tells what was run."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from mcap.reader import make_reader
from mcap.well_known import MessageEncoding, SchemaEncoding
from mcap.writer import CompressionType, Writer

from ..errors import OrcawindError

TOPIC = "/channels"


class Recorder:
    """Streams samples to an MCAP file as the run goes, so an aborted run keeps what it wrote."""

    def __init__(self, path: Path, names: list[str], units: list[str], case: dict):
        from .. import __version__

        self.path = Path(path)
        self.names = list(names)
        try:
            self._file = open(self.path, "wb")
        except OSError as exc:
            raise OrcawindError(f"{self.path}: cannot write the recording: {exc.strerror}") from None
        self._writer = Writer(self._file, compression=CompressionType.ZSTD)
        self._writer.start(profile="", library=f"orcawind {__version__}")
        schema = {
            "type": "object",
            "properties": {n: {"type": "number", "description": u} for n, u in zip(names, units)},
        }
        sid = self._writer.register_schema("orcawind.Sample", SchemaEncoding.JSONSchema, json.dumps(schema).encode())
        self._channel = self._writer.register_channel(TOPIC, MessageEncoding.JSON, sid)
        self._writer.add_metadata("orcawind.channels", {"names": json.dumps(names), "units": json.dumps(units)})
        self._writer.add_metadata("orcawind.case", {"json": json.dumps(case, default=str)})
        self._count = 0

    def write(self, t: float, values) -> None:
        stamp = int(round(t * 1e9))
        data = json.dumps(dict(zip(self.names, values))).encode()
        self._writer.add_message(self._channel, log_time=stamp, data=data, publish_time=stamp, sequence=self._count)
        self._count += 1

    def close(self) -> None:
        self._writer.finish()
        self._file.close()


@dataclass
class Recording:
    names: list[str]
    units: dict[str, str]
    channels: dict[str, np.ndarray]
    case: dict


def read_recording(path: str | Path) -> Recording:
    path = Path(path)
    try:
        f = open(path, "rb")
    except OSError as exc:
        raise OrcawindError(f"{path}: cannot open: {exc.strerror}") from None
    with f:
        try:
            reader = make_reader(f)
            meta = {m.name: m.metadata for m in reader.iter_metadata()}
            f.seek(0)
            rows = [json.loads(msg.data) for _, _, msg in make_reader(f).iter_messages(topics=[TOPIC])]
        except Exception as exc:  # the mcap library raises many kinds on a bad file
            raise OrcawindError(f"{path}: not a readable MCAP recording ({exc})") from None
    if "orcawind.channels" not in meta:
        raise OrcawindError(f"{path}: not an orcawind recording (no orcawind.channels metadata)")
    names = json.loads(meta["orcawind.channels"]["names"])
    units = dict(zip(names, json.loads(meta["orcawind.channels"]["units"])))
    channels = {n: np.array([r.get(n, np.nan) for r in rows], dtype=float) for n in names}
    case = json.loads(meta.get("orcawind.case", {}).get("json", "{}"))
    return Recording(names, units, channels, case)
