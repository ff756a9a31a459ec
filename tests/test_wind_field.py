"""Full-field wind in libfast (TurbSim boxes, InflowWind's WindType 3): a box that holds the steady
wind gives the steady wind's loads, frozen turbulence reaches the rotor when it should, and the
reference TurbSim box and a generated Kaimal box drive the rotor."""

import numpy as np
from casebuild import rotor_case, run_case
from conftest import REFERENCE

from orcawind.environment.turbsim import FullField, write_bts


def steady_box(tmp_path, profile, times: int = 2, dt: float = 1.0, periodic: bool = True, name: str = "box.bts"):
    """A box on y in [-150, 150], z in [0, 300] m every 10 m with u = profile(t, z), v = w = 0."""
    y, z = np.arange(-150.0, 151.0, 10.0), np.arange(0.0, 301.0, 10.0)
    velocity = np.zeros((times, len(z), len(y), 3), np.float32)
    for k in range(times):
        velocity[k, :, :, 0] = profile(k * dt, z)[:, None]
    write_bts(
        tmp_path / name, FullField(dt, y, z, velocity, float(profile(0.0, np.array([150.0]))[0]), 150.0, periodic)
    )
    return name


def test_a_uniform_box_gives_the_steady_wind(tmp_path):
    name = steady_box(tmp_path, lambda t, z: np.full_like(z, 10.0))
    box = run_case(tmp_path, rotor_case(10.0, wind_extra=f'kind = "turbsim"\nfile = "{name}"', rpm=6.5, tmax=20.0))
    steady = run_case(tmp_path, rotor_case(10.0, rpm=6.5, tmax=20.0))
    for channel in ("RtAeroFxh", "RtAeroMxh", "RtAeroPwr"):
        assert np.abs(box[channel] - steady[channel]).max() < 1e-3 * np.abs(steady[channel]).max(), channel


def test_a_sheared_box_gives_the_power_law_within_its_grid_interpolation(tmp_path):
    name = steady_box(tmp_path, lambda t, z: 10.0 * (np.maximum(z, 1e-3) / 150.0) ** 0.2)
    box = run_case(tmp_path, rotor_case(10.0, wind_extra=f'kind = "turbsim"\nfile = "{name}"', rpm=6.5, tmax=20.0))
    steady = run_case(tmp_path, rotor_case(10.0, wind_extra="shear_exponent = 0.2", rpm=6.5, tmax=20.0))
    late = box["Time"] > 10
    for channel in ("RtAeroFxh", "RtAeroPwr"):
        assert abs(box[channel][late].mean() / steady[channel][late].mean() - 1) < 0.002, channel


def test_frozen_turbulence_reaches_the_hub_at_its_convection_time(tmp_path):
    """A front from 8 to 12 m/s in the box between its 39 s and 40 s slices passes the hub, x_hub (< 0)
    upwind of the tower, at 39.5 s + (x_hub - x_start) / U, the non-periodic box's first slice starting
    half its width (150 m) downstream as InflowWind places it: the Wind1VelX channel steps there."""
    name = steady_box(tmp_path, lambda t, z: np.full_like(z, 8.0 if t < 40 else 12.0), 80, 1.0, False)
    run = run_case(tmp_path, rotor_case(8.0, wind_extra=f'kind = "turbsim"\nfile = "{name}"', tmax=40.0))
    from orcawind.io.data import rosco_deck
    from orcawind.io.openfast import read_turbine_model

    model = read_turbine_model(rosco_deck("IEA-15-240-RWT-UMaineSemi"))
    hub_x = model.overhang * np.cos(np.radians(model.shaft_tilt_deg))  # the apex from the yaw axis, along the shaft
    wind = run["Wind1VelX"]
    crossing = run["Time"][np.argmax(wind > 10.0)]
    expected = 39.0 + 0.5 + (hub_x - 150.0) / 8.0  # halfway up the ramp between the 39 s and 40 s slices
    assert abs(crossing - expected) <= 0.2 + 1e-9  # one output step


def test_reference_and_kaimal_boxes_drive_the_rotor(tmp_path):
    reference = run_case(
        tmp_path,
        rotor_case(12.0, wind_extra=f'kind = "turbsim"\nfile = "{REFERENCE / "caseB_dev.bts"}"', rpm=7.5, tmax=20.0),
    )
    kaimal = run_case(
        tmp_path,
        rotor_case(
            12.0,
            wind_extra='kind = "kaimal"\nturbulence_intensity = 18.0\nshear_exponent = 0.14\ngrid = [9, 9]',
            rpm=7.5,
            tmax=20.0,
        ),
    )
    for run in (reference, kaimal):
        assert 9.0 < run["Wind1VelX"].mean() < 15.0
        assert run["Wind1VelX"].std() > 0.3 and run["RtAeroFxh"].std() > 1e4


def test_a_wind_probe_samples_a_fixed_point_and_changes_nothing_else(tmp_path):
    """With `wind_probe` at (0, 0, 150) (OpenFAST's InflowWind point in the reference deck) the same front
    as above passes Wind1VelX at 39.5 s + (0 - x_start) / U, later than it passes the hub upwind of the
    tower; the loads are those of the run without the probe, to the last bit."""
    name = steady_box(tmp_path, lambda t, z: np.full_like(z, 8.0 if t < 40 else 12.0), 80, 1.0, False)
    wind = f'kind = "turbsim"\nfile = "{name}"'
    probe = "wind_probe = [0.0, 0.0, 150.0]"
    probed = run_case(tmp_path, rotor_case(8.0, wind_extra=wind, tmax=40.0, turbine_extra=probe))
    at_hub = run_case(tmp_path, rotor_case(8.0, wind_extra=wind, tmax=40.0))
    crossing = probed["Time"][np.argmax(probed["Wind1VelX"] > 10.0)]
    assert abs(crossing - (39.5 - 150.0 / 8.0)) <= 0.2 + 1e-9  # one output step
    assert probed["Time"][np.argmax(at_hub["Wind1VelX"] > 10.0)] < crossing - 1.0  # the hub, upwind, sees it first
    for channel in ("RtAeroFxh", "RtAeroMxh", "RtVAvgxh"):
        assert np.array_equal(probed[channel], at_hub[channel]), channel
