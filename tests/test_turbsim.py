"""TurbSim full-field files: the reference box caseB_dev.bts (TurbSim, IEC Kaimal, 12 m/s at 150 m,
TI 18 %, power-law shear 0.14), a write-read round trip, and damaged files."""

import numpy as np
import pytest
from conftest import REFERENCE

from orcawind.environment.turbsim import FullField, read_bts, write_bts
from orcawind.errors import OrcawindError

BOX = REFERENCE / "caseB_dev.bts"


@pytest.fixture(scope="module")
def box() -> FullField:
    return read_bts(BOX)


def test_reference_box_reads_as_turbsim_made_it(box):
    """The README's grid (27 x 27 over 260 m, 0.05 s, 1260 s); at the hub 12 m/s and TI 18 %; the IEC
    ratios of the v and w standard deviations (0.8, 0.5); the 0.14 power-law mean profile."""
    assert box.velocity.shape == (25034, 27, 27, 3) and box.dt == pytest.approx(0.05)
    assert box.y[[0, -1]].tolist() == [-130.0, 130.0] and box.z[[0, -1]].tolist() == [20.0, 280.0]
    hub = box.velocity[:, np.argmin(abs(box.z - 150.0)), np.argmin(abs(box.y))]
    assert abs(hub[:, 0].mean() / 12.0 - 1) < 0.005
    assert abs(hub[:, 0].std() / hub[:, 0].mean() - 0.18) < 0.01
    assert abs(hub[:, 1].std() / hub[:, 0].std() - 0.8) < 0.05
    assert abs(hub[:, 2].std() / hub[:, 0].std() - 0.5) < 0.05
    profile = box.velocity[:, :, :, 0].mean(axis=(0, 2))
    assert np.abs(profile / (12.0 * (box.z / 150.0) ** 0.14) - 1).max() < 0.005


def test_write_read_round_trip(tmp_path, box):
    part = FullField(box.dt, box.y, box.z, box.velocity[:400].copy(), 12.0, 150.0, True, box.tower[:400].copy(), "x")
    write_bts(tmp_path / "part.bts", part)
    again = read_bts(tmp_path / "part.bts")
    span = part.velocity.max(axis=(0, 1, 2)) - part.velocity.min(axis=(0, 1, 2))
    assert np.all(np.abs(again.velocity - part.velocity).max(axis=(0, 1, 2)) <= span / 64000 * 1.01)
    assert again.description == "x" and again.tower.shape == part.tower.shape and again.y.tolist() == box.y.tolist()


def test_damaged_files_are_refused(tmp_path):
    data = BOX.read_bytes()
    (tmp_path / "short.bts").write_bytes(data[: len(data) // 2])
    (tmp_path / "tiny.bts").write_bytes(data[:20])
    (tmp_path / "other.bts").write_bytes(b"\x05\x00" + data[2:])
    for name, expected in (("short", "expected"), ("tiny", "too short"), ("other", "format id 5")):
        with pytest.raises(OrcawindError) as error:
            read_bts(tmp_path / f"{name}.bts")
        assert expected in str(error.value) and name in str(error.value)


def test_kaimal_box_has_the_iec_spectra_and_coherence(tmp_path):
    """A generated box (9 x 9 over 240 m, 0.1 s, 1200 s): v and w carry exactly the Kaimal variance of
    the record's frequency comb (their phases alone are random), u on average over 40 boxes within 3 %;
    sigma_v / sigma_u and sigma_w / sigma_u follow; the mean profile is the power law; the u co-coherence
    of neighbouring points follows IEC's exponential model at low frequencies; and the box survives
    a .bts round trip. The same seed gives the same box."""
    from orcawind.environment.kaimal import SIGMA_RATIOS, iec_coherence, kaimal_box, kaimal_spectrum

    speed, hub, ti = 12.0, 150.0, 0.18
    box = kaimal_box(speed, hub, ti, 0.14, grid=(9, 9), size=(240.0, 240.0), dt=0.1, duration=1200.0, seed=3)
    f = np.fft.rfftfreq(12000, 0.1)[1:]
    expected = [np.sum(kaimal_spectrum(f, r * ti * speed, length * 42.0, speed)) * f[0]
                for r, length in zip(SIGMA_RATIOS, (8.1, 2.7, 0.66))]  # fmt: skip
    fluctuation = box.velocity - box.velocity.mean(axis=0)
    variance = fluctuation.var(axis=0)  # (nz, ny, 3)
    assert np.allclose(variance[..., 1], expected[1], rtol=1e-4) and np.allclose(
        variance[..., 2], expected[2], rtol=1e-4
    )
    u_variance = []  # u's variance is random (the Cholesky mixes the phases): its mean over 40 boxes
    for seed in range(40):
        small = kaimal_box(speed, hub, ti, 0.14, grid=(3, 3), size=(240.0, 240.0), dt=0.1, duration=1200.0, seed=seed)
        u_variance.append(small.velocity[..., 0].var(axis=0).mean())
    assert abs(np.mean(u_variance) / expected[0] - 1) < 0.03  # the mean's own scatter: 0.8 %
    profile = box.velocity[..., 0].mean(axis=(0, 2))
    assert np.allclose(profile, speed * (box.z / hub) ** 0.14, rtol=1e-5)
    segments = 1200  # 120 s
    spectra = np.fft.rfft(fluctuation[:, :, :, 0].reshape(10, segments, 9, 9), axis=1)  # (segment, f, z, y)
    band = np.fft.rfftfreq(segments, 0.1)
    cross = (spectra[..., 1:] * np.conj(spectra[..., :-1])).mean(axis=(0, 2, 3)).real  # neighbours 30 m apart
    auto = (np.abs(spectra) ** 2).mean(axis=(0, 2, 3))
    for frequency in (0.01, 0.02, 0.04):
        k = np.argmin(abs(band - frequency))
        assert abs(cross[k] / auto[k] - iec_coherence(band[k], 30.0, speed, hub)) < 0.1
    write_bts(tmp_path / "kaimal.bts", box)
    assert np.abs(read_bts(tmp_path / "kaimal.bts").velocity - box.velocity).max() < 0.01
    again = kaimal_box(speed, hub, ti, 0.14, grid=(9, 9), size=(240.0, 240.0), dt=0.1, duration=1200.0, seed=3)
    assert np.array_equal(again.velocity, box.velocity)


def test_kaimal_from_the_command_line(tmp_path):
    from casebuild import cli

    out = tmp_path / "box.bts"
    run = cli("kaimal", "--speed", "8", "--hub-height", "150", "--ti", "12", "--grid", "5", "5", "--duration", "60",
              "--seed", "4", "-o", str(out))  # fmt: skip
    assert run.returncode == 0, run.stderr
    box = read_bts(out)
    assert box.velocity.shape == (1200, 5, 5, 3) and box.mean_speed == 8.0 and "seed 4" in box.description
    bad = cli("kaimal", "--speed", "8", "--hub-height", "20", "--ti", "12", "-o", str(out))
    assert bad.returncode == 2 and "grid reaches" in bad.stderr and "Traceback" not in bad.stderr
