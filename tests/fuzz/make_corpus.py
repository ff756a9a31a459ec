"""Seed corpus for fuzz_model.py: a small valid model (two airfoils, few nodes) and a few variants."""

import sys
from pathlib import Path

SMALL = """orcawind-turbine 1
name small
num_blades 3
tip_radius 10.0
hub_radius 1.0
precone_deg -2.0
shaft_tilt_deg -5.0
overhang -2.0
twr2shft 1.0
tower_length 20.0
tower_nodes 2
0.0 1.0 0.5
20.0 0.8 0.5
tower_potential 1
dbemt_mode 2
blade_nodes 3
0.0 0.0 0.0 0.0 10.0 1.0 1
4.5 0.0 0.0 0.0 5.0 0.8 2
9.0 -0.1 0.0 -1.0 1.0 0.4 2
airfoils 2
airfoil 3
-180.0 0.0 0.5 0.0
0.0 0.0 0.5 0.0
180.0 0.0 0.5 0.0
airfoil 4
-180.0 0.0 0.02 0.0
0.0 0.4 0.01 -0.05
15.0 1.4 0.03 -0.08
180.0 0.0 0.02 0.0
end
"""

if __name__ == "__main__":
    folder = Path(sys.argv[1])
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "small.turbine").write_text(SMALL)
    (folder / "truncated.turbine").write_text(SMALL[: len(SMALL) // 2])
    (folder / "header.turbine").write_text("orcawind-turbine 1\nend\n")
