"""Dynamic BEM (Oye's filter, AeroDyn's DBEMT_Mod 2): a pitch step on the fixed rotor at 12 m/s."""

import numpy as np
import pytest

from orcawind.libfast import Turbine


def pitch_step(model, mode):
    model.bem.dbemt_mode = mode
    model.bem.tower_potential = False  # no 3P ripple from the tower on the relaxation
    t = Turbine(model.to_text())
    t.kinematics[2] = model.tower_base_height
    t.set_wind_steady(12.0, 150.0, 0.0)
    t.set_rotor_speed(7.56 * np.pi / 30)
    t.set_blade_pitch([np.radians(6.3)] * 3)
    t.start(0.0)
    last_turn = []  # the thrust over the last revolution before the step (8 s at 7.56 rpm): its mean
    for k in range(1, 151):  # is the steady state's, without the tilted rotor's 3P ripple
        t.step(0.2 * k)
        if k > 110:
            last_turn.append(t.output("RtAeroFxh"))
    before = np.mean(last_turn)
    t.set_blade_pitch([np.radians(4.3)] * 3)
    times, thrust = [], []
    for k in range(151, 1051):
        t.step(0.2 * k)
        times.append(0.2 * k - 30.0)
        thrust.append(t.output("RtAeroFxh"))
    return before, t.output("DBEMTau1"), np.array(times), np.array(thrust)  # tau1 of the new state


@pytest.fixture(scope="module")
def responses(_iea_model):
    import copy

    return {mode: pitch_step(copy.deepcopy(_iea_model), mode) for mode in (0, 2)}


def test_thrust_overshoots_and_relaxes_with_tau1(responses):
    qs_before, _, _, qs = responses[0]
    before, tau1, t, thrust = responses[2]
    # the same steady state as quasi-steady BEM, but for the tilted rotor's 1P variation of the induction,
    # which DBEMT filters: the means differ by about 1e-4 (1.2e-4 measured, with dynamic stall or without)
    assert abs(before / qs_before - 1) < 3e-4
    assert abs(thrust[-1] / qs[-1] - 1) < 2e-3  # and again after the step
    assert thrust[0] > qs[0] + 0.5 * (thrust.max() - qs[0]) and thrust.max() > 1.03 * qs[-1]  # overshoot
    # late in the relaxation the slow filter dominates: the excess decays as exp(-t / tau1)
    window = (t > 1.5 * tau1) & (t < 3.5 * tau1)
    excess = thrust[window] - qs[window]
    slope = np.polyfit(t[window], np.log(excess), 1)[0]
    assert abs(-1.0 / slope / tau1 - 1) < 0.1, (-1 / slope, tau1)
    # tau1 = 1.1 / (1 - 1.3 a) R / U: for the IEA 15 MW at 12 m/s, a little under 20 s
    assert 10.0 < tau1 < 25.0


@pytest.mark.parametrize("speed, rpm, pitch", [(8.0, 5.69, 0.0), (12.0, 7.56, 6.3)])
def test_tau1_follows_the_induction_near_seven_tenths_of_the_radius(iea_model, speed, rpm, pitch):
    """tau1 = 1.1 R / ((1 - 1.3 a) U), with AeroDyn's disk average of the quasi-steady induction a: a
    triweight kernel 0.1 R wide about 0.7 R over the blade nodes (BEMT.f90, BEMT_SetParameters). Here a
    is CCBlade's, from the same blade and polars (tests/peers.py), at libfast's nodes: within 1.5 %
    (measured +1.1 % at 8 m/s, +0.1 % at 12 m/s; at 12 m/s the plain mean over the nodes, tip and hub
    included, is 7.6 % off, at 8 m/s it happens to agree)."""
    from peers import ccblade_polars, ccblade_rotor
    from test_rotor_performance import ccblade_like

    rotor, afs = ccblade_rotor(iea_model, shear_exponent=0.0)
    loads, _ = rotor.distributedAeroLoads(speed, rpm, pitch, 0.0)
    model = ccblade_like(iea_model)
    model.airfoils = ccblade_polars(afs)
    model.bem.dbemt_mode = 2
    t = Turbine(model.to_text())
    t.kinematics[2] = model.tower_base_height
    t.set_wind_steady(speed, model.tower_base_height + model.hub_height, 0.0)
    t.set_rotor_speed(rpm * np.pi / 30)
    t.set_blade_pitch([np.radians(pitch)] * 3)
    t.start(0.0)
    t.step(0.02)

    cone, tilt = np.radians(model.precone_deg), np.radians(model.shaft_tilt_deg)
    along = model.hub_radius + model.blade[:, 0]
    radius = along * np.cos(cone)  # on the rotor plane
    u = np.clip((radius / radius.max() - 0.7) / 0.1, -1.0, 1.0)
    kernel = (1.0 - u**2) ** 3
    a = np.sum(kernel * np.interp(along, rotor.r, loads["a"])) / kernel.sum()
    expected = 1.1 * radius.max() / ((1.0 - 1.3 * a) * speed * np.cos(tilt))
    assert t.output("DBEMTau1") == pytest.approx(expected, rel=0.015)
