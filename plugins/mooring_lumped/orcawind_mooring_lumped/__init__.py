"""Lumped-mass mooring lines, points, clump weights and winches (issue #5).

Registered now so that the plugin layout is complete; it provides no backend yet.
"""

from orcawind.plugins import BackendSpec, hookimpl


@hookimpl
def orcawind_backends() -> list[BackendSpec]:
    return []
