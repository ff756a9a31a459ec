"""libfast from other hosts: the C example builds and reproduces orcawind's run; the header compiles
as C89, C99 and C++."""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from casebuild import cli, rotor_case, run_case, write_case

ROOT = Path(__file__).resolve().parents[1]
HEADER = ROOT / "libfast" / "include" / "libfast.h"
MOTION = """
[bodies.motion]
amplitude = [2.0, 0, 0, 0, 2.0, 0]
period = [60.0, 0, 0, 0, 30.0, 0]
"""


def cmeel_prefix() -> str:
    return subprocess.run([sys.executable, "-m", "cmeel", "cmake"], capture_output=True, text=True).stdout.strip()


@pytest.fixture(scope="module")
def c_host(tmp_path_factory):
    build = tmp_path_factory.mktemp("c_host")
    configure = subprocess.run(
        [
            "cmake",
            "-S",
            str(ROOT / "examples" / "c_host"),
            "-B",
            str(build),
            f"-DCMAKE_PREFIX_PATH={cmeel_prefix()}",
            "-DCMAKE_BUILD_TYPE=Release",
        ],
        capture_output=True,
        text=True,
    )
    assert configure.returncode == 0, configure.stderr
    compiled = subprocess.run(["cmake", "--build", str(build), "-j", "2"], capture_output=True, text=True)
    assert compiled.returncode == 0, compiled.stdout + compiled.stderr
    assert "warning" not in compiled.stdout + compiled.stderr
    return build / "c_host"


def test_c_host_reproduces_orcawind(c_host, tmp_path):
    """The same turbine file, motion and wind through the C host and through orcawind: the same loads, to 1e-12."""
    case = write_case(tmp_path, rotor_case(8.0, MOTION, rpm=5.69, pitch=0.1, tmax=30.0))
    model = tmp_path / "iea15.turbine"
    assert cli("export-turbine", str(case), "-o", str(model)).returncode == 0
    done = subprocess.run(
        [str(c_host), str(model), str(tmp_path / "loads.csv"), "8.0", "5.69", "0.1", "30"],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    host = np.genfromtxt(tmp_path / "loads.csv", delimiter=",", names=True)
    ours = run_case(tmp_path, rotor_case(8.0, MOTION, rpm=5.69, pitch=0.1, tmax=30.0))
    assert np.allclose(host["Time"], ours["Time"])
    for name in ("AeroFxi", "AeroFzi", "AeroMyi", "RtAeroFxh"):
        scale = np.abs(ours[name]).max()
        assert np.allclose(host[name], ours[name], rtol=0, atol=1e-12 * scale), name


def test_c_host_reports_a_bad_model_file(c_host, tmp_path):
    bad = tmp_path / "bad.turbine"
    bad.write_text("orcawind-turbine 1\nnum_blades three\nend\n")
    done = subprocess.run([str(c_host), str(bad), str(tmp_path / "x.csv")], capture_output=True, text=True)
    assert done.returncode == 1 and "bad.turbine: turbine model: line 2: num_blades" in done.stderr


@pytest.mark.parametrize(
    "compiler, flags",
    [("gcc", ["-x", "c", "-std=c89"]), ("gcc", ["-x", "c", "-std=c99"]), ("g++", ["-x", "c++", "-std=c++11"])],
)
def test_header_compiles(tmp_path, compiler, flags):
    if shutil.which(compiler) is None:
        pytest.fail(f"{compiler} is needed to check the header")
    source = tmp_path / "use.c"
    source.write_text('#include "libfast.h"\nint use(void) { return lf_output_count(0) + LF_KIN_SIZE; }\n')
    done = subprocess.run(
        [
            compiler,
            *flags,
            "-Wall",
            "-Wextra",
            "-pedantic",
            "-Werror",
            "-fsyntax-only",
            f"-I{HEADER.parent}",
            str(source),
        ],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
