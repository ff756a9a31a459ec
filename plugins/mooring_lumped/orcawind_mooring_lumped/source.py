"""What both mooring backends read from a case: the MoorDyn file, the water depth, the body that
Vessel and Coupled points ride on."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from orcawind.io.data import resolve
from orcawind.io.moordyn import MoorDynFile, read_moordyn
from orcawind.io.openfast import DeckFile
from orcawind.plugins import BackendContext
from orcawind.schema import Option

OPTIONS = {
    "file": Option(
        "string",
        "rosco:IEA-15-240-RWT-UMaineSemi",
        "MoorDyn input file (relative to the case), or `rosco:NAME` for the MooringFile of that OpenFAST deck",
    ),
    "body": Option(
        "string", "", "the body Vessel and Coupled points ride on; default the first free body, else the first"
    ),
    "depth": Option(
        "number", None, "water depth; default the file's WtrDpth, else the OpenFAST deck's", "m", positive=True
    ),
}


@dataclass
class MooringSource:
    path: Path
    file: MoorDynFile
    depth: float
    body: str  # where Vessel and Coupled points ride


def mooring_source(ctx: BackendContext) -> MooringSource:
    opts, case = ctx.options, ctx.case
    path, deck = resolve(opts["file"], ctx.case_dir), None
    if path.suffix == ".fst":  # an OpenFAST deck: its MooringFile, and its depth as the default
        deck, path = path, DeckFile(path).file("MooringFile")
    if not path.is_file():
        raise ctx.error("file", f"no such MoorDyn file {str(path)!r}")
    md = read_moordyn(path)
    depth = opts["depth"] or md.option("WtrDpth") or (DeckFile(deck).number("WtrDpth") if deck else None)
    if depth is None:
        raise ctx.error("depth", f"{path} gives no WtrDpth; set the water depth here")
    names = [b.name for b in case.bodies]
    body = opts["body"] or next((b.name for b in case.bodies if b.motion is None), names[0])
    if body not in names:
        raise ctx.error("body", f"no body named {body!r} (bodies: {', '.join(names)})")
    return MooringSource(path, md, depth, body)
