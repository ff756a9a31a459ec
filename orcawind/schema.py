"""Declarative checking of case-file tables: each key's kind, default, unit, limits and meaning."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from .errors import CaseError

REQUIRED = object()


@dataclass(frozen=True)
class Option:
    """One key of a case-file table. `kind`: number, integer, bool, string, vector, strings, or tables
    (a list of tables, each checked against `schema`)."""

    kind: str
    default: Any = REQUIRED
    doc: str = ""
    unit: str = ""
    minimum: float | None = None
    positive: bool = False
    choices: tuple = ()
    length: int | None = None  # for vectors
    schema: Mapping[str, Option] | None = None  # for tables

    def expected(self) -> str:
        text = {
            "number": "a number",
            "integer": "an integer",
            "bool": "true or false",
            "string": "a string",
            "vector": f"a list of {self.length} numbers" if self.length else "a list of numbers",
            "strings": "a list of strings",
            "tables": "a list of tables",
        }[self.kind]
        if self.positive:
            text = text.replace("a number", "a positive number").replace("an integer", "a positive integer")
        elif self.minimum is not None:
            text += f" >= {self.minimum:g}"
        if self.choices:
            text = "one of " + ", ".join(repr(c) for c in self.choices)
        return text + (f" ({self.unit})" if self.unit else "")

    def check(self, value: Any, file: str, key: str) -> Any:
        """The value converted to its kind, or a CaseError naming the file, key and value."""

        given = value

        def bad() -> CaseError:
            return CaseError(file, key, f"expected {self.expected()}, got {given!r}")

        number = (int, float)
        if self.kind == "number":
            if isinstance(value, bool) or not isinstance(value, number):
                raise bad()
            value = float(value)
        elif self.kind == "integer":
            if isinstance(value, bool) or not isinstance(value, int):
                raise bad()
        elif self.kind == "bool":
            if not isinstance(value, bool):
                raise bad()
        elif self.kind == "string":
            if not isinstance(value, str):
                raise bad()
        elif self.kind == "vector":
            if not isinstance(value, list) or any(isinstance(v, bool) or not isinstance(v, number) for v in value):
                raise bad()
            if self.length is not None and len(value) != self.length:
                raise bad()
            value = [float(v) for v in value]
        elif self.kind == "strings":
            if not isinstance(value, list) or any(not isinstance(v, str) for v in value):
                raise bad()
        elif self.kind == "tables":
            if not isinstance(value, list):
                raise bad()
            return [check_table(item, self.schema or {}, file, f"{key}[{i}]") for i, item in enumerate(value)]
        values = value if isinstance(value, list) else [value]
        if self.kind in ("number", "integer", "vector"):
            if self.positive and any(v <= 0 for v in values):
                raise bad()
            if self.minimum is not None and any(v < self.minimum for v in values):
                raise bad()
        if self.choices and value not in self.choices:
            raise bad()
        return value


Schema = Mapping[str, Option]


def check_table(data: Mapping[str, Any], schema: Schema, file: str, prefix: str, ignore: tuple = ()) -> dict:
    """Every key of `data` known and valid, defaults filled in; errors name `prefix.key`."""
    if not isinstance(data, Mapping):
        raise CaseError(file, prefix, f"expected a table, got {data!r}")
    for key in data:
        if key not in schema and key not in ignore:
            known = ", ".join(sorted(set(schema) | set(ignore)))
            raise CaseError(file, f"{prefix}.{key}" if prefix else key, f"unknown key (known keys: {known})")
    out = {}
    for key, option in schema.items():
        full = f"{prefix}.{key}" if prefix else key
        if key in data:
            out[key] = option.check(data[key], file, full)
        elif option.default is REQUIRED:
            raise CaseError(file, full, f"missing; expected {option.expected()}")
        else:
            out[key] = option.default
    return out


def describe(schema: Schema, prefix: str) -> list[str]:
    """Markdown rows documenting a schema."""
    rows = []
    for key, o in schema.items():
        default = (
            "required" if o.default is REQUIRED else f"`{o.default!r}`" if o.default is not None else "see meaning"
        )
        rows.append(f"| `{prefix}{key}` | {o.expected()} | {default} | {o.doc} |")
        if o.kind == "tables":
            rows += describe(o.schema or {}, f"{prefix}{key}[].")
    return rows
