"""Peer codes the tests compare against, loaded as they are installed."""

from __future__ import annotations

import importlib.util
import sys
import types
from functools import cache
from importlib import metadata
from pathlib import Path

import numpy as np

PEER_INSTALL = "pip install --no-deps wisdem==4.2.9"


@cache
def ccblade():
    """WISDEM's CCBlade module (the code that wrote ROSCO's Cp_Ct_Cq tables).

    WISDEM's top-level package imports its whole optimisation stack; CCBlade itself needs only
    numpy, scipy and its compiled `_bem`, so it is loaded from the installed files alone.
    """
    try:
        root = Path(str(metadata.distribution("wisdem").locate_file("wisdem")))
    except metadata.PackageNotFoundError:
        raise RuntimeError(f"the CCBlade peer (WISDEM) is not installed: {PEER_INSTALL}") from None
    for name, path in (("wisdem", root), ("wisdem.ccblade", root / "ccblade")):
        if name not in sys.modules:
            pkg = types.ModuleType(name)
            pkg.__path__ = [str(path)]
            sys.modules[name] = pkg
    spec = importlib.util.spec_from_file_location("wisdem.ccblade.ccblade", root / "ccblade" / "ccblade.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def ccblade_rotor(model, shear_exponent: float = 0.2):
    """CCBlade set up as ROSCO's toolbox sets it up for the Cp_Ct_Cq tables (rosco/toolbox/turbine.py)."""
    cc = ccblade()
    afs = [cc.CCAirfoil(a.alpha_deg, [], a.cl, a.cd, a.cm) for a in model.airfoils]
    blade = model.blade
    return cc.CCBlade(
        blade[:, 0] + model.hub_radius,
        blade[:, 5],
        blade[:, 4],
        [afs[int(i) - 1] for i in blade[:, 6]],
        model.hub_radius,
        model.tip_radius,
        model.num_blades,
        rho=model.air_density,
        mu=model.kinematic_viscosity,
        precone=-model.precone_deg,
        tilt=-model.shaft_tilt_deg,
        yaw=0.0,
        shearExp=shear_exponent,
        hubHt=model.tower_base_height + model.tower_length + model.twr2shft,
        nSector=8,
    ), afs


def ccblade_polars(afs, step_deg: float = 0.25):
    """CCBlade's own (smoothed) polars sampled finely, to give libfast identical airfoil data."""
    from orcawind.io.turbine_model import Airfoil

    alpha = np.arange(-180.0, 180.0 + 1e-9, step_deg)
    a = np.radians(alpha)
    return [Airfoil(alpha, af.cl_spline.ev(a, 1e6), af.cd_spline.ev(a, 1e6), np.zeros_like(a)) for af in afs]
