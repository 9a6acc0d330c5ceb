"""Runs the plain-VTK Python example and checks what it wrote: the wrapped modules import in
Debian's python3, the mapper renders (intersections counted) and the image is not empty."""
import json
import os
import subprocess
import sys

from vtkmodules.vtkIOImage import vtkPNGReader


def main():
    example, out = sys.argv[1], sys.argv[2]
    result = subprocess.run([sys.executable, example, "--out", out, "--size", "200"],
                            capture_output=True, text=True)
    print(result.stdout, result.stderr)
    if result.returncode != 0:
        return 1
    stats = json.loads(result.stdout.strip().splitlines()[-1])
    reader = vtkPNGReader()
    reader.SetFileName(out)
    reader.Update()
    scalars = reader.GetOutput().GetPointData().GetScalars()
    lit = sum(1 for i in range(scalars.GetNumberOfTuples()) if max(scalars.GetTuple(i)[:3]) > 10)
    print("lit pixels:", lit, "intersections:", stats["Intersections"])
    ok = stats["Intersections"] > 1000 and lit > 2000 and stats["AlgorithmUsed"] == "Koyamada"
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
