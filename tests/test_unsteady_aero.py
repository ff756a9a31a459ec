"""Dynamic stall (AeroDyn's UA_Mod 3 Beddoes-Leishman and 6 Oye) of one IEA 15 MW blade section,
driven through lf_section_response as AeroDyn's unsteady-aerodynamics driver drives a section."""

import copy

import numpy as np
import pytest

from orcawind.libfast import LibfastError, Turbine

SPEED = 60.0  # m/s relative wind: about the section's speed at 75 % span at rated


@pytest.fixture(scope="module")
def section(_iea_model):
    """The airfoil and chord at 75 % span, and a libfast instance to drive it."""
    model = copy.deepcopy(_iea_model)
    span = model.blade[:, 0] + model.hub_radius
    j = int(np.argmin(np.abs(span / model.tip_radius - 0.75)))
    airfoil = int(model.blade[j, 6]) - 1
    return Turbine(model.to_text()), airfoil, float(model.blade[j, 5]), model.airfoils[airfoil].unsteady


def pitching(section, mode, k, mean=10.0, amplitude=10.0, cycles=4):
    """Cl over the last cycle of alpha = mean + amplitude sin(w t), reduced frequency k = w c / (2 U)."""
    turbine, airfoil, chord, _ = section
    w = 2.0 * k * SPEED / chord
    period = 2 * np.pi / w
    dt = min(0.002, period / 4000)
    t = np.arange(0.0, cycles * period, dt)
    alpha = np.radians(mean + amplitude * np.sin(w * t))
    cl = turbine.section_response(airfoil, mode, chord, dt, alpha, SPEED)[0]
    static = turbine.section_response(airfoil, 0, chord, dt, alpha, SPEED)[0]
    last = t >= (cycles - 1) * period
    rising = np.cos(w * t[last]) > 0
    return np.degrees(alpha[last]), cl[last], static[last], rising


@pytest.mark.parametrize("mode", [3, 6])
def test_held_section_returns_the_static_polar(section, mode):
    """Whatever the angle (attached, stall, deep stall), a section held there settles on the table."""
    turbine, airfoil, chord, _ = section
    for deg in (-8.0, 2.0, 12.0, 18.0, 30.0):
        alpha = np.full(4000, np.radians(deg))
        alpha[:10] = np.radians(deg - 3.0)  # arrive from elsewhere, then hold
        dyn = turbine.section_response(airfoil, mode, chord, 0.005, alpha, SPEED)
        static = turbine.section_response(airfoil, 0, chord, 0.005, alpha, SPEED)
        for d, s in zip(dyn, static):
            assert abs(d[-1] - s[-1]) < 1e-6 * max(1.0, abs(s[-1])), (deg, d[-1], s[-1])


@pytest.mark.parametrize("cutoff", [None, 1e4], ids=["deck filter", "no filter"])
def test_attached_flow_step_follows_the_indicial_response(section, _iea_model, cutoff):
    """A 1 deg step in the attached range: the circulatory lift builds up as the two-exponential
    indicial function of the airfoil's own constants, 1 - A1 exp(-b1 beta^2 s) - A2 exp(-b2 beta^2 s)
    (s in semi-chords travelled, beta^2 = 1 - M^2), the discrete form of Wagner's function, applied to
    the angle of attack after AeroDyn's first-order low-pass at the reduced frequency filtCutOff
    (f = k U / (pi c)), summed here as the superposition of the filtered angle's increments: with the
    deck's filter (k = 0.5, 0.05 s here) from 0.4 s after the step, when the impulsive load of the
    pitch rate (which AeroDyn passes through the filter once more) has decayed; without it from 0.1 s."""
    turbine, airfoil, chord, u = section
    if cutoff is not None:
        model = copy.deepcopy(_iea_model)
        model.airfoils[airfoil].unsteady["filtCutOff"] = cutoff
        turbine, u = Turbine(model.to_text()), model.airfoils[airfoil].unsteady
    dt = 0.0005
    t = np.arange(0.0, 1.5, dt)
    alpha = np.where(t < 0.1, np.radians(2.0), np.radians(3.0))
    cl = turbine.section_response(airfoil, 3, chord, dt, alpha, SPEED)[0]
    static = turbine.section_response(airfoil, 0, chord, dt, np.radians([2.0, 3.0]), SPEED)[0]
    beta2 = 1.0 - (SPEED / 335.0) ** 2
    decay = np.exp(-2.0 * np.pi * dt * u["filtCutOff"] * SPEED / (np.pi * chord))
    filtered = np.empty_like(alpha)
    filtered[0] = alpha[0]
    for n in range(1, len(t)):
        filtered[n] = decay * filtered[n - 1] + (1.0 - decay) * alpha[n]
    increments = np.diff(filtered, prepend=filtered[0]) / np.radians(1.0)

    def wagner(tau):
        s = 2 * SPEED * np.maximum(tau, 0.0) / chord
        return 1 - u["A1"] * np.exp(-u["b1"] * beta2 * s) - u["A2"] * np.exp(-u["b2"] * beta2 * s)

    for after in (0.4, 0.6, 0.8) if cutoff is None else (0.1, 0.2, 0.4, 0.8):
        n = np.searchsorted(t, 0.1 + after)
        expected = np.sum(increments[: n + 1] * wagner(t[n] - t[: n + 1]))
        got = (cl[n] - static[0]) / (static[1] - static[0])
        assert abs(got - expected) < 0.005, (after, got, expected)


@pytest.mark.parametrize("speed", [30.0, 60.0])
def test_the_angle_filter_acts_at_a_reduced_frequency(section, _iea_model, speed):
    """AeroDyn (OpenFAST v3 on) reads filtCutOff as a reduced frequency k_c (default 0.5): the angle of
    attack's low-pass sits at k_c U / (pi c) Hz. In the attached range (4 +- 0.5 deg) the section is
    linear, so dividing its lift response with the deck's filter by the one without leaves the filter's
    own transfer function, (1 - d) / (1 - d exp(-i w dt)) with d = exp(-2 k_c U dt / c), but for the
    impulsive load of the pitch rate, which AeroDyn filters once more: at reduced frequencies 0.02 and
    0.05 and either relative speed, the phase within 0.02 deg and the gain within 0.6 %. (Read as Hz,
    the default 20 Hz filter lagged 0.9 deg at 60 m/s and k = 0.05 instead of 5.6.)"""
    _, airfoil, chord, u = section
    model = copy.deepcopy(_iea_model)
    model.airfoils[airfoil].unsteady["filtCutOff"] = 1e4
    unfiltered = Turbine(model.to_text())
    filtered = section[0]
    for k in (0.02, 0.05):
        w = 2.0 * k * speed / chord
        dt = 2 * np.pi / w / 2000
        t = np.arange(0.0, 6 * 2 * np.pi / w, dt)
        alpha = np.radians(4.0 + 0.5 * np.sin(w * t))
        late = t >= 3 * 2 * np.pi / w
        parts = []
        for turbine in (filtered, unfiltered):
            cl = turbine.section_response(airfoil, 3, chord, dt, alpha, speed)[0]
            basis = np.column_stack([np.ones(late.sum()), np.sin(w * t[late]), np.cos(w * t[late])])
            _, a, b = np.linalg.lstsq(basis, cl[late], rcond=None)[0]
            parts.append(complex(a, b))  # a sin + b cos = Im((a + i b) exp(i w t))
        d = np.exp(-2.0 * u["filtCutOff"] * speed * dt / chord)
        expected = (1 - d) / (1 - d * np.exp(-1j * w * dt))
        ratio = parts[0] / parts[1]
        assert abs(abs(ratio) / abs(expected) - 1) < 0.006, (k, abs(ratio), abs(expected))
        assert abs(np.degrees(np.angle(ratio / expected))) < 0.02, (k, np.degrees(np.angle(ratio)))


def test_beddoes_leishman_loop_through_stall(section):
    """alpha = 10 +- 10 deg at k = 0.1: Cl passes the static maximum on the upstroke (delayed stall,
    vortex lift) and the flow reattaches late on the downstroke (Cl below the static curve)."""
    alpha, cl, static, rising = pitching(section, 3, 0.1)
    cl_max_static = pitching(section, 0, 0.1)[1].max()
    assert cl.max() > 1.15 * cl_max_static, (cl.max(), cl_max_static)
    peak = np.argmax(cl)
    assert rising[peak] or alpha[peak] > 19.0  # the peak is at the top of the upstroke
    window = (~rising) & (alpha > 8.0) & (alpha < 15.0)
    assert np.mean(static[window] - cl[window]) > 0.15  # reattachment lags on the way down
    up, down = rising & (alpha > 5) & (alpha < 8), (~rising) & (alpha > 5) & (alpha < 8)
    assert np.mean(cl[up]) < np.mean(cl[down]) + 0.5  # the loop closes at low angles


def test_oye_loop_through_stall(section):
    alpha, cl, static, rising = pitching(section, 6, 0.1)
    assert cl.max() > 1.05 * static.max()
    up, down = rising & (alpha > 12) & (alpha < 18), (~rising) & (alpha > 12) & (alpha < 18)
    assert np.mean(cl[up]) - np.mean(cl[down]) > 0.1  # hysteresis: the upstroke keeps the lift


@pytest.mark.parametrize("mode", [3, 6])
def test_slow_pitching_collapses_onto_the_static_polar(section, mode):
    """The loop closes onto the static curve as the reduced frequency goes to zero."""
    deviation = {}
    for k in (0.002, 0.0005):
        _, cl, static, _ = pitching(section, mode, k, cycles=2)
        deviation[k] = np.abs(cl - static).max()
    assert deviation[0.0005] < 0.02
    assert deviation[0.0005] < 0.5 * deviation[0.002], deviation


def test_misuse_is_refused(section):
    turbine, airfoil, chord, _ = section
    a = np.zeros(3)
    with pytest.raises(LibfastError, match="airfoil 999"):
        turbine.section_response(999, 3, chord, 0.01, a, SPEED)
    with pytest.raises(LibfastError, match="mode 4"):
        turbine.section_response(airfoil, 4, chord, 0.01, a, SPEED)
    with pytest.raises(LibfastError, match="chord > 0"):
        turbine.section_response(airfoil, 3, -1.0, 0.01, a, SPEED)
    with pytest.raises(LibfastError, match="non-finite"):
        turbine.section_response(airfoil, 3, chord, 0.01, np.array([0.0, np.nan]), SPEED)
    cylinder = 0  # the root cylinder has no unsteady data in the deck
    with pytest.raises(LibfastError, match="no unsteady constants"):
        turbine.section_response(cylinder, 3, chord, 0.01, a, SPEED)
