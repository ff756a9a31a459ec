"""MoorDyn input files (v2, and v1's column names): line types, points, lines, options, outputs.

Tables are read by their column names, so either version's order works; a section ends at the
next line of dashes. Errors name the file and the line."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import DeckError

# column name (lower case) -> field, for each table
LINE_TYPE_COLUMNS = {
    "name": "name",
    "linetype": "name",
    "diam": "diameter",
    "massden": "mass_per_length",
    "ea": "ea",
    "ba/-zeta": "damping",
    "ba": "damping",
    "ei": "ei",
    "cd": "cd",
    "cdn": "cd",
    "ca": "ca",
    "can": "ca",
    "cdax": "cd_axial",
    "cdt": "cd_axial",
    "caax": "ca_axial",
    "cat": "ca_axial",
}
POINT_COLUMNS = {
    "id": "id",
    "node": "id",
    "point": "id",
    "type": "attachment",
    "attachment": "attachment",
    "x": "x",
    "y": "y",
    "z": "z",
    "m": "mass",
    "mass": "mass",
    "v": "volume",
    "volume": "volume",
    "cda": "drag_area",
    "ca": "added_mass",
}
LINE_COLUMNS = {
    "id": "id",
    "line": "id",
    "linetype": "type",
    "attacha": "point_a",
    "nodeanch": "point_a",
    "attachb": "point_b",
    "nodefair": "point_b",
    "unstrlen": "length",
    "numsegs": "segments",
}
SECTIONS = {
    "line types": "line_types",
    "line dictionary": "line_types",
    "points": "points",
    "connection properties": "points",
    "node properties": "points",
    "lines": "lines",
    "line properties": "lines",
    "options": "options",
    "solver options": "options",
    "outputs": "outputs",
}
IGNORED_SECTIONS = (
    "moordyn",
    "need this line",
    "rod types",
    "rods",
    "bodies",
    "body list",
    "failure",
    "external loads",
)


@dataclass
class LineType:
    name: str
    diameter: float  # m
    mass_per_length: float  # kg/m
    ea: float  # N
    damping: float  # BA (N s), or negative: a damping ratio
    cd: float
    ca: float
    cd_axial: float
    ca_axial: float
    ei: float = 0.0
    table: tuple[tuple[float, ...], tuple[float, ...]] | None = None  # (strain, tension) when EA names a file


@dataclass
class Point:
    id: int
    attachment: str  # lower case: fixed, vessel, coupled, free, bodyN, ...
    position: tuple[float, float, float]  # m: global, or relative to the body for vessel/body points
    mass: float = 0.0
    volume: float = 0.0
    drag_area: float = 0.0
    added_mass: float = 0.0
    line: int = 0  # where it was read


@dataclass
class Line:
    id: int
    type: str
    point_a: int
    point_b: int
    length: float
    segments: int
    line: int = 0


@dataclass
class MoorDynFile:
    path: Path
    line_types: dict[str, LineType] = field(default_factory=dict)
    points: dict[int, Point] = field(default_factory=dict)
    lines: list[Line] = field(default_factory=list)
    options: dict[str, str] = field(default_factory=dict)
    outputs: list[str] = field(default_factory=list)

    def option(self, name: str, default: float | None = None) -> float | None:
        """A numeric solver option by name (case-insensitive), or `default`."""
        for key, value in self.options.items():
            if key.lower() == name.lower():
                try:
                    return float(value)
                except ValueError:
                    raise DeckError(str(self.path), f"option {key}: expected a number, got {value!r}") from None
        return default


def _section(line: str) -> str | None:
    """The section a header line of dashes opens ('' for an unknown one), or None if not a header."""
    if not line.lstrip().startswith("---"):
        return None
    title = re.sub(r"[-=]+", " ", line).strip().lower()
    if not title:
        return None
    for name, key in SECTIONS.items():
        if title == name or title.startswith(name + " ") or title.startswith(name + "("):
            return key
    return "" if any(title.startswith(s) for s in IGNORED_SECTIONS) else f"?{title}"


def _table(path: Path, rows: list[tuple[int, str]], columns: dict[str, str], what: str) -> list[dict]:
    """Rows after a line of column names and a line of units, as {field: token}."""
    if len(rows) < 2:
        raise DeckError(
            str(path), f"{what}: expected a line of column names and a line of units", rows[0][0] if rows else None
        )
    number, header = rows[0]
    names = [columns.get(token.lower()) for token in header.split()]
    out = []
    for number, text in rows[2:]:
        tokens = text.split()
        if len(tokens) < sum(1 for n in names if n):
            raise DeckError(
                str(path), f"{what}: expected {len(names)} columns ({header.strip()}), got '{text.strip()}'", number
            )
        row = {name: token for name, token in zip(names, tokens) if name}
        row["_line"] = number
        out.append(row)
    return out


def _number(path: Path, row: dict, key: str, what: str, integer: bool = False) -> float:
    if key not in row:
        raise DeckError(str(path), f"{what}: no '{key}' column", row["_line"])
    try:
        value = float(row[key].replace("D", "E").replace("d", "e"))
    except ValueError:
        raise DeckError(str(path), f"{what}: {key} must be a number, got {row[key]!r}", row["_line"]) from None
    if integer and value != int(value):
        raise DeckError(str(path), f"{what}: {key} must be an integer, got {row[key]!r}", row["_line"])
    return value


def read_tension_strain(path: Path, where: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """A line type's tension-strain table: rows of strain (-) and tension (N); lines that are not two
    numbers (headers) are skipped. Strains >= 0 and increasing, tensions >= 0, two rows at least."""
    try:
        lines = path.read_text(errors="replace").splitlines()
    except OSError as exc:
        raise DeckError(str(path), f"cannot read the tension-strain table named at {where}: {exc.strerror}") from None
    strain, tension = [], []
    for number, text in enumerate(lines, 1):
        tokens = text.replace(",", " ").split()
        if len(tokens) < 2:
            continue
        try:
            e, t = float(tokens[0]), float(tokens[1])
        except ValueError:
            continue
        if e < 0 or t < 0 or (strain and e <= strain[-1]):
            raise DeckError(
                str(path), f"expected increasing strains >= 0 and tensions >= 0, got '{text.strip()}'", number
            )
        strain.append(e)
        tension.append(t)
    if len(strain) < 2:
        raise DeckError(str(path), "a tension-strain table needs at least two rows of strain and tension")
    return tuple(strain), tuple(tension)


def read_moordyn(path: str | Path) -> MoorDynFile:
    path = Path(path)
    try:
        lines = path.read_text(errors="replace").splitlines()
    except OSError as exc:
        raise DeckError(str(path), f"cannot read the MoorDyn file: {exc.strerror}") from None
    groups: dict[str, list[tuple[int, str]]] = {}
    current = None
    for number, text in enumerate(lines, 1):
        section = _section(text)
        if section is not None:
            if section.startswith("?"):
                raise DeckError(str(path), f"unknown section '{section[1:]}'", number)
            current = section or None
            if current:
                groups.setdefault(current, [])
            continue
        if current and text.strip() and not text.strip().startswith("#"):
            if current == "outputs" and text.strip().upper() == "END":
                current = None
                continue
            groups[current].append((number, text))
    out = MoorDynFile(path)
    for key in ("line_types", "points", "lines"):
        if key not in groups:
            raise DeckError(str(path), f"no {key.replace('_', ' ').upper()} section")
    for row in _table(path, groups["line_types"], LINE_TYPE_COLUMNS, "line types"):
        what = f"line type {row.get('name', '?')}"
        table = None
        if "ea" in row and not re.match(r"^[-+0-9.]", row["ea"]):
            table = read_tension_strain(path.parent / row["ea"], f"{path}:{row['_line']}")
            row["ea"] = repr(table[1][-1] / table[0][-1]) if table[0][-1] > 0 else "1"  # MoorDyn: the last secant
        keys = ("diameter", "mass_per_length", "ea", "damping", "cd", "ca", "cd_axial", "ca_axial")
        values = {k: _number(path, row, k, what) for k in keys}
        values["ei"] = _number(path, row, "ei", what) if "ei" in row else 0.0
        out.line_types[row["name"]] = LineType(row["name"], **values, table=table)
    for row in _table(path, groups["points"], POINT_COLUMNS, "points"):
        what = f"point {row.get('id', '?')}"
        number = int(_number(path, row, "id", what, integer=True))
        attachment = row.get("attachment", "").lower()
        if not re.fullmatch(r"fixed|anchor|vessel|coupled|free|connect|body\d+", attachment):
            raise DeckError(
                str(path),
                f"{what}: type must be Fixed, Vessel, Coupled, Free or BodyN, got {row.get('attachment')!r}",
                row["_line"],
            )
        position = tuple(_number(path, row, k, what) for k in ("x", "y", "z"))
        extra = {k: _number(path, row, k, what) for k in ("mass", "volume", "drag_area", "added_mass") if k in row}
        if number in out.points:
            raise DeckError(str(path), f"{what}: defined twice", row["_line"])
        out.points[number] = Point(number, attachment, position, line=row["_line"], **extra)
    for row in _table(path, groups["lines"], LINE_COLUMNS, "lines"):
        what = f"line {row.get('id', '?')}"
        ends = []
        for key in ("point_a", "point_b"):
            token = row.get(key, "")
            if not token.isdigit() or int(token) not in out.points:
                raise DeckError(
                    str(path),
                    f"{what}: {'AttachA' if key == 'point_a' else 'AttachB'} must name a point "
                    f"({', '.join(map(str, out.points))}), got {token!r}",
                    row["_line"],
                )
            ends.append(int(token))
        if row.get("type") not in out.line_types:
            raise DeckError(
                str(path),
                f"{what}: unknown line type {row.get('type')!r} (types: {', '.join(out.line_types)})",
                row["_line"],
            )
        segments = int(_number(path, row, "segments", what, integer=True))
        length = _number(path, row, "length", what)
        if segments < 1 or length <= 0:
            raise DeckError(
                str(path),
                f"{what}: expected UnstrLen > 0 and NumSegs >= 1, got {length:g} and {segments}",
                row["_line"],
            )
        out.lines.append(
            Line(int(_number(path, row, "id", what, integer=True)), row["type"], *ends, length, segments, row["_line"])
        )
    for _, text in groups.get("options", []):
        tokens = text.split()
        if len(tokens) >= 2:
            out.options[tokens[1]] = tokens[0]
    out.outputs = [text.split()[0] for _, text in groups.get("outputs", [])]
    return out
