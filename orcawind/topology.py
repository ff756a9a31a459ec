"""Which bodies are coupled: the groups the host solves separately.

The rule: two bodies are in one group when a backend couples them, that is when the loads it puts on
one may depend on the state of the other within a step (a mooring line or point attached to both,
directly or through other lines, points and bodies; a hydrodynamic backend serving both). Coupling
is transitive. A backend states the sets of bodies it couples (`coupled_bodies()`); one that does not
say is taken to couple every body of the case. Bodies nothing couples are solved apart, each group
with its own Newton iterations, so that the numbers of one group never depend on another's."""

from __future__ import annotations

from collections.abc import Hashable, Iterable
from typing import TypeVar

T = TypeVar("T", bound=Hashable)


def connected_groups(names: list[T], couplings: Iterable[Iterable[T]]) -> list[list[T]]:
    """The names in connected groups (each set of `couplings` joins its members), each group in the
    order of `names`, the groups in the order of their first member."""
    root = {name: name for name in names}

    def find(name: T) -> T:
        while root[name] != name:
            root[name] = root[root[name]]
            name = root[name]
        return name

    for coupled in couplings:
        members = [find(name) for name in coupled if name in root]
        for other in members[1:]:
            root[find(other)] = find(members[0])
    groups: dict[T, list[T]] = {}
    for name in names:
        groups.setdefault(find(name), []).append(name)
    return list(groups.values())
