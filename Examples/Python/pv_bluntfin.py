# SPDX-License-Identifier: BSD-3-Clause
"""NASA Blunt Fin (40x32x32 curvilinear, 187,395 tets) with the TetSpan volume representation.

    xvfb-run -a pvpython Examples/Python/pv_bluntfin.py [--algorithm SBRC] [--out bluntfin.png]

PLOT3DReader -> Structured To Tetrahedra -> "TetSpan Volume" colored by Density; writes a
screenshot and prints the mapper's statistics of the frame.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tetspan_pv_common as common  # noqa: E402

if __name__ == "__main__":
    common.render_dataset(__doc__.splitlines()[0], "bluntfin", "bluntfin.png", 0.18, globals())
