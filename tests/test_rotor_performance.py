"""Steady rotor performance against CCBlade (peer code, same inputs) and ROSCO's Cp/Ct table, and the
pitching moment's shaft torque against its closed form."""

import numpy as np
import pytest
from peers import ccblade_polars, ccblade_rotor

from orcawind.io.data import rosco_deck
from orcawind.io.turbine_model import Airfoil
from orcawind.libfast import Turbine

V_TABLE = 10.74  # m/s, the table's wind speed (its header)
TSRS = list(range(3, 13))
PITCHES = [-2, 0, 2, 5, 8, 12]
SECTORS = 8  # ROSCO's toolbox averages CCBlade over 8 azimuths


def read_rosco_table():
    """Pitch (deg), TSR and the Cp, Ct matrices of Cp_Ct_Cq.IEA15MW.txt from the installed wheel."""
    lines = rosco_deck("IEA-15-240-RWT/Cp_Ct_Cq.IEA15MW.txt").read_text().splitlines()

    def after(title):
        start = next(i for i, line in enumerate(lines) if title in line) + 1
        rows = []
        for line in lines[start:]:
            if line.startswith("#"):
                break
            if line.strip():
                rows.append([float(x) for x in line.split()])
        return np.array(rows)

    return (
        after("Pitch angle vector")[0],
        after("TSR vector")[0],
        after("Power coefficient"),
        after("Thrust coefficient"),
    )


def ccblade_like(model):
    """libfast configured as ROSCO's toolbox configures CCBlade: steady BEM (no dynamic inflow), no
    skewed-wake model, straight blade; and CCBlade's stations: its first and last nodes moved in to 1 %
    and 99 % of the span, loads integrated to zero at the hub and the tip (here: nodes of a micrometre's
    chord, where libfast, as AeroDyn, takes no momentum balance)."""
    model.bem.skew_model = False
    model.bem.curvature = False
    model.bem.dbemt_mode = 0
    model.bem.tower_potential = model.bem.tower_drag = False
    blade = model.blade.copy()
    span = blade[:, 0]
    fraction = (span - span[0]) / (span[-1] - span[0])
    moved = blade.copy()
    for row, at in ((0, min(0.01, fraction[:2].mean())), (-1, max(0.99, fraction[-2:].mean()))):
        moved[row, :6] = [np.interp(at, fraction, blade[:, c]) for c in range(6)]
    hub, tip = blade[:1].copy(), blade[-1:].copy()
    hub[0, 5] = tip[0, 5] = 1e-6  # m: no load
    model.blade = np.vstack([hub, moved, tip])
    return model


class SectorAveragedRotor:
    """One libfast instance stepped one azimuth sector (1/8 turn) per step, as CCBlade's sectors."""

    def __init__(self, model, speed=V_TABLE, shear=0.2):
        self.model, self.speed = model, speed
        self.turbine = Turbine(model.to_text())
        self.turbine.kinematics[2] = model.tower_base_height
        self.turbine.set_wind_steady(speed, model.tower_base_height + model.hub_height, shear)  # shear about the hub
        self.turbine.start(0.0)

    def coefficients(self, tsr, pitch_deg):
        """Cp, Ct normalised as CCBlade does (R = TipRad cos(precone))."""
        m, t = self.model, self.turbine
        omega = tsr * self.speed / m.tip_radius
        sector = 2 * np.pi / SECTORS / omega
        t.set_rotor_speed(omega)
        t.set_blade_pitch([np.radians(pitch_deg)] * m.num_blades)
        t.set_time_step(sector)
        t.step(t.time)  # re-evaluate at the current azimuth with the new inputs
        power = thrust = 0.0
        for _ in range(SECTORS):
            power += t.output("RtAeroPwr") / SECTORS
            thrust += t.output("RtAeroFxh") / SECTORS
            t.step(t.time + sector)
        radius = m.tip_radius * np.cos(np.radians(m.precone_deg))
        q = 0.5 * m.air_density * self.speed**2 * np.pi * radius**2
        return power / (q * self.speed), thrust / q


def within(ours, ref, cp_ref, rel, absolute):
    """The issue's rule: relative where Cp > 0.2, absolute elsewhere."""
    return abs(ours - ref) <= (rel * abs(ref) if cp_ref > 0.2 else absolute)


@pytest.fixture(scope="module")
def ccblade_results(_iea_model):
    rotor, afs = ccblade_rotor(_iea_model)
    out = {}
    for tsr in TSRS:
        for pitch in PITCHES:
            rpm = tsr * V_TABLE / _iea_model.tip_radius * 30 / np.pi
            res, _ = rotor.evaluate([V_TABLE], [rpm], [pitch], coefficients=True)
            out[tsr, pitch] = (float(res["CP"][0]), float(res["CT"][0]))
    return out, afs


def test_bem_matches_ccblade_with_identical_inputs(iea_model, ccblade_results):
    """Same blade, same (CCBlade-smoothed) polars, same options: the two BEM solvers agree."""
    reference, afs = ccblade_results
    model = ccblade_like(iea_model)
    model.airfoils = ccblade_polars(afs)
    rotor = SectorAveragedRotor(model)
    worst = 0.0
    for (tsr, pitch), (cp_ref, ct_ref) in reference.items():
        cp, ct = rotor.coefficients(tsr, pitch)
        for ours, ref in ((cp, cp_ref), (ct, ct_ref)):
            assert within(ours, ref, cp_ref, 0.005, 0.002), (tsr, pitch, ours, ref)
            worst = max(worst, abs(ours - ref) / max(abs(ref), 0.2))
    assert worst < 0.005


def test_cp_ct_against_rosco_table(iea_model, ccblade_results):
    """ROSCO's table within 2 % (Cp > 0.2) / 0.01, where CCBlade run today on the same deck
    reproduces the table itself (the table predates the deck's current polars; see the README)."""
    reference, afs = ccblade_results
    pitch_axis, tsr_axis, cp_table, ct_table = read_rosco_table()
    model = ccblade_like(iea_model)
    model.airfoils = ccblade_polars(afs)  # the airfoil evaluation the table's generator uses
    rotor = SectorAveragedRotor(model)
    compared = failed = 0
    for tsr in TSRS:
        i = int(np.flatnonzero(tsr_axis == tsr)[0])
        for pitch in PITCHES:
            j = int(np.flatnonzero(pitch_axis == pitch)[0])
            cp_ref, ct_ref = cp_table[i, j], ct_table[i, j]
            cp_cc, ct_cc = reference[tsr, pitch]
            cp, ct = rotor.coefficients(tsr, pitch)
            for ours, peer, ref in ((cp, cp_cc, cp_ref), (ct, ct_cc, ct_ref)):
                if not within(peer, ref, cp_ref, 0.02, 0.01):
                    continue  # the table's own generator does not reproduce this entry
                compared += 1
                failed += not within(ours, ref, cp_ref, 0.02, 0.01)
    assert compared >= 95  # of 120 entries: the table must stay a meaningful reference
    assert failed == 0


def test_pitching_moment_turns_into_shaft_torque_on_a_coned_rotor(iea_model):
    """Airfoils with no lift or drag and a constant Cm: no induction, so each node sees the relative
    wind W^2 = (V cos c)^2 + (Omega r cos c)^2 (c the precone; at the tip and hub nodes, held at
    a = 1 as AeroDyn holds them, (Omega r cos c)^2 alone), and the only load is the pitching moment
    q c^2 Cm about the span axis, whose share along the shaft is sin c. The shaft torque against that
    closed form, to rounding; without the pitching moment there is no torque at all."""
    m = iea_model
    cm, speed, omega = -0.1, 9.0, 0.7
    m.airfoils = [Airfoil(np.array([-180.0, 0.0, 180.0]), np.zeros(3), np.zeros(3), np.full(3, cm)) for _ in m.airfoils]
    m.shaft_tilt_deg = 0.0
    m.bem.curvature = m.bem.skew_model = m.bem.tower_potential = m.bem.tower_shadow = m.bem.tower_drag = False
    m.bem.dbemt_mode = m.bem.ua_mode = 0
    t = Turbine(m.to_text())
    t.kinematics[2] = m.tower_base_height
    t.set_wind_steady(speed, m.tower_base_height + m.hub_height, 0.0)
    t.set_rotor_speed(omega)
    t.start(0.0)
    t.set_time_step(0.02)
    t.step(0.02)

    span, chord = m.blade[:, 0], m.blade[:, 5]
    weight = 0.5 * (np.diff(span, prepend=span[0]) + np.diff(span, append=span[-1]))
    c = np.radians(m.precone_deg)
    radius = (m.hub_radius + span) * np.cos(c)
    w2 = (omega * radius) ** 2 + np.where(np.arange(len(span)) % (len(span) - 1) == 0, 0.0, (speed * np.cos(c)) ** 2)
    torque = m.num_blades * np.sum(0.5 * m.air_density * w2 * chord**2 * weight * cm) * np.sin(c)
    assert torque > 0.0  # a nose-down moment on blades coned upwind drives the rotor
    assert t.output("RtAeroMxh") == pytest.approx(torque, rel=1e-9)
    assert abs(t.output("RtAeroFxh")) < 1e-6 * abs(torque) / m.tip_radius


def test_tilted_rotor_in_shear_has_ccblades_hub_moments(iea_model):
    """The once-per-revolution asymmetry: a rotor tilted 6 deg in sheared wind (12 m/s, exponent 0.14)
    takes the shear as a tilting moment and the in-plane wind of the tilt (blades moving against it load
    up) as a yawing moment. libfast's loads about the tower base, moved to the hub and resolved on the
    shaft's non-rotating axes, against CCBlade's hub moments with the same blade, polars and options:
    torque, tilt and yaw moments within 2 % (measured +0.2, -1.1 and +0.3 %). Without precone: CCBlade's
    hub moments leave out the arm that cone gives the blades' in-plane forces (with the deck's -4 deg,
    libfast's yaw moment is 28 % larger and CCBlade's does not move)."""
    iea_model.precone_deg = 0.0
    rotor, afs = ccblade_rotor(iea_model, shear_exponent=0.14)
    peer, _ = rotor.evaluate([12.0], [7.56], [6.3], coefficients=False)
    m = ccblade_like(iea_model)
    m.airfoils = ccblade_polars(afs)
    m.bem.ua_mode = 0
    t = Turbine(m.to_text())
    t.kinematics[2] = m.tower_base_height
    t.set_wind_steady(12.0, m.tower_base_height + m.hub_height, 0.14)
    omega = 7.56 * np.pi / 30
    t.set_rotor_speed(omega)
    t.set_blade_pitch([np.radians(6.3)] * m.num_blades)
    t.start(0.0)
    sector = 2 * np.pi / SECTORS / omega
    t.set_time_step(sector)
    t.step(0.0)
    force, moment = np.zeros(3), np.zeros(3)
    for _ in range(SECTORS):
        force += [t.output(f"AeroF{c}i") / SECTORS for c in "xyz"]
        moment += [t.output(f"AeroM{c}i") / SECTORS for c in "xyz"]
        t.step(t.time + sector)
    tilt = np.radians(-m.shaft_tilt_deg)  # the deck's -6 deg: the upwind end raised
    hub = np.array([m.overhang * np.cos(tilt), 0.0, m.hub_height])  # from the tower base
    at_hub = moment - np.cross(hub, force)
    shaft, up = np.array([np.cos(tilt), 0.0, -np.sin(tilt)]), np.array([np.sin(tilt), 0.0, np.cos(tilt)])
    ours = {"Q": at_hub @ shaft, "My": at_hub[1], "Mz": at_hub @ up}
    for name, value in ours.items():
        assert value == pytest.approx(float(np.ravel(peer[name])[0]), rel=0.02), name
