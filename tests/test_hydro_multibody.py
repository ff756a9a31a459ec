"""Multi-body WAMIT data (NBody = 2, 12 DOFs): one set serving two hulls. Built here from the deck's
single-body files: without cross terms it must give the independent-body runs bit for bit; with
synthetic, physically valid cross terms the response in regular waves must follow the 12-DOF
frequency-domain solution of the same M, A(w), B(w), C and X(w)."""

from pathlib import Path

import numpy as np
import pytest
from casebuild import run_case, write_case
from test_hydro import DAMPING, DECK, HYDRO, RHO, STIFFNESS, G, interp_matrix, linear_model, static_equilibrium

import orcawind
from orcawind.coupling import Simulation
from orcawind.errors import CaseError

GAP = 500.0  # m between the hulls, across the waves (both see the same phase)


def write_pair(folder: Path, coupling: float = 0.0, second_excitation: float = 1.0) -> Path:
    """An NBody = 2 set from two copies of the deck's .1, .3, .hst: body 2's DOFs 7-12; the cross
    blocks of A(inf), A(w) and B(w) `coupling` times body 1's own (so the 12 x 12 matrices stay
    symmetric and positive for |coupling| < 1); body 2's excitation `second_excitation` times body 1's."""
    root = folder / "pair"

    def rows(suffix: str) -> list[list[str]]:
        return [line.split() for line in HYDRO.with_suffix(suffix).read_text().splitlines() if line.strip()]

    out = []
    for r in rows(".1"):
        period, i, j, values = r[0], int(r[1]), int(r[2]), [float(v) for v in r[3:]]
        for a, b, factor in ((0, 0, 1.0), (6, 6, 1.0), (0, 6, coupling), (6, 0, coupling)):
            if factor:
                out.append(f"{period} {i + a} {j + b} " + " ".join(f"{factor * v:.9e}" for v in values))
    root.with_suffix(".1").write_text("\n".join(out) + "\n")
    out = []
    for r in rows(".3"):
        period, heading, i, values = r[0], r[1], int(r[2]), [float(v) for v in r[3:]]
        out.append(" ".join([period, heading, str(i), *r[3:]]))
        mod, phase, re, im = values
        scaled = [second_excitation * mod, phase, second_excitation * re, second_excitation * im]
        out.append(" ".join([period, heading, str(i + 6), *(f"{v:.9e}" for v in scaled)]))
    root.with_suffix(".3").write_text("\n".join(out) + "\n")
    out = [f"{int(i) + a} {int(j) + a} {c}" for i, j, c in rows(".hst") for a in (0, 6)]
    root.with_suffix(".hst").write_text("\n".join(out) + "\n")
    return root


def two_hulls(waves: str, hydro: str = "", tmax: float = 300.0, initial: str = "[0, 0, 0, 0, 0, 0]") -> str:
    """Two free VolturnUS-S hulls (turbine mass, no rotor) GAP apart across the waves, a soft spring
    in surge, sway and yaw for each one's mooring."""
    hull = """
[[bodies]]
name = "B{k}"
position = [0.0, {y}, 0.0]
dynamics = "free"
structure = "rosco:{deck}"
initial = {initial}
[bodies.hydro]
backend = "cummins"
extra_stiffness = {stiffness}
{hydro}
"""
    body = "\n".join(
        hull.format(k=k, y=(k - 1) * GAP, deck=DECK, initial=initial, stiffness=STIFFNESS, hydro=hydro.format(k=k))
        for k in (1, 2)
    )
    head = f"[simulation]\ntmax = {tmax}\n[environment]\ngravity = {G}\nwater_density = {RHO}\n"
    return head + f"[environment.waves]\n{waves}\n" + body


SET = 'wamit = "pair"\nwamit_body = {k}'


def test_a_set_without_cross_terms_gives_the_independent_bodies_bit_for_bit(tmp_path):
    """The deck's data twice in one NBody = 2 set, no cross terms: the two hulls stay two groups and
    every channel equals the run with each hull's own (the deck's) data exactly."""
    write_pair(tmp_path)
    waves = 'kind = "jonswap"\nhs = 4.0\ntp = 10.0\nseed = 2'
    shared = run_case(tmp_path, two_hulls(waves, SET, tmax=200.0))
    alone = run_case(tmp_path, two_hulls(waves, "", tmax=200.0))
    assert shared.channels.keys() == alone.channels.keys()
    for name in alone.channels:
        assert np.array_equal(shared[name], alone[name]), name
    assert np.abs(shared["B2.PtfmHeave"]).max() > 0.1  # the sea moves them
    sim = Simulation(orcawind.load_case(write_case(tmp_path, two_hulls(waves, SET, tmax=1.0))))
    assert [list(g) for g in sim.system.groups] == [[0], [1]]
    sim.finalize()


COUPLING, SECOND = 0.3, 0.5


@pytest.fixture(scope="module")
def coupled_model():
    """One hull's M, C, A(w), B(w), X(w) with its turbine (test_hydro's linear model, built independently
    of the multi-body code path); frequency_response assembles the two hulls' 12 DOFs from it."""
    return linear_model()


def frequency_response(model, omega: float, amplitude: float, coupling: float) -> np.ndarray:
    """The 12 DOFs' complex amplitudes: [[Z + i w D, Zc], [Zc, Z + i w D]] x = [X, SECOND X] a, with
    Z = -w^2 (M + A) + i w B + C and the cross block Zc = coupling (-w^2 A + i w B)."""
    _, rigid, stiffness, rad, exc = model
    added = interp_matrix(omega, rad.omega, rad.added_mass)
    damping = interp_matrix(omega, rad.omega, rad.damping)
    own = -(omega**2) * (rigid + added) + 1j * omega * (damping + np.diag(DAMPING)) + stiffness
    cross = coupling * (-(omega**2) * added + 1j * omega * damping)
    force = exc.at(np.array([omega]), 0.0)[0] * amplitude
    return np.linalg.solve(np.block([[own, cross], [cross, own]]), np.concatenate([force, SECOND * force]))


@pytest.mark.parametrize("period", [8.0, 12.0, 16.0])
def test_coupled_hulls_follow_the_12_dof_frequency_domain_solution(tmp_path, coupled_model, period):
    """Synthetic cross terms (30 % of each hull's own A(inf), A(w), B(w)), body 2 excited at half
    body 1's force, small regular waves: both hulls' steady heave and pitch amplitudes within 2 % of
    the 12-DOF frequency-domain solution; the cross terms change that solution by more than that."""
    mass, _, stiffness, _, _ = coupled_model
    write_pair(tmp_path, COUPLING, SECOND)
    amplitude = 0.1
    rest = static_equilibrium(mass, stiffness)
    initial = "[" + ", ".join(f"{float(v):.9g}" for v in [0, 0, rest[2], 0, np.degrees(rest[4]), 0]) + "]"
    hydro = SET + f"\nadditional_damping = false\nextra_damping = {DAMPING}"
    waves = f'kind = "regular"\nheight = {2 * amplitude}\nperiod = {period}'
    result = run_case(tmp_path, two_hulls(waves, hydro, tmax=400.0 + 3 * period, initial=initial))
    omega = 2 * np.pi / period
    response = frequency_response(coupled_model, omega, amplitude, COUPLING)
    uncoupled = frequency_response(coupled_model, omega, amplitude, 0.0)
    t = result["Time"]
    window = t >= t[-1] - 3 * period
    basis = np.column_stack([np.cos(omega * t[window]), np.sin(omega * t[window]), np.ones(window.sum())])
    changed = 0.0
    for body in (0, 1):
        for dof, name, scale in ((2, "PtfmHeave", 1.0), (4, "PtfmPitch", np.pi / 180)):
            coef = np.linalg.lstsq(basis, result[f"B{body + 1}.{name}"][window] * scale, rcond=None)[0]
            expected = abs(response[6 * body + dof])
            assert abs(np.hypot(*coef[:2]) / expected - 1) < 0.02, (body, name, np.hypot(*coef[:2]), expected)
            changed = max(changed, abs(expected / abs(uncoupled[6 * body + dof]) - 1))
    assert changed > 0.05, changed


def test_a_set_body_the_case_lacks_is_named(tmp_path):
    """Cross terms to a body of the set that no body of the case takes: an error naming the key."""
    write_pair(tmp_path, COUPLING)
    text = two_hulls('kind = "still"', SET).split("[[bodies]]")
    with pytest.raises(CaseError, match=r"bodies\[0\]\.hydro\.wamit: .*couples its body 2 to this one"):
        Simulation(orcawind.load_case(write_case(tmp_path, "[[bodies]]".join(text[:2]))))
