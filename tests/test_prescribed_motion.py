"""The rotor under prescribed platform motion: the platform's velocity and attitude reach the blades."""

import numpy as np
from casebuild import rotor_case, run_case

from orcawind.bodies import PrescribedMotion

SURGE = """
[bodies.motion]
amplitude = [2.0, 0, 0, 0, 0, 0]
period = [60.0, 0, 0, 0, 0, 0]
"""


def test_surge_changes_thrust_by_dTdU_times_velocity(tmp_path):
    """2 m / 60 s surge at 8 m/s: T(t) - T_fixed(t) = -dT/dU * surge velocity, within 5 % (quasi-steady
    BEM, DBEMT off: dynamic inflow would lag and soften the response by design)."""
    qs = "dbemt_mode = 0"
    moving = run_case(tmp_path, rotor_case(8.0, SURGE, turbine_extra=qs))
    fixed = run_case(tmp_path, rotor_case(8.0, turbine_extra=qs))
    dv = 0.05
    hi = run_case(tmp_path, rotor_case(8.0 + dv, tmax=2.0, turbine_extra=qs))["RtAeroFxh"][-1]
    lo = run_case(tmp_path, rotor_case(8.0 - dv, tmax=2.0, turbine_extra=qs))["RtAeroFxh"][-1]
    same_azimuth = run_case(tmp_path, rotor_case(8.0, tmax=2.0, turbine_extra=qs))["RtAeroFxh"][-1]
    assert abs(same_azimuth - fixed["RtAeroFxh"][10]) < 1e-6 * same_azimuth  # same azimuth, same load
    dtdu = (hi - lo) / (2 * dv)
    t = moving["Time"]
    velocity = 2.0 * 2 * np.pi / 60.0 * np.cos(2 * np.pi * t / 60.0)
    delta = moving["RtAeroFxh"] - fixed["RtAeroFxh"]
    slope = np.dot(delta, velocity) / np.dot(velocity, velocity)  # least squares delta = slope * v
    assert abs(slope / -dtdu - 1.0) < 0.05
    peak = np.abs(velocity) > 0.9 * velocity.max()
    assert np.all(np.abs(delta[peak] / (-dtdu * velocity[peak]) - 1.0) < 0.05)
    assert np.allclose(moving["PtfmSurge"], 2.0 * np.sin(2 * np.pi * t / 60.0))


def test_pitched_platform_equals_rotor_in_rotated_wind(tmp_path):
    """A 5 deg pitched platform in horizontal wind sees what the level rotor sees in 5 deg upflow."""
    pitched = run_case(tmp_path, rotor_case(10.0, "[bodies.motion]\noffset = [0, 0, 0, 0, 5.0, 0]", tmax=10.0))
    upflow = run_case(tmp_path, rotor_case(10.0, tmax=10.0, wind_extra="upflow = 5.0"))
    level = run_case(tmp_path, rotor_case(10.0, tmax=10.0))
    for name in ("RtAeroFxh", "RtAeroMxh", "RtVAvgxh", "RtSkew"):
        assert np.allclose(pitched[name], upflow[name], rtol=1e-6), name
    # The shaft skew grows from the 6 deg tilt to 11 deg, and the thrust drops with the normal inflow:
    # to within 1 % what the level rotor gives in a wind whose rotor-normal component is the same. The
    # tower's potential flow, in the rotor average as in AeroDyn's, slows the axial inflow by 0.4 % and
    # turns it a little at each blade passage: the mean skew within 0.05 deg, its ripple under 0.15 deg.
    for run, skew in ((pitched, 11.0), (level, 6.0)):
        assert abs(run["RtSkew"].mean() - skew) < 0.05 and np.ptp(run["RtSkew"]) < 0.15
    normal = np.cos(np.radians(11.0)) / np.cos(np.radians(6.0))
    same_normal = run_case(tmp_path, rotor_case(10.0 * normal, tmax=10.0))
    assert pitched["RtAeroFxh"].mean() < 0.99 * level["RtAeroFxh"].mean()
    assert abs(pitched["RtAeroFxh"].mean() / same_normal["RtAeroFxh"].mean() - 1.0) < 0.01
    assert np.allclose(pitched["PtfmPitch"], 5.0)


def test_prescribed_motion_kinematics_are_consistent():
    """Angular velocity and acceleration of the Euler-angle motion match finite differences of R."""
    m = PrescribedMotion(
        np.zeros(3),
        np.array([0, 0, 0, 0.1, 0.2, 0.3]),
        np.array([1, 2, 3, 0.2, 0.3, 0.4]),
        np.array([10, 20, 30, 7, 9, 11.0]),
        np.array([0, 1, 2, 3, 4, 5.0]),
    )
    h = 1e-5
    for t in (0.0, 3.3, 17.1):
        s0, s1, s2 = m.state(t - h), m.state(t), m.state(t + h)
        w = (s2.orientation - s0.orientation) / (2 * h) @ s1.orientation.T
        assert np.allclose([w[2, 1], w[0, 2], w[1, 0]], s1.angular_velocity, atol=1e-8)
        assert np.allclose((s2.angular_velocity - s0.angular_velocity) / (2 * h), s1.angular_acceleration, atol=1e-6)
        assert np.allclose((s2.position - s0.position) / (2 * h), s1.velocity, atol=1e-6)
        assert np.allclose(s1.orientation.T @ s1.orientation, np.eye(3), atol=1e-12)


def test_kinematics_interpolated_across_substeps(iea_model):
    """libfast's sub-step loads over a 0.2 s step, with only the end kinematics given, average to
    what a host giving the exact kinematics every 0.02 s gets (pitching 3 deg / 10 s about the base)."""
    from orcawind.libfast import Turbine

    motion = PrescribedMotion(
        np.array([0, 0, 15.0]),
        np.zeros(6),
        np.radians([0, 0, 0, 0, 3.0, 0]),
        np.array([0, 0, 0, 0, 10.0, 0]),
        np.zeros(6),
    )
    text = iea_model.to_text()

    def turbine():
        t = Turbine(text)
        t.set_wind_steady(10.0, 150.0, 0.14)
        t.set_rotor_speed(0.7)
        return t

    def send(t, time):
        s = motion.state(time)
        k = t.kinematics
        k[0:3], k[3:12], k[12:15] = s.position, s.orientation.ravel(), s.velocity
        k[15:18], k[18:21], k[21:24] = s.angular_velocity, s.acceleration, s.angular_acceleration

    coarse, fine = turbine(), turbine()
    for t in (coarse, fine):
        send(t, 0.0)
        t.start(0.0)
    worst = lag = 0.0
    for n in range(1, 51):
        t_end = 0.2 * n
        send(coarse, t_end)
        coarse.step(t_end)
        mean = np.zeros(6)
        for k in range(1, 11):
            send(fine, t_end - 0.2 + 0.02 * k)
            fine.step(t_end - 0.2 + 0.02 * k)
            mean += fine.loads / 10
        worst = max(worst, abs(coarse.mean_loads[0] - mean[0]))
        lag = max(lag, abs(coarse.loads[0] - mean[0]))
    # the same state at the step's end, to the BEM tolerance
    assert np.allclose(coarse.loads[:3], fine.loads[:3], atol=1e-4 * coarse.loads[0])
    assert worst < 1e-4 * coarse.loads[0] < 0.05 * lag  # interpolation, not a held or lagged motion
