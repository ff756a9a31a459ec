"""liblumped and libhost refuse misuse with a status and a message, never a crash."""

import numpy as np
import pytest
from orcawind_mooring_lumped.native import FIXED, Environment, LineSpec, LumpedSystem, MooringError, PointSpec, _load

from orcawind.bodies import MassProperties
from orcawind.errors import OrcawindError
from orcawind.integrate import BodySystem, FreeBody, _host


def two_point_system() -> LumpedSystem:
    points = [PointSpec(FIXED, (0.0, 0.0, -50.0)), PointSpec(FIXED, (40.0, 0.0, -50.0))]
    return LumpedSystem(
        Environment(9.81, 1025.0, 100.0), points, [LineSpec(0, 1, 4, 45.0, 0.1, 50.0, 1e8, 0, 1, 1, 0, 0)]
    )


def test_liblumped_refuses_bad_systems_and_calls():
    ffi, lib = _load()
    error = ffi.new("char[]", 200)
    env = ffi.new("lm_environment*", {"gravity": 9.81, "water_density": 1025.0, "depth": 100.0})
    points = ffi.new("lm_point[]", [{"kind": 0, "position": [0, 0, -50]}, {"kind": 0, "position": [1, 0, -50]}])
    lines = ffi.new("lm_line[]", [{"point_a": 0, "point_b": 7, "segments": 2, "length": 2.0, "diameter": 0.1,
                                   "mass_per_length": 1.0, "ea": 1e6}])  # fmt: skip
    assert lib.lm_create(env, points, 2, lines, 1, error, 200) == ffi.NULL
    assert "line 1" in ffi.string(error).decode() and "end points" in ffi.string(error).decode()
    assert lib.lm_create(ffi.NULL, points, 2, lines, 1, error, 200) == ffi.NULL
    assert lib.lm_step(ffi.NULL, 0.1, 1) != 0 and lib.lm_iterations(ffi.NULL) == -1
    system = two_point_system()
    for call, expected in [
        (lambda: system.step(0.0, True), "step must be > 0"),
        (lambda: system.commit(), "no step to keep"),
        (lambda: system._check(lib.lm_line_nodes(system._handle, 5, ffi.new("double[]", 15)), "nodes"), "out of range"),
        (lambda: system.set_scheme(7, 0.8, 1e-6), "scheme"),
        (lambda: system.winch_state(0), "out of range"),
        (lambda: system.add_winch([0, 9], "fixed", 1e6, 0.0, 10.0), "not one of the 2 points"),
    ]:  # fmt: skip
        with pytest.raises(MooringError) as failure:
            call()
        assert expected in str(failure.value)


def test_libhost_refuses_bad_bodies_and_calls():
    ffi, lib = _host()
    error = ffi.new("char[]", 200)
    zeros = ffi.new("double[]", 36)
    assert lib.lh_create(1, zeros, zeros, zeros, zeros, zeros, error, 200) == ffi.NULL  # mass 0
    assert "mass must be > 0" in ffi.string(error).decode()
    assert lib.lh_create(0, zeros, zeros, zeros, zeros, zeros, error, 200) == ffi.NULL
    assert lib.lh_step(ffi.NULL, 0.0, 0.1, zeros, zeros, ffi.NULL, ffi.NULL) != 0
    body = FreeBody("b", np.zeros(3), MassProperties(1e3, np.zeros(3), np.eye(3) * 1e3), np.zeros((6, 6)))
    system = BodySystem([body], np.zeros(6), np.zeros(6))
    status = lib.lh_step(system._handles[0], 0.0, 0.1, zeros, zeros, ffi.NULL, ffi.NULL)
    assert status == 1 and "before lh_start" in ffi.string(lib.lh_last_error(system._handles[0])).decode()
    handle = system._handles[0]
    for call, expected in [
        (lambda: lib.lh_add_kernel(handle, ffi.NULL, ffi.NULL, ffi.NULL), "null kernel"),
        (lambda: lib.lh_set_gravity(handle, float("nan")), "non-finite g"),
        (lambda: lib.lh_bind_applied(handle, ffi.NULL), "lh_bind_applied: null array"),
        (lambda: lib.lh_accelerations(handle, 1.0, 0.5, ffi.NULL, ffi.NULL), "before the step's start"),
    ]:
        assert call() == 1 and expected in ffi.string(lib.lh_last_error(handle)).decode()


def test_a_failing_load_callback_surfaces_as_the_python_error():
    body = FreeBody("b", np.zeros(3), MassProperties(1e3, np.zeros(3), np.eye(3) * 1e3), np.zeros((6, 6)))
    system = BodySystem([body], np.zeros(6), np.zeros(6))
    from orcawind.integrate import GeneralizedAlpha

    def broken(t, group, states):
        raise ValueError("the loads broke")

    with pytest.raises(ValueError, match="the loads broke"):
        GeneralizedAlpha().start(system, 0.0, broken)


def test_libhost_reactions_are_forces_balanced_with_the_inertia():
    """A held reaction accelerates a free body as a force does (Newton's second law at the start); a null
    or non-finite reactions array is refused with its name."""
    from orcawind.integrate import GeneralizedAlpha

    ffi, lib = _host()
    body = FreeBody("b", np.zeros(3), MassProperties(2e3, np.zeros(3), np.eye(3) * 5e3), np.zeros((6, 6)))
    system = BodySystem([body], np.zeros(6), np.zeros(6))
    system.reactions[0] = [4e3, 0.0, -2e3, 0.0, 1e4, 0.0]
    GeneralizedAlpha().start(system, 0.0, lambda t, group, states: [np.zeros(6)])
    assert system.qdd[:3] == pytest.approx([2.0, 0.0, -1.0], rel=1e-12)
    assert system.qdd[4] == pytest.approx(2.0, rel=1e-12)
    assert lib.lh_bind_reactions(system._handles[0], ffi.NULL) != 0
    assert "reactions" in ffi.string(lib.lh_last_error(system._handles[0])).decode()
    system.reactions[0, 1] = np.nan
    with pytest.raises(OrcawindError, match="non-finite reactions"):
        GeneralizedAlpha().start(system, 0.0, lambda t, group, states: [np.zeros(6)])


def test_libhost_couples_two_bodies_through_their_cross_added_mass():
    """Two bodies at rest, an added mass between them (lh_create's full (6 n)^2 matrix): the start's
    accelerations solve [[M1 + A11, A12], [A21, M2 + A22]] a = F (numpy, to 1e-12); the version matches
    the header's; a cross block that would join two groups is refused."""
    from orcawind.integrate import GeneralizedAlpha

    ffi, lib = _host()
    assert lib.lh_version() == lib.LH_VERSION_MAJOR * 1000 + lib.LH_VERSION_MINOR == 4
    rng = np.random.default_rng(4)
    inertia = [np.diag([3e3, 4e3, 5e3]), np.diag([2e3, 6e3, 7e3])]
    bodies = [FreeBody(f"b{k}", np.zeros(3), MassProperties(m, np.zeros(3), i), np.eye(6) * 50.0)
              for k, (m, i) in enumerate(zip((1e3, 2e3), inertia))]  # fmt: skip
    cross = rng.uniform(-30.0, 30.0, (6, 6))
    coupling = np.zeros((12, 12))
    coupling[:6, 6:], coupling[6:, :6] = cross, cross.T
    system = BodySystem(bodies, np.zeros(12), np.zeros(12), coupling=coupling)
    force = rng.uniform(-1e3, 1e3, (2, 6))
    GeneralizedAlpha().start(system, 0.0, lambda t, group, states: list(force))
    mass = np.zeros((12, 12))
    for k, (m, i) in enumerate(zip((1e3, 2e3), inertia)):
        mass[6 * k : 6 * k + 3, 6 * k : 6 * k + 3] = m * np.eye(3)
        mass[6 * k + 3 : 6 * k + 6, 6 * k + 3 : 6 * k + 6] = i
    expected = np.linalg.solve(mass + np.eye(12) * 50.0 + coupling, force.ravel())
    np.testing.assert_allclose(system.qdd, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())
    with pytest.raises(OrcawindError, match="added mass between"):
        BodySystem(bodies, np.zeros(12), np.zeros(12), groups=[1, 1], coupling=coupling)


def test_libhost_starts_newton_from_the_known_load_change():
    """Loads that depend on time alone (a ramp), the mass matrix constant: told their change over each
    step (lh_bind_load_change), Newton's first iterate solves the step, so one evaluation does what two
    do from the last acceleration, to rounding; a wrong change costs an iteration, not accuracy; a
    non-finite one is refused."""
    from orcawind.integrate import GeneralizedAlpha

    body = FreeBody("b", np.zeros(3), MassProperties(2e3, np.zeros(3), np.diag([4e3, 5e3, 6e3])), np.eye(6) * 1e2)
    h, zero = 0.2, np.zeros((6, 6))

    def force(t: float) -> np.ndarray:
        return np.array([1e3 + 500.0 * t, -300.0 * t, -200.0 * t * t, 0.0, 0.0, 0.0])

    def run(change: float | None) -> tuple[np.ndarray, list[int]]:
        system, scheme = BodySystem([body], np.zeros(6), np.zeros(6)), GeneralizedAlpha(tolerance=1e-9)
        scheme.start(system, 0.0, lambda t, group, states: [force(t)])
        iterations = []
        for n in range(25):
            if change is not None:
                system.load_change[0] = change * (force((n + 1) * h) - force(n * h))
            scheme.step(system, n * h, h, lambda t, group, states: [force(t)], zero, zero)
            iterations.append(scheme.iterations)
        return np.concatenate([system.q, system.qd, system.qdd]), iterations

    last, last_iterations = run(None)
    known, known_iterations = run(1.0)
    wrong, wrong_iterations = run(3.0)
    assert set(last_iterations) == {2} and set(known_iterations) == {1} and set(wrong_iterations) == {2}
    np.testing.assert_allclose(known, last, rtol=1e-12, atol=1e-12 * np.abs(last).max())
    np.testing.assert_allclose(wrong, last, rtol=1e-12, atol=1e-12 * np.abs(last).max())
    system = BodySystem([body], np.zeros(6), np.zeros(6))
    scheme = GeneralizedAlpha()
    scheme.start(system, 0.0, lambda t, group, states: [force(t)])
    system.load_change[0, 2] = np.inf
    with pytest.raises(OrcawindError, match="non-finite load change"):
        scheme.step(system, 0.0, h, lambda t, group, states: [force(t)], zero, zero)
    ffi, lib = _host()
    assert lib.lh_bind_load_change(system._handles[0], ffi.NULL) != 0
    assert "lh_bind_load_change" in ffi.string(lib.lh_last_error(system._handles[0])).decode()
