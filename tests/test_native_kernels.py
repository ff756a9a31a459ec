"""The native load kernels (libcummins, liblumped's coupling) inside libhost's Newton iterations give the
trial loads the backends' Python gives, and refuse misuse with a message."""

import numpy as np
import orcawind_hydro_cummins
import orcawind_mooring_lumped
import pytest
from conftest import ROOT
from orcawind_hydro_cummins.native import TrialKernel
from orcawind_mooring_lumped.native import COUPLED, FIXED, Environment, LineSpec, LumpedSystem, MooringError, PointSpec

import orcawind
from orcawind.bodies import MassProperties
from orcawind.coupling import Simulation
from orcawind.errors import OrcawindError
from orcawind.integrate import BodySystem, FreeBody, GeneralizedAlpha, _host

CASE = ROOT / "validation" / "openfast_case_b.toml"  # the reference's wind box: nothing to generate
CHANNELS = ["PtfmSurge", "PtfmHeave", "PtfmPitch", "PtfmYaw", "HydroFxi", "HydroMyi", "FAIRTEN1", "FAIRTEN3"]


def run(tmax: float) -> tuple[Simulation, dict]:
    case = orcawind.load_case(CASE, [f"simulation.tmax={tmax}", "simulation.dt_turbine=0.02"])
    sim = Simulation(case)
    return sim, sim.run().channels


def test_the_kernels_step_case_b_as_the_python_backends_do(monkeypatch):
    """Case B's platform for 20 s with its hydrodynamics and mooring in native kernels (no Python in the
    Newton iterations) and in the backends' Python: the same motion, hydrodynamic loads and fairlead
    tensions to 1e-9 of each channel's range (the two sum the same terms in another order)."""
    native, ours = run(20.0)
    assert native.system.python_groups == set()  # no Python callback at all
    for backend in (orcawind_hydro_cummins.Cummins, orcawind_mooring_lumped.Lumped):
        monkeypatch.setattr(backend, "native_kernels", lambda self, index: None)
    python, theirs = run(20.0)
    assert python.system.python_groups == {0}
    for channel in CHANNELS:
        scale = np.ptp(theirs[channel]) + 1e-12
        assert np.abs(ours[channel] - theirs[channel]).max() <= 1e-9 * scale, channel


def body_system() -> BodySystem:
    body = FreeBody("b", np.zeros(3), MassProperties(1e6, np.zeros(3), np.eye(3) * 1e8), np.eye(6) * 1e5)
    return BodySystem([body], np.zeros(6), np.zeros(6))


def test_the_hydrodynamics_kernel_holds_its_body_and_refuses_unprepared_times():
    """Buoyancy equal to the weight holds a body at rest (its first start's accelerations are zero), a
    heave offset restores as C33 z (qdd = -C33 z / (m + A33)), without the kernel the weight alone sinks
    it; an evaluation at a time lc_prepare did not give is refused with that time; bad matrices are
    refused at creation."""
    system = body_system()
    system.set_gravity(9.81)
    c = np.diag([0.0, 0.0, 2e5, 0.0, 0.0, 0.0])
    zero = np.zeros((6, 6))
    weight = np.array([0, 0, 9.81e6, 0, 0, 0])
    kernel = TrialKernel([0], np.zeros((1, 3)), 0, stiffness=zero, instant=zero, restoring=c, buoyancy=weight,
                         linear_damping=zero, quadratic_damping=zero)  # fmt: skip
    system.add_kernel(0, kernel.kernel())
    system.python_groups = set()
    integrator = GeneralizedAlpha()
    kernel.prepare([0.0], np.zeros((1, 6)))
    integrator.start(system, 0.0, None)
    assert np.abs(system.qdd).max() == 0.0
    system.q[2] = 0.5
    integrator.start(system, 0.0, None)
    assert system.qdd[2] == pytest.approx(-2e5 * 0.5 / (1e6 + 1e5), rel=1e-12)
    ffi, lib = _host()
    assert lib.lh_clear_kernels(system._handles[0]) == 0  # the weight alone: it sinks
    integrator.start(system, 0.0, None)
    assert system.qdd[2] == pytest.approx(-9.81e6 / (1e6 + 1e5), rel=1e-12)
    system.add_kernel(0, kernel.kernel())
    with pytest.raises(OrcawindError, match=r"^hydrodynamics kernel: no loads prepared for t = 0\.2"):
        integrator.step(system, 0.0, 0.2, None, np.zeros((6, 6)), np.zeros((6, 6)))
    with pytest.raises(OrcawindError, match="non-finite matrices"):
        TrialKernel([0], np.zeros((1, 3)), 0, stiffness=zero, instant=zero, restoring=c * np.nan,
                    buoyancy=np.zeros(6), linear_damping=zero, quadratic_damping=zero)  # fmt: skip
    with pytest.raises(OrcawindError, match="own < count"):
        TrialKernel([0], np.zeros((1, 3)), 1, stiffness=zero, instant=zero, restoring=c,
                    buoyancy=np.zeros(6), linear_damping=zero, quadratic_damping=zero)  # fmt: skip


def test_the_mooring_coupling_pulls_its_body_and_names_a_bad_body():
    """A line from an anchor to a point 5 m below the reference point, taut along x: the body starts with
    the line's pull and its moment about the reference point (arm x force), as the line's own end force
    says; a coupled point on a body the host does not have is refused with its number."""
    points = [PointSpec(FIXED, (-60.0, 0.0, -5.0)), PointSpec(COUPLED, (0.0, 0.0, -5.0))]
    line = LineSpec(0, 1, 10, 59.9, 0.1, 20.0, 1e8, 0, 0, 0, 0, 0)
    lines = LumpedSystem(Environment(9.81, 1025.0, 200.0), points, [line])
    lines.set_coupled(np.array([[0.0, 0.0, -5.0]]), np.zeros((1, 3)))
    lines.statics(1e-6)
    pull = lines.line_end_forces(0)[1]
    system = body_system()
    coupling = lines.coupling(1, [0], np.array([[0.0, 0.0, -5.0]]))
    system.add_kernel(0, coupling.kernel())
    system.python_groups = set()
    GeneralizedAlpha().start(system, 0.0, None)
    load = system.forces[0]
    assert load[:3] == pytest.approx(pull, rel=1e-12) and pull[0] < -1e5
    assert load[3:] == pytest.approx(np.cross([0.0, 0.0, -5.0], pull), rel=1e-12)
    with pytest.raises(MooringError, match="coupled point 1: body 3 of 0 to 0"):
        lines.coupling(1, [3], np.zeros((1, 3)))
