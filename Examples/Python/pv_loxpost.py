# SPDX-License-Identifier: BSD-3-Clause
"""NASA LOX post (38x76x38 with IBlanking, 513,375 tets) with the TetSpan volume representation.

    xvfb-run -a pvpython Examples/Python/pv_loxpost.py [--algorithm SBRC] [--out loxpost.png]

PLOT3DReader -> Structured To Tetrahedra -> "TetSpan Volume" colored by velocity magnitude (its density is constant); writes a
screenshot and prints the mapper's statistics of the frame.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tetspan_pv_common as common  # noqa: E402

if __name__ == "__main__":
    common.render_dataset(__doc__.splitlines()[0], "loxpost", "loxpost.png", 0.8, globals())
