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
