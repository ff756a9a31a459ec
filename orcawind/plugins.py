"""The plugin interface: pluggy hook specifications, the backend protocol, and the plugin manager.

A plugin is any module registered under the entry-point group ``orcawind`` that implements
``orcawind_backends``. Each backend it returns fills one role for one object of a case:
a turbine, a body's hydrodynamics, the mooring, a turbine's controller.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any, Protocol

import numpy as np
import pluggy

from .bodies import BodyState
from .errors import CaseError
from .schema import Option

hookspec = pluggy.HookspecMarker("orcawind")
hookimpl = pluggy.HookimplMarker("orcawind")

ROLES = ("turbine", "hydro", "mooring", "controller")


class Backend(Protocol):
    """What the host calls on a backend, once per host step after `initialize`."""

    def initialize(self, t0: float, bodies: Mapping[str, BodyState]) -> None: ...

    def advance(self, t: float, bodies: Mapping[str, BodyState]) -> None:
        """Bring the backend to time t, the bodies being in the given states at t."""

    def loads(self) -> Mapping[str, np.ndarray]:
        """Force and moment (6 values, global frame) on each body it acts on, about the body's reference point.
        A turbine's are held over the host's next step: their mean over its sub-steps, or those of the last
        one, as the case's simulation.turbine_loads says."""

    def outputs(self) -> Mapping[str, float]:
        """Output channels at the current time, by OpenFAST-style name."""

    def units(self) -> Mapping[str, str]:
        """The unit of each output channel."""

    def finalize(self) -> None: ...

    # Optional, for a backend acting on free bodies (docs/plugins.md, orcawind.topology):
    #   coupled_bodies() -> list[list[str]]: the sets of bodies whose loads it computes together; the host
    #     solves bodies that no set joins apart. Without it the backend couples every body of the case.
    #   added_mass() and linearization() may key a block by (body, other body) as well as by body.
    #   load_change(t0, t1) -> {body: 6 floats}: its loads' change over a step whatever the motion (waves),
    #     for Newton's first iterate.

    # Optional, for checkpoints (docs/checkpoint.md): a backend without them makes Simulation.checkpoint
    # and restore fail with an error naming it.
    #   checkpoint() -> bytes: its whole evolving state between two host steps, as opaque bytes.
    #   restore(data: bytes) -> None: called in place of initialize on a freshly built backend of the same
    #     case; afterwards it is as it was when checkpoint() ran (loads, outputs, next advance).


@dataclass(frozen=True)
class BackendContext:
    """What a backend factory gets: its checked options and the case around it."""

    name: str  # the object it serves (turbine or body name)
    options: Mapping[str, Any]
    case: Any  # orcawind.case.Case
    case_dir: Path
    file: str = ""  # the case file and the table of the options, for error messages
    prefix: str = ""
    notes: list[str] = field(default_factory=list)  # what the user should know about the set-up, shown by `run`

    def note(self, message: str) -> None:
        self.notes.append(f"{self.prefix or self.name}: {message}")

    def error(self, key: str, message: str) -> CaseError:
        """A CaseError naming this backend's table and `key`."""
        return CaseError(self.file, f"{self.prefix}.{key}", message)


@dataclass(frozen=True)
class BackendSpec:
    name: str
    role: str
    factory: Callable[[BackendContext], Backend]
    options: Mapping[str, Option] = field(default_factory=dict)
    doc: str = ""


class Hooks:
    """Hook specifications (pytest's style: one module, keyword arguments only)."""

    @hookspec
    def orcawind_backends(self) -> list[BackendSpec]:
        """The backends this plugin provides."""


@cache
def manager() -> pluggy.PluginManager:
    pm = pluggy.PluginManager("orcawind")
    pm.add_hookspecs(Hooks)
    pm.load_setuptools_entrypoints("orcawind")
    return pm


def backends() -> dict[tuple[str, str], BackendSpec]:
    """Every registered backend by (role, name); a clash between two plugins is an error."""
    found: dict[tuple[str, str], BackendSpec] = {}
    for specs in manager().hook.orcawind_backends():
        for spec in specs:
            if spec.role not in ROLES:
                raise CaseError("plugins", spec.name, f"unknown role {spec.role!r} (expected one of {ROLES})")
            key = (spec.role, spec.name)
            if key in found and found[key] is not spec:
                raise CaseError("plugins", spec.name, f"two plugins provide the {spec.role} backend {spec.name!r}")
            found[key] = spec
    return found


def backend(role: str, name: str, file: str, key: str) -> BackendSpec:
    found = backends()
    if (role, name) not in found:
        known = ", ".join(sorted(n for r, n in found if r == role)) or "none installed"
        raise CaseError(file, key, f"no {role} backend named {name!r} (available: {known})")
    return found[(role, name)]
