"""orcawind: floating offshore wind turbines, simulated platform-first.

case = orcawind.load_case("examples/iea15_fixed_steady/case.toml")
results = orcawind.simulate(case)
results["RtAeroFxh"]
"""

__version__ = "0.1.0"

from .case import load_case  # noqa: E402
from .coupling import Results, simulate  # noqa: E402
from .errors import OrcawindError  # noqa: E402

__all__ = ["load_case", "simulate", "Results", "OrcawindError", "__version__"]
