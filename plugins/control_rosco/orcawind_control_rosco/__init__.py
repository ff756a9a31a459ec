"""The ROSCO controller through the Bladed DISCON interface (issue #3).

Registered now so that the plugin layout is complete; it provides no backend yet: rotor speed
and pitch are prescribed by the turbine table.
"""

from orcawind.plugins import BackendSpec, hookimpl


@hookimpl
def orcawind_backends() -> list[BackendSpec]:
    return []
