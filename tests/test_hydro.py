"""The floating platform: Cummins hydrodynamics from WAMIT data and the host's rigid-body solvers,
against the frequency-domain solution of the same data, statics and conservation laws."""

from pathlib import Path

import numpy as np
import pytest
from casebuild import run_case

from orcawind import load_case
from orcawind.bodies import euler_to_matrix, small_rotation_angles
from orcawind.coupling import Simulation
from orcawind.errors import DeckError
from orcawind.io.data import rosco_deck
from orcawind.io.openfast import structure_mass
from orcawind.io.wamit import read_excitation, read_hydrostatics, read_radiation

DECK = "IEA-15-240-RWT-UMaineSemi"
RHO, G = 1025.0, 9.81
VOLUME = 20206.34889  # m^3, HydroDyn PtfmVol0 of the deck
STIFFNESS = [6.6e4, 6.6e4, 0.0, 0.0, 0.0, 9.2e7]  # the decay example's mooring stand-in
HYDRO = Path(str(rosco_deck(DECK))).parent / "HydroData" / DECK


def platform_case(initial="[0, 0, 0, 0, 0, 0]", extra="", waves='kind = "still"', tmax=300.0, sim=""):
    return f"""
[simulation]
tmax = {tmax}
dt_global = 0.2
{sim}
[environment]
gravity = {G}
water_density = {RHO}
[environment.waves]
{waves}

[[bodies]]
name = "platform"
dynamics = "free"
structure = "rosco:{DECK}"
initial = {initial}
[bodies.hydro]
backend = "cummins"
extra_stiffness = {STIFFNESS}
{extra}
"""


@pytest.fixture(scope="module")
def frequency_domain():
    return linear_model()


def linear_model():
    """M, C, A(w), B(w), X(w) of the platform with the turbine, at rest: the linear model in the
    frequency domain, built here from the WAMIT files and the structure's mass independently of the
    time-domain code."""
    mass = structure_mass(rosco_deck(DECK))
    m, c = mass.mass, mass.cm
    rigid = np.zeros((6, 6))
    rigid[:3, :3] = m * np.eye(3)
    cx = np.array([[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]])
    rigid[:3, 3:], rigid[3:, :3] = -m * cx, m * cx
    rigid[3:, 3:] = mass.about(np.zeros(3))
    stiffness = read_hydrostatics(HYDRO.with_suffix(".hst"), RHO, G) + np.diag(STIFFNESS)
    # weight at the centre of mass: restoring in roll and pitch, -m g z_c, and coupling to yaw
    stiffness[3, 3] += -m * G * c[2]
    stiffness[4, 4] += -m * G * c[2]
    radiation = read_radiation(HYDRO.with_suffix(".1"), RHO)
    excitation = read_excitation(HYDRO.with_suffix(".3"), RHO, G)
    return mass, rigid, stiffness, radiation, excitation


def interp_matrix(omega, table_omega, table):
    return np.array([[np.interp(omega, table_omega, table[:, i, j]) for j in range(6)] for i in range(6)])


def natural_period(fd, dof):
    """Undamped natural period of the mode dominated by `dof`: eig(C, M + A(w)) iterated on w."""
    _, rigid, stiffness, rad, _ = fd
    omega = 0.3
    for _ in range(50):
        added = interp_matrix(omega, rad.omega, rad.added_mass)
        values, vectors = np.linalg.eig(np.linalg.solve(rigid + added, stiffness))
        k = np.argmax(np.abs(vectors[dof, :]) / np.linalg.norm(vectors, axis=0))
        omega = np.sqrt(values[k].real)
    return 2 * np.pi / omega


def crossings_period(t, x):
    """Mean period between up-crossings of x about its final mean."""
    x = x - x[t > t[-1] - 100].mean()
    i = np.where((x[:-1] < 0) & (x[1:] >= 0))[0]
    times = t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])
    return np.diff(times[:4]).mean()


def static_equilibrium(mass, stiffness):
    """q with C q = buoyancy - weight (and the weight's moment about the reference point)."""
    m = mass.mass
    load = np.array([0, 0, RHO * G * VOLUME - m * G, 0, m * G * mass.cm[0], 0.0])
    return np.linalg.solve(stiffness + np.diag([1e-9] * 6), load)


def test_static_equilibrium_from_mass_and_buoyancy(tmp_path, frequency_domain):
    """From rest at the undisplaced position the platform settles where C q = buoyancy - weight
    (linear damping added to settle sooner: it does not move the equilibrium)."""
    mass, _, stiffness, _, _ = frequency_domain
    result = run_case(tmp_path, platform_case(tmax=600.0, extra=f"extra_damping = {DAMPING}"))
    q = static_equilibrium(mass, stiffness)
    late = result["Time"] > 400
    assert abs(result["PtfmHeave"][late].mean() - q[2]) < 0.005 * abs(q[2])
    assert abs(np.radians(result["PtfmPitch"][late].mean()) - q[4]) < 0.005 * abs(q[4])
    assert abs(q[2] - 1.0) < 0.1  # m: a lighter turbine-and-hull than its displacement, without mooring


@pytest.mark.parametrize("dof, initial", [(2, "[0, 0, 2.0, 0, 0, 0]"), (4, "[0, 0, 0, 0, 5.0, 0]")])
def test_decay_period_matches_the_eigenvalue(tmp_path, frequency_domain, dof, initial):
    """Heave and pitch free decays: the period within 2 % of the undamped one from (M + A(w_n), C)."""
    name = {2: "PtfmHeave", 4: "PtfmPitch"}[dof]
    result = run_case(tmp_path, platform_case(initial))
    measured = crossings_period(result["Time"], result[name])
    expected = natural_period(frequency_domain, dof)
    assert abs(measured / expected - 1) < 0.02, (measured, expected)


RAO_PERIODS = [5.0, 6.5, 8.0, 10.0, 12.0, 15.0, 18.0, 25.0]
DAMPING = [8e5, 8e5, 1.4e6, 1.2e9, 1.2e9, 5e8]  # linear, a few % of critical, so transients die out


@pytest.mark.parametrize("period", RAO_PERIODS)
def test_linear_rao(tmp_path, frequency_domain, period):
    """Small regular waves: the steady heave and pitch amplitudes within 2 % of the frequency-domain RAO."""
    mass, rigid, stiffness, rad, exc = frequency_domain
    amplitude = 0.1
    rest = static_equilibrium(mass, stiffness)  # start there: no static transient to outlast
    initial = [0, 0, rest[2], 0, np.degrees(rest[4]), 0]
    case = platform_case(
        initial="[" + ", ".join(f"{float(v):.9g}" for v in initial) + "]",
        extra=f"additional_damping = false\nextra_damping = {DAMPING}",
        waves=f'kind = "regular"\nheight = {2 * amplitude}\nperiod = {period}',
        tmax=400.0 + 3 * period,
    )
    result = run_case(tmp_path, case)
    omega = 2 * np.pi / period
    impedance = (
        -(omega**2) * (rigid + interp_matrix(omega, rad.omega, rad.added_mass))
        + 1j * omega * (interp_matrix(omega, rad.omega, rad.damping) + np.diag(DAMPING))
        + stiffness
    )
    response = np.linalg.solve(impedance, exc.at(np.array([omega]), 0.0)[0] * amplitude)
    t = result["Time"]
    window = t >= t[-1] - 3 * period
    basis = np.column_stack([np.cos(omega * t[window]), np.sin(omega * t[window]), np.ones(window.sum())])
    for dof, name, scale in ((2, "PtfmHeave", 1.0), (4, "PtfmPitch", np.pi / 180)):
        coef = np.linalg.lstsq(basis, result[name][window] * scale, rcond=None)[0]
        assert abs(np.hypot(*coef[:2]) / abs(response[dof]) - 1) < 0.02, (name, np.hypot(*coef[:2]), abs(response[dof]))


def step_size_case(tmax, integrator, dt):
    waves = 'kind = "jonswap"\nhs = 6.0\ntp = 10.0\ngamma = 1.0\nseed = 3'
    sim = f'integrator = "{integrator}"'
    return platform_case(waves=waves, tmax=tmax, sim=sim).replace("dt_global = 0.2", f"dt_global = {dt}")


def compare_step_sizes(tmp_path, tmax):
    implicit = run_case(tmp_path, step_size_case(tmax, "generalized-alpha", 0.2))
    explicit = run_case(tmp_path, step_size_case(tmax, "rk4", 0.02))
    for name in ("PtfmSurge", "PtfmHeave", "PtfmPitch"):
        a, b = implicit[name][implicit["Time"] > 100], explicit[name][explicit["Time"] > 100]
        assert abs(a.std() / b.std() - 1) < 0.02, (name, a.std(), b.std())
        assert abs(np.abs(a - b.mean()).max() / np.abs(b - b.mean()).max() - 1) < 0.05, name


def test_large_step_implicit_agrees_with_small_step_explicit(tmp_path):
    """JONSWAP Hs 6 m, Tp 10 s: generalized-alpha at 0.2 s against RK4 at 0.02 s (400 s here)."""
    compare_step_sizes(tmp_path, 400.0)


@pytest.mark.slow
def test_large_step_implicit_agrees_with_small_step_explicit_1200s(tmp_path):
    compare_step_sizes(tmp_path, 1200.0)


def test_torque_free_body_keeps_its_angular_momentum(tmp_path):
    """No gravity, no hydro: a tumbling asymmetric body keeps its angular momentum and energy through
    large rotations (RK4 at small steps): the Euler-angle kinematics take no small-angle shortcut."""
    case = """
[simulation]
tmax = 20.0
dt_global = 0.005
dt_turbine = 0.005
integrator = "rk4"
[environment]
gravity = 0.0
[[bodies]]
name = "top"
dynamics = "free"
mass = 1000.0
inertia = [1000.0, 2000.0, 3000.0]
initial = [0, 0, 0, 10.0, -20.0, 30.0]
initial_velocity = [0, 0, 0, 20.0, 60.0, 30.0]
"""
    r = run_case(tmp_path, case)
    inertia = np.diag([1000.0, 2000.0, 3000.0])
    momentum, energy = [], []
    for k in range(0, len(r["Time"]), 200):
        rot = euler_to_matrix(*np.radians([r["PtfmRoll"][k], r["PtfmPitch"][k], r["PtfmYaw"][k]]))
        w = np.radians([r["PtfmRVxi"][k], r["PtfmRVyi"][k], r["PtfmRVzi"][k]])
        big = rot @ inertia @ rot.T
        momentum.append(big @ w)
        energy.append(0.5 * w @ big @ w)
    momentum, energy = np.array(momentum), np.array(energy)
    assert np.ptp(np.radians(r["PtfmYaw"])) > 1.0  # it really turns
    assert np.abs(momentum - momentum[0]).max() < 1e-6 * np.linalg.norm(momentum[0])
    assert np.ptp(energy) < 1e-6 * energy[0]


def test_a_pitch_decay_does_not_depend_on_the_heading(tmp_path):
    """The hull's restoring and damping are its own, whichever way it heads: a 5 deg pitch decay with
    the hull turned 30 deg (no yaw stiffness, so it stays turned) follows the unturned one, pitch about
    its own axis and no roll. Restoring taken on global angles would roll it by C55 pitch sin(30 deg)."""
    isotropic = "extra_stiffness = [6.6e4, 6.6e4, 0.0, 0.0, 0.0, 0.0]"
    runs = []
    for heading in (0.0, 30.0):
        case = platform_case(f"[0, 0, 0, 0, 5.0, {heading}]", tmax=120.0).replace(
            f"extra_stiffness = {STIFFNESS}", isotropic
        )
        (tmp_path / f"heading{heading:.0f}").mkdir()
        runs.append(run_case(tmp_path / f"heading{heading:.0f}", case))
    straight, turned = runs
    assert np.ptp(straight["PtfmPitch"]) > 8.0  # deg: it decays through several swings
    assert np.abs(turned["PtfmYaw"] - 30.0).max() < 0.01
    assert np.abs(turned["PtfmPitch"] - straight["PtfmPitch"]).max() < 0.01  # deg, of a 5 deg decay
    assert np.abs(turned["PtfmRoll"] - straight["PtfmRoll"]).max() < 0.01


def elastodyn_small_rotation(t1: float, t2: float, t3: float) -> np.ndarray:
    """ElastoDyn's SmllRotTrans (global to local), written from its closed form (NWTC Library: the
    small-angle matrix made orthonormal, symmetric in the three angles)."""
    s = t1 * t1 + t2 * t2 + t3 * t3
    q = np.sqrt(1.0 + s)
    d, e = s * q, q - 1.0
    return np.array(
        [
            [(t1 * t1 * q + t2 * t2 + t3 * t3) / d, (t3 * s + t1 * t2 * e) / d, -(t2 * s - t1 * t3 * e) / d],
            [-(t3 * s - t1 * t2 * e) / d, (t1 * t1 + t2 * t2 * q + t3 * t3) / d, (t1 * s + t2 * t3 * e) / d],
            [(t2 * s + t1 * t3 * e) / d, -(t1 * s - t2 * t3 * e) / d, (t1 * t1 + t2 * t2 + t3 * t3 * q) / d],
        ]
    )


def test_small_rotation_angles_are_elastodyns():
    """The angles the validation compares OpenFAST's platform with invert ElastoDyn's SmllRotTrans, and
    differ from Z-Y-X Euler angles by half pitch times yaw in roll."""
    angles = np.random.default_rng(7).uniform(-0.3, 0.3, (20, 3))
    turns = np.array([elastodyn_small_rotation(*a).T for a in angles])
    assert np.abs(small_rotation_angles(turns) - angles).max() < 1e-12
    roll = small_rotation_angles(euler_to_matrix(0.0, 0.06, 0.01))[0]
    assert roll == pytest.approx(-0.5 * 0.06 * 0.01, rel=0.01)


def test_strip_theory_members_left_out_are_named(tmp_path):
    """A HydroDyn file with Morison members: the run says they are not modelled, not silently."""
    deck = Path(str(rosco_deck(DECK))).parent
    for source in deck.iterdir():
        if source.is_file():
            (tmp_path / source.name).symlink_to(source)
    hydro = tmp_path / f"{DECK}_HydroDyn.dat"
    text = hydro.read_text().replace("0           NMembers", "2           NMembers")
    hydro.unlink()
    hydro.write_text(text)
    (tmp_path / "HydroData").symlink_to(deck / "HydroData")
    case = platform_case(tmax=0.4, extra=f'model = "{tmp_path / DECK}.fst"')
    (tmp_path / "case.toml").write_text(case)
    notes = Simulation(load_case(tmp_path / "case.toml")).notes
    assert any("2 strip-theory members (NMembers) are not modelled" in note for note in notes), notes


@pytest.mark.parametrize(
    "suffix, edit, expected",
    [
        (
            ".1",
            lambda s: "\n".join(line for line in s.splitlines() if not line.split()[0].startswith("0.0")),
            "no infinite-frequency rows",
        ),
        (".1", lambda s: s.replace("1.233416E+04", "1.2x3416E+04", 1), r"\.1:1: expected numbers"),
        (".1", lambda s: s.replace("     1     1  1.233416E+04", "     1     1", 1), "expected 4 or 5 columns"),
        (".1", lambda s: s.replace("     1     1  1.233416E+04", "     9     1  1.233416E+04", 1), "DOF index 9"),
        (".3", lambda s: "\n".join(s.splitlines()[:-7]), "no excitation rows for period"),
        (".hst", lambda s: s.replace("4.430486E+02", "nan"), "non-finite"),
        (".hst", lambda s: "", "empty WAMIT"),
    ],
)
def test_malformed_wamit_files(tmp_path, suffix, edit, expected):
    text = HYDRO.with_suffix(suffix).read_text()
    path = tmp_path / f"bad{suffix}"
    path.write_text(edit(text))
    reader = {
        ".1": lambda p: read_radiation(p, RHO),
        ".3": lambda p: read_excitation(p, RHO, G),
        ".hst": lambda p: read_hydrostatics(p, RHO, G),
    }[suffix]
    with pytest.raises(DeckError, match=expected) as exc:
        reader(path)
    assert str(path) in str(exc.value)


def test_mean_drift_offsets_the_platform(tmp_path, frequency_domain):
    """A regular wave (H 4 m, T 8 s) pushes the platform downwave by a^2 T_11(omega) / K_surge, with T_11 the
    mean-drift coefficient on the diagonal of the deck's QTF (.12d)."""
    from orcawind.io.wamit import read_qtf

    mass, _, stiffness, _, _ = frequency_domain
    rest = static_equilibrium(mass, stiffness)
    initial = "[" + ", ".join(f"{float(v):.9g}" for v in [0, 0, rest[2], 0, np.degrees(rest[4]), 0]) + "]"
    case = platform_case(
        initial=initial,
        extra=f"extra_damping = {DAMPING}",
        waves='kind = "regular"\nheight = 4.0\nperiod = 8.0',
        tmax=900.0,
    )
    result = run_case(tmp_path, case)
    qtf = read_qtf(HYDRO.with_suffix(".12d"), RHO, G)
    omega, t = qtf.omega, qtf.mean_drift
    expected = 2.0**2 * np.interp(2 * np.pi / 8.0, omega, t[:, 0]) / STIFFNESS[0]
    late = result["Time"] > 600
    assert abs(result["PtfmSurge"][late].mean() / expected - 1) < 0.02
    no_drift = run_case(tmp_path, case.replace("extra_damping", 'drift = "none"\nextra_damping'))
    assert abs(no_drift["PtfmSurge"][late].mean()) < 0.02 * expected


def test_wave_record_is_reproduced(tmp_path):
    """An elevation record (OpenFAST's caseB_dev sea) becomes components that give the record back."""
    from conftest import REFERENCE

    from orcawind.environment.waves import from_record

    record = np.loadtxt(REFERENCE / "caseB_dev_wave.txt", comments="#")
    sea = from_record(REFERENCE / "caseB_dev_wave.txt", omega_max=np.pi / 0.05)
    t = record[:2000, 0]
    assert np.allclose(sea.elevation(t), record[:2000, 1], atol=1e-4 * np.abs(record[:, 1]).max())
    band = from_record(REFERENCE / "caseB_dev_wave.txt")  # the default band, to 4 rad/s
    hs = 4 * np.sqrt(0.5 * np.sum(band.amplitude**2))
    assert abs(hs / 2.0 - 1) < 0.1  # the case's Hs of 2.0 m, to sampling variability


def test_prescribed_and_free_bodies_together(tmp_path):
    """A turbine on a prescribed body sees that body at each step's end whatever else floats nearby."""
    from casebuild import rotor_case

    surge = "[bodies.motion]\namplitude = [2.0, 0, 0, 0, 0, 0]\nperiod = [60.0, 0, 0, 0, 0, 0]"
    alone = run_case(tmp_path, rotor_case(8.0, surge, tmax=10.0))
    floating = f"""
[[bodies]]
name = "float"
position = [500.0, 0, 0]
dynamics = "free"
structure = "rosco:{DECK}"
initial = [0, 0, 2.0, 0, 0, 0]
[bodies.hydro]
backend = "cummins"
extra_stiffness = {STIFFNESS}
"""
    text = rotor_case(8.0, surge, tmax=10.0).replace("[[turbines]]", floating + "\n[[turbines]]")
    both = run_case(tmp_path, text)
    assert np.array_equal(both["RtAeroFxh"], alone["RtAeroFxh"])
    assert np.allclose(both["platform.PtfmSurge"], alone["PtfmSurge"])
    assert np.ptp(both["float.PtfmHeave"]) > 0.1  # and the other body does move


def test_wave_record_from_an_openfast_output():
    """The Wave1Elev channel of OpenFAST's own output is the same sea as the record it ran with."""
    from conftest import REFERENCE

    from orcawind.environment.waves import read_record

    t_out, eta_out = read_record(REFERENCE / "caseB_dev.csv.gz")
    t_rec, eta_rec = read_record(REFERENCE / "caseB_dev_wave.txt")
    n = min(len(t_out), len(t_rec))
    assert np.allclose(t_out[:n], t_rec[:n]) and n > 20000
    assert np.allclose(eta_out[:n], eta_rec[:n], atol=1e-5)


def wamit_damping() -> tuple[np.ndarray, np.ndarray]:
    """omega (rad/s) and B (n, 6, 6) of the deck's .1 file, read here from its text (ULEN 1: B = rho
    omega Bbar); the zero- and infinite-period rows carry no damping."""
    rows = [[float(x) for x in line.split()] for line in HYDRO.with_suffix(".1").read_text().splitlines()]
    rows = [r for r in rows if len(r) == 5 and r[0] > 0.0]
    omega = np.array(sorted({2 * np.pi / r[0] for r in rows}))
    b = np.zeros((len(omega), 6, 6))
    for period, i, j, _, damping in rows:
        w = 2 * np.pi / period
        b[np.argmin(np.abs(omega - w)), int(i) - 1, int(j) - 1] = RHO * w * damping
    return omega, b


@pytest.mark.parametrize("step", [0.2, 0.05])
def test_radiation_memory_returns_the_wamit_damping(step):
    """The host-step convolution of the radiation memory, driven by a velocity cos(omega t), returns the
    .1 file's B(omega) (linear between its frequencies) at omega = j pi / RdtnTMax, HydroDyn's kernel
    frequencies, to 1e-9 of the largest B: nothing at omega = 0, where a steady drift meets no
    radiation force, and the right B near the surge and pitch frequencies of the moored hull (0.046
    and 0.22 rad/s), where it is 1e-4 of its peak. A kernel cut at RdtnTMax from a finer cosine
    transform gave surge 5 kN s/m there, 100 times B, and a platform too damped in surge."""
    from orcawind_hydro_cummins.radiation import Convolution, markov_parameters, retardation_kernel

    omega, b = wamit_damping()
    tmax = 60.0  # the deck's RdtnTMax
    n = int(round(tmax / step))
    kernel = retardation_kernel(omega, b, step, n)
    tolerance = 1e-9 * np.abs(b).max()
    for dof in (0, 2, 4):
        for j in (0, 1, 4, 6, 20):
            w = j * np.pi / tmax
            memory = Convolution(markov_parameters(kernel, step))
            for k in range(n, 0, -1):  # the velocity at t = -n h .. -h, then the force at t = 0
                memory.push(np.cos(w * k * step) * np.eye(6)[dof])
            force = 0.5 * step * kernel[0][:, dof] + memory.past()
            expected = [np.interp(w, np.r_[0.0, omega], np.r_[0.0, b[:, i, dof]]) for i in range(6)]
            assert np.abs(force - expected).max() < tolerance, (dof, w, force, expected)


def test_state_space_radiation_follows_the_convolution(tmp_path):
    """The state-space realization of the radiation kernel moves the platform as the direct convolution
    does: a combined heave and pitch decay, within 2 % of the initial offsets; its misfit is reported."""
    from casebuild import cli, write_case

    case = platform_case(initial="[0, 0, 2.0, 0, 3.0, 0]", tmax=200.0)
    convolution = run_case(tmp_path, case)
    state_space = run_case(tmp_path, case.replace("[bodies.hydro]", '[bodies.hydro]\nradiation = "state-space"'))
    assert np.abs(state_space["PtfmHeave"] - convolution["PtfmHeave"]).max() < 0.02 * 2.0
    assert np.abs(state_space["PtfmPitch"] - convolution["PtfmPitch"]).max() < 0.02 * 3.0
    path = write_case(tmp_path, case.replace("[bodies.hydro]", '[bodies.hydro]\nradiation = "state-space"'))
    run = cli("run", str(path), "--tmax", "1", "--out", str(tmp_path / "ss.mcap"))
    assert run.returncode == 0, run.stderr
    note = next(line for line in run.stdout.splitlines() if "radiation state space" in line)
    misfit = float(note.split("misfit")[1].split("%")[0])
    assert 0 < misfit <= 3.0, note


def qtf_row(period_1: float, period_2: float, dof: int) -> complex:
    """The raw .12d entry (Re + i Im, nondimensional) for a period pair, read here from the file's text."""
    for line in HYDRO.with_suffix(".12d").read_text().splitlines():
        v = [float(x) for x in line.split()]
        if int(v[4]) == dof and v[2] == v[3] == 0.0:
            if abs(v[0] - period_1) < 1e-3 and abs(v[1] - period_2) < 1e-3:
                return complex(v[7], v[8])
            if abs(v[0] - period_2) < 1e-3 and abs(v[1] - period_1) < 1e-3:
                return complex(v[7], -v[8])
    raise LookupError((period_1, period_2, dof))


@pytest.mark.parametrize("grid", [0.1, 2 * np.pi / (0.1 * 600)], ids=["direct", "fft"])
def test_full_qtf_of_a_bichromatic_sea(grid):
    """Two waves a1 = 1 m at 0.5 rad/s and a2 = 0.7 m at 0.6 rad/s (WAMIT frequencies): the full-QTF surge
    force has the mean a1^2 T11 + a2^2 T22 and an oscillation at 0.1 rad/s of amplitude 2 a1 a2 |T12|,
    with T from the file's rows (rho g L scaling). Both the direct sums and the FFT comb."""
    from orcawind_hydro_cummins.excitation import WaveLoads

    from orcawind.environment.waves import WaveComponents
    from orcawind.io.wamit import read_qtf

    w = np.array([0.5, 0.6])
    a = np.array([1.0, 0.7])
    sea = WaveComponents(w, a, np.array([0.3, 1.1]))
    loads = WaveLoads(sea, None, "full", read_qtf(HYDRO.with_suffix(".12d"), RHO, G))
    count = int(round(2 * np.pi / 0.1 / grid))  # one difference period
    surge = loads.table(grid, count)[:, 1]
    t11, t22, t12 = (
        RHO * G * qtf_row(2 * np.pi / x, 2 * np.pi / y, 1) for x, y in ((0.5, 0.5), (0.6, 0.6), (0.6, 0.5))
    )
    mean = a[0] ** 2 * t11.real + a[1] ** 2 * t22.real
    amplitude = 2 * a[0] * a[1] * abs(t12)
    assert abs(surge.mean() / mean - 1) < 1e-3
    assert abs((surge.max() - surge.min()) / 2 / amplitude - 1) < 2e-3
    newman = WaveLoads(sea, None, "newman", read_qtf(HYDRO.with_suffix(".12d"), RHO, G)).table(grid, count)[:, 1]
    assert abs(newman.mean() / mean - 1) < 1e-3  # the same mean drift; Newman's oscillation is an approximation


def test_the_load_change_it_announces_is_that_of_its_loads(tmp_path):
    """`load_change(t0, t1)`, Newton's head start, is what the loads at one state change by from t0 to t1
    (an irregular sea, the radiation memory running): to rounding, and not nothing."""
    path = tmp_path / "case.toml"
    path.write_text(platform_case(waves='kind = "jonswap"\nhs = 4.0\ntp = 9.0\nseed = 3', tmax=60.0))
    sim = Simulation(load_case(path))
    try:
        sim.run(None, until=20.0)
        (hydro,) = [backend for _, backend in sim.body_backends]
        states = sim.states(sim.checkpoint_time)
        for t0 in (20.0, 20.1, 33.3):
            t1 = t0 + 0.2
            before, after = (hydro.trial_loads(t, states)["platform"] for t in (t0, t1))
            change = hydro.load_change(t0, t1)["platform"]
            scale = np.abs(before).max()
            np.testing.assert_allclose(change, after - before, rtol=0.0, atol=1e-12 * scale)
            assert np.abs(change[:3]).max() > 1e4  # N: a 4 m sea's excitation moves over 0.2 s
    finally:
        sim.finalize()


def test_a_host_step_too_long_for_the_wamit_frequencies_is_refused():
    """The kernel's frequency grid ends at pi / dt_global: a step beyond pi / (highest WAMIT frequency),
    0.628 s for this deck's 5 rad/s, would leave the damping above it out. A clear error instead, naming
    the key, the value and the longest step (HydroDyn refuses such an RdtnDT too)."""
    from orcawind.errors import CaseError

    case = load_case(Path(__file__).resolve().parents[1] / "examples" / "volturnus_decay" / "case.toml",
                     ["simulation.dt_global=0.8"])  # fmt: skip
    with pytest.raises(CaseError, match=r"simulation\.dt_global: 0\.8 s .* expected dt_global <= 0\.628 s"):
        Simulation(case)
