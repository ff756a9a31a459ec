"""Cummins-equation platform hydrodynamics from WAMIT data (issue #4).

Registered now so that the plugin layout is complete; it provides no backend yet, and a case
asking for `backend = "cummins"` is told which backends are installed.
"""

from orcawind.plugins import BackendSpec, hookimpl


@hookimpl
def orcawind_backends() -> list[BackendSpec]:
    return []
