"""A linear spring-damper on each DOF of a body: the smallest useful hydro backend.

Loads about the body's reference point: F = -K q - C qdot, q being the displacement from the
body's rest position (m) and its roll, pitch, yaw (rad).
"""

from __future__ import annotations

import numpy as np

from orcawind.plugins import BackendContext, BackendSpec, hookimpl
from orcawind.schema import Option

CHANNELS = ("SprFx", "SprFy", "SprFz", "SprMx", "SprMy", "SprMz")
UNITS = ("N", "N", "N", "N-m", "N-m", "N-m")


class SpringDamper:
    def __init__(self, ctx: BackendContext):
        self.body = ctx.name
        self.origin = ctx.case.body(ctx.name).position
        self.k = np.array(ctx.options["stiffness"])
        self.c = np.array(ctx.options["damping"])
        self.load = np.zeros(6)

    def _update(self, bodies) -> None:
        state = bodies[self.body]
        q = state.dofs(self.origin)
        qdot = np.concatenate([state.velocity, state.angular_velocity])
        self.load = -self.k * q - self.c * qdot

    def initialize(self, t0, bodies) -> None:
        self._update(bodies)

    def advance(self, t, bodies) -> None:
        self._update(bodies)

    def loads(self) -> dict[str, np.ndarray]:
        return {self.body: self.load.copy()}

    def outputs(self) -> dict[str, float]:
        return dict(zip(CHANNELS, self.load.tolist()))

    def units(self) -> dict[str, str]:
        return dict(zip(CHANNELS, UNITS))

    def finalize(self) -> None:
        pass


OPTIONS = {
    "stiffness": Option(
        "vector",
        [0.0] * 6,
        "diagonal stiffness: N/m for surge, sway, heave; N-m/rad for rotations",
        length=6,
        minimum=0.0,
    ),
    "damping": Option("vector", [0.0] * 6, "diagonal damping: N-s/m, N-m-s/rad", length=6, minimum=0.0),
}


@hookimpl
def orcawind_backends() -> list[BackendSpec]:
    return [BackendSpec("spring-damper", "hydro", SpringDamper, OPTIONS, "Linear spring-damper on every DOF")]
