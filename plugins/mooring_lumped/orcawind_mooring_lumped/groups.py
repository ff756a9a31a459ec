"""The mooring as connected groups of lines and points, each solved by a liblumped system of its own.

Points belong to one group when a line joins them, a winch's path runs over them, or they ride on
the same body (a body's lines then take one Newton solve, as the body does in the host). Each group
has its own Newton iterations and convergence test, so the numbers of one group never depend on
another's: two hulls on their own chains in one case give what each gives alone, bit for bit.
`LineGroups` offers LumpedSystem's calls on the whole system, with the file's numbering of points,
lines and coupled points, and hands each to the group concerned."""

from __future__ import annotations

import re
from dataclasses import dataclass, replace

import numpy as np

from orcawind.topology import connected_groups

from .native import COUPLED, Environment, LineSpec, LumpedSystem, MooringError, PointSpec


@dataclass
class LineGroup:
    system: LumpedSystem
    points: list[int]  # the whole system's point indices, in order
    lines: list[int]  # the whole system's line indices, in order
    rows: tuple[int, ...]  # the rows of its coupled points among the whole system's
    bodies: set[str]  # what its coupled points ride on
    weight: float  # N, its lines in air


class LineGroups:
    """Several LumpedSystems behind LumpedSystem's interface (arrays of the coupled points in the whole
    system's point order)."""

    def __init__(
        self,
        environment: Environment,
        points: list[PointSpec],
        lines: list[LineSpec],
        rides: dict[int, str],
        links: list[list[int]] = (),
    ):
        """`rides`: the body each coupled point (by index) rides on; `links`: further sets of points
        that are solved together (winch paths)."""
        for i, line in enumerate(lines):
            if not (0 <= line.point_a < len(points) and 0 <= line.point_b < len(points)):
                raise MooringError(f"line {i + 1}: its end points must be among the {len(points)} points")
        self.lines = lines
        self.coupled = [i for i, p in enumerate(points) if p.kind == COUPLED]
        bodies = {name: [i for i, b in rides.items() if b == name] for name in set(rides.values())}
        joins = [(line.point_a, line.point_b) for line in lines] + [list(link) for link in links]
        self.groups: list[LineGroup] = []
        self._point_at: dict[int, tuple[int, int]] = {}  # whole index -> (group, index in the group)
        self._line_at: dict[int, tuple[int, int]] = {}
        for members in connected_groups(list(range(len(points))), joins + list(bodies.values())):
            index = {p: k for k, p in enumerate(members)}
            mine = [i for i, line in enumerate(lines) if line.point_a in index]
            specs = [replace(lines[i], point_a=index[lines[i].point_a], point_b=index[lines[i].point_b]) for i in mine]
            try:
                system = LumpedSystem(environment, [points[p] for p in members], specs)
            except MooringError as exc:
                raise MooringError(_renumbered(str(exc), members, mine)) from None
            g = len(self.groups)
            self._point_at.update({p: (g, k) for k, p in enumerate(members)})
            self._line_at.update({i: (g, k) for k, i in enumerate(mine)})
            rows = tuple(r for r, p in enumerate(self.coupled) if p in index)
            weight = sum(lines[i].length * lines[i].mass_per_length for i in mine) * environment.gravity
            riders = {rides[p] for p in members if p in rides}
            self.groups.append(LineGroup(system, members, mine, rows, riders, weight))
        self._winch_at: list[tuple[int, int]] = []

    # --- set-up ----------------------------------------------------------------------------------
    def add_winch(
        self, path: list[int], mode: str, ea: float = 0.0, damping: float = 0.0, length: float = 0.0, value: float = 0.0
    ) -> int:
        """LumpedSystem.add_winch on the group the path lies in (it must be one of the `links`)."""
        where = {self._point_at[p][0] for p in path if p in self._point_at}
        if len(where) != 1 or any(p not in self._point_at for p in path):
            raise MooringError(f"winch {len(self._winch_at) + 1}: its path {path} is not within one group of points")
        g = where.pop()
        local = self.groups[g].system.add_winch([self._point_at[p][1] for p in path], mode, ea, damping, length, value)
        self._winch_at.append((g, local))
        return len(self._winch_at) - 1

    def set_waves(self, omega: np.ndarray, amplitude: np.ndarray, phase: np.ndarray, direction: float) -> None:
        for group in self.groups:
            group.system.set_waves(omega, amplitude, phase, direction)

    def set_scheme(self, scheme: int, parameter: float, tolerance: float) -> None:
        for group in self.groups:
            group.system.set_scheme(scheme, parameter, tolerance)

    def set_splitting(self, pieces: int, max_pieces: int) -> None:
        for group in self.groups:
            group.system.set_splitting(pieces, max_pieces)

    # --- the whole system ------------------------------------------------------------------------
    def set_coupled(self, positions: np.ndarray, velocities: np.ndarray) -> None:
        for group in self.groups:
            group.system.set_coupled(positions[list(group.rows)], velocities[list(group.rows)])

    def statics(self, tolerance: float, max_iterations: int = 500) -> float:
        """Every group's static equilibrium to `tolerance` (N); the largest residual force."""
        return max(group.system.statics(tolerance, max_iterations) for group in self.groups)

    def step(self, h: float, commit: bool) -> None:
        for group in self.groups:
            group.system.step(h, commit)

    def commit(self) -> None:
        for group in self.groups:
            group.system.commit()

    def coupled_forces(self) -> np.ndarray:
        forces = np.zeros((len(self.coupled), 3))
        for group in self.groups:
            forces[list(group.rows)] = group.system.coupled_forces()
        return forces

    def coupled_stiffness(self, dynamic: bool = False, h: float = 0.0) -> np.ndarray:
        """Block diagonal: nothing couples two groups."""
        stiffness = np.zeros((3 * len(self.coupled), 3 * len(self.coupled)))
        for group in self.groups:
            dofs = [3 * r + k for r in group.rows for k in range(3)]
            stiffness[np.ix_(dofs, dofs)] = group.system.coupled_stiffness(dynamic, h)
        return stiffness

    def energy(self) -> tuple[float, float]:
        parts = [group.system.energy() for group in self.groups]
        return sum(k for k, _ in parts), sum(p for _, p in parts)

    @property
    def iterations(self) -> int:
        """The most iterations any group took in its last step or statics."""
        return max(group.system.iterations for group in self.groups)

    def save_state(self) -> np.ndarray:
        """Every group's committed state, each after its length."""
        parts = [group.system.save_state() for group in self.groups]
        return np.concatenate([np.concatenate([[len(part)], part]) for part in parts])

    def restore_state(self, state: np.ndarray) -> None:
        at = 0
        for group in self.groups:
            if at >= len(state) or at + 1 + int(state[at]) > len(state):
                raise MooringError(f"restore state: a saved state of {len(state)} values holds too few groups")
            size = int(state[at])
            group.system.restore_state(state[at + 1 : at + 1 + size])
            at += 1 + size
        if at != len(state):
            raise MooringError(f"restore state: a saved state of {len(state)} values holds more groups than this one")

    # --- one line, point or winch ----------------------------------------------------------------
    def line_nodes(self, line: int) -> np.ndarray:
        g, k = self._line_at[line]
        return self.groups[g].system.line_nodes(k)

    def line_tensions(self, line: int) -> np.ndarray:
        g, k = self._line_at[line]
        return self.groups[g].system.line_tensions(k)

    def line_end_forces(self, line: int) -> tuple[np.ndarray, np.ndarray]:
        g, k = self._line_at[line]
        return self.groups[g].system.line_end_forces(k)

    def point_state(self, point: int) -> tuple[np.ndarray, np.ndarray]:
        g, k = self._point_at[point]
        return self.groups[g].system.point_state(k)

    def winch_state(self, winch: int) -> tuple[float, float, float]:
        g, k = self._winch_at[winch]
        return self.groups[g].system.winch_state(k)


def _renumbered(message: str, points: list[int], lines: list[int]) -> str:
    """liblumped's message about a group's point or line k (its first words), with the whole system's number."""
    match = re.match(r"(point|line) (\d+)", message)
    if match is None:
        return message
    whole = (points if match[1] == "point" else lines)[int(match[2]) - 1] + 1
    return f"{match[1]} {whole}{message[match.end() :]}"
