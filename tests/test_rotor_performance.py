"""Steady rotor performance against CCBlade (peer code, same inputs) and ROSCO's Cp/Ct table."""

import numpy as np
import pytest
from peers import ccblade_polars, ccblade_rotor

from orcawind.io.data import rosco_deck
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
    skewed-wake model, straight blade."""
    model.bem.skew_model = False
    model.bem.curvature = False
    model.bem.dbemt_mode = 0
    model.bem.tower_potential = model.bem.tower_drag = False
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
