# SPDX-License-Identifier: BSD-3-Clause
"""pvpython test: ParaView's PLOT3D reader -> TetSpan's Structured To Tetrahedra -> "TetSpan
Volume" (Exact) against VTK's exact integrator on the same tets, in the same view.

The Blunt Fin (Testing/Data/bluntfin*.bin) is read by PLOT3DReader and split by the
StructuredToTetrahedra filter proxy, coloured by Density with a linear-RGB colour map whose
opacity nodes are its colour nodes (so that vtkUnstructuredGridLinearRayIntegrator, which is
exact between colour nodes, is exact too). The same display is rendered as "TetSpan Volume"
(rays through pixel corners, VTKPixelConvention, as VTK casts them) and as ParaView's "Volume"
with the "Bunyk ray cast" mapper given a vtkUnstructuredGridLinearRayIntegrator, at three views,
on black and on white.

VTK's mapper keeps no float image, and its screenshot is its 8-bit image (truncated) resampled by
vtkRayCastImageDisplayHelper (texel centres stretched across the viewport, linear filtering). So
TetSpan's float image (vtkTetSpanVolumeMapper::GetLastImage) goes through that same resampling
here (vtk_helper_resample) and is compared with VTK's screenshot: PSNR >= 60 dB, each channel's
error being its distance to the values VTK's byte can stand for (truncation, and a level of the
rasterizer's filter weights). TetSpan's own screenshot must be its float image rounded to 8
bits, exactly on black and within a level on white: "TetSpan Volume" shows its image unfiltered.

    pvpython --force-offscreen-rendering TestPVTetSpanPLOT3D.py --plugin <TetSpan.so>
        --data Testing/Data --temp <dir>
"""
import os

import numpy as np

from paraview.simple import *  # noqa: F401,F403
from tetspan_pvtest import (bluntfin_reader, check, finish,  # noqa: E402
                            import_wrapped_modules, parse_args)

args = parse_args(__doc__, lambda parser: parser.add_argument(
    "--size", type=int, default=200, help="view width and height"))
import_wrapped_modules(args)
from vtkmodules.vtkCommonCore import vtkFloatArray  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402
from vtkmodules.vtkRenderingVolume import vtkUnstructuredGridLinearRayIntegrator  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

NAME = "TestPVTetSpanPLOT3D"
MINIMUM_PSNR = 60.0  # measured: 70.2 dB at the least (view (20,30) on black)
SIZE = [args.size, args.size]
# (elevation, azimuth) of the camera about the data's centre. VTK's Bunyk iterator computes its
# face crossings in single precision and loses a ray here and there where it meets an edge (a
# pixel far darker than its neighbours, e.g. at (35,45) and (50,20): 54-59 dB, where TetSpan's
# pixels follow their neighbours); these views have no such pixel in VTK's image.
VIEWS = [(0.0, 0.0), (20.0, 30.0), (-30.0, 60.0)]


def read_png(path):
    """RGB of a PNG as floats in [0, 1], rows from the bottom (VTK's image order)."""
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    a = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)
    return a[:, :, :3].astype(np.float64) / 255.0


def vtk_helper_resample(img):
    """What vtkRayCastImageDisplayHelper shows of an h x w image drawn over h x w pixels: texel
    centres 1/2 .. n - 1/2 stretched across the n pixels and filtered linearly, so pixel x shows
    the image at x' = (x + 1/2)(n - 1)/n (texel k at k)."""
    def axis(n):
        u = (np.arange(n) + 0.5) * (n - 1) / n
        i = np.minimum(np.floor(u).astype(int), n - 2)
        return i, u - i
    (iy, fy), (ix, fx) = axis(img.shape[0]), axis(img.shape[1])
    rows = img[iy] * (1 - fy)[:, None, None] + img[iy + 1] * fy[:, None, None]
    return rows[:, ix] * (1 - fx)[None, :, None] + rows[:, ix + 1] * fx[None, :, None]


def over_background(rgba, white):
    """Premultiplied RGBA over a black or white background: RGB."""
    return rgba[:, :, :3] + (1.0 - rgba[:, :, 3:]) * white


def psnr(floats, shot, white):
    """PSNR of TetSpan's float image, resampled as VTK's helper does, against VTK's screenshot.
    In levels, VTK's byte b of a float value e lies in [e - 1, e] (truncation) on black, and
    within a level of e on white (colour and alpha each truncated); the filter weights add a
    level either way. Each channel's error is its distance to that interval."""
    e = over_background(vtk_helper_resample(floats), white) * 255.0
    b = shot * 255.0
    if white:
        levels = np.maximum(0.0, np.abs(b - e) - 2.0)
    else:
        levels = np.maximum(0.0, np.maximum((e - 2.0) - b, b - (e + 1.0)))
    rmse = float(np.sqrt(np.mean((levels / 255.0) ** 2)))
    return (float("inf") if rmse == 0 else 20.0 * np.log10(1.0 / rmse)), rmse


def rounded_display_error(floats, shot, white):
    """Largest difference, in levels, between TetSpan's screenshot and its float image rounded to
    8 bits (as the mapper packs it) and blended over the background."""
    levels = np.floor(np.clip(floats, 0.0, 1.0) * 255.0 + 0.5)
    expected = np.minimum(255.0, levels[:, :, :3] + (255.0 - levels[:, :, 3:]) * white)
    return float(np.max(np.abs(np.round(shot * 255.0) - expected)))


LoadPlugin(args.plugin, ns=globals())
os.makedirs(args.temp, exist_ok=True)

reader = bluntfin_reader(args.data)
tets = StructuredToTetrahedra(Input=reader)
tets.UpdatePipeline()
info = tets.GetDataInformation()
check(info.GetNumberOfCells() > 0, "Structured To Tetrahedra gives %d tets" %
      info.GetNumberOfCells())
lo, hi = tets.PointData["Density"].GetRange()
bounds = info.GetBounds()
diagonal = float(np.sqrt(sum((bounds[2 * i + 1] - bounds[2 * i]) ** 2 for i in range(3))))

view = CreateView("RenderView")
view.ViewSize = SIZE
view.OrientationAxesVisibility = 0
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.CameraParallelProjection = 1

disp = Show(tets, view)
disp.SetRepresentationType("TetSpan Volume")
ColorBy(disp, ("POINTS", "Density"))
# MakeTestProperty's map (TetSpanRenderTestScenes.cxx): 5 colour nodes, opacity at the same nodes.
xs = [lo + f * (hi - lo) for f in (0.0, 0.25, 0.5, 0.75, 1.0)]
rgb = [(0.1, 0.2, 0.9), (0.3, 0.7, 1.0), (1.0, 1.0, 1.0), (1.0, 0.6, 0.2), (0.9, 0.1, 0.1)]
alpha = [0.0, 0.4, 0.15, 0.7, 1.0]
lut = GetColorTransferFunction("Density")
lut.ColorSpace = "RGB"
lut.Discretize = 0  # the continuous map, which both mappers integrate
lut.AutomaticRescaleRangeMode = "Never"
lut.RGBPoints = [v for x, c in zip(xs, rgb) for v in (x,) + c]
pwf = GetOpacityTransferFunction("Density")
pwf.AllowDuplicateScalars = 1
pwf.Points = [v for x, a in zip(xs, alpha) for v in (x, a, 0.5, 0.0)]
# TetSpan's unit distance is its own property; the built-in Volume representation has another.
disp.TetSpanScalarOpacityUnitDistance = diagonal / 8.0
disp.ScalarOpacityUnitDistance = diagonal / 8.0
disp.TetSpanSamplingMode = "Exact"
if hasattr(disp, "TetSpanAutoAdjustSampleDistances"):
    disp.TetSpanAutoAdjustSampleDistances = 0

tetspan_rep = disp.GetClientSideObject().GetActiveRepresentation()
mapper = tetspan_rep.GetTetSpanMapper()
mapper.VTKPixelConventionOn()  # VTK's rays: through pixel corners


def set_view(elevation, azimuth):
    """Parallel camera looking at the data's centre from (elevation, azimuth) degrees."""
    centre = [0.5 * (bounds[2 * i] + bounds[2 * i + 1]) for i in range(3)]
    el, az = np.radians(elevation), np.radians(azimuth)
    direction = [np.cos(el) * np.sin(az), np.sin(el), np.cos(el) * np.cos(az)]
    view.CameraFocalPoint = centre
    view.CameraPosition = [c + 4.0 * diagonal * d for c, d in zip(centre, direction)]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraParallelScale = 0.51 * diagonal


def render_tetspan(png):
    disp.SetRepresentationType("TetSpan Volume")
    Render(view)
    SaveScreenshot(png, view, ImageResolution=SIZE, TransparentBackground=0)
    rgba = vtkFloatArray()
    mapper.GetLastImage(rgba)
    w, h = mapper.GetImageInUseSize()
    return vtk_to_numpy(rgba).reshape(h, w, 4).astype(np.float64)


def render_vtk(png):
    disp.SetRepresentationType("Volume")
    disp.SelectMapper = "Bunyk ray cast"
    Render(view)  # creates the mapper with ParaView's settings first
    bunyk = disp.GetClientSideObject().GetActiveRepresentation().GetActiveVolumeMapper()
    check(bunyk.GetClassName() == "vtkUnstructuredGridVolumeRayCastMapper",
          "ParaView's Bunyk mapper (%s)" % bunyk.GetClassName(), quiet=True)
    if not isinstance(bunyk.GetRayIntegrator(), vtkUnstructuredGridLinearRayIntegrator):
        bunyk.SetRayIntegrator(vtkUnstructuredGridLinearRayIntegrator())
    bunyk.AutoAdjustSampleDistancesOff()
    bunyk.SetImageSampleDistance(1.0)
    Render(view)
    SaveScreenshot(png, view, ImageResolution=SIZE, TransparentBackground=0)


worst = float("inf")
for elevation, azimuth in VIEWS:
    for white in (0, 1):
        view.Background = [white, white, white]
        set_view(elevation, azimuth)
        stem = os.path.join(args.temp, "%s_%g_%g_%s" % (NAME, elevation, azimuth,
                                                        "white" if white else "black"))
        floats = render_tetspan(stem + "_tetspan.png")
        stats_ok = mapper.GetLastNumberOfIntersections() > 0
        render_vtk(stem + "_vtk.png")
        a, b = read_png(stem + "_tetspan.png"), read_png(stem + "_vtk.png")
        what = "view (%g,%g) on %s" % (elevation, azimuth, "white" if white else "black")
        colour, alpha = floats[:, :, :3], floats[:, :, 3:]
        check(floats.shape[:2] == a.shape[:2] and bool(np.all(np.isfinite(floats))) and
              bool(np.all(colour >= 0.0)) and bool(np.all(colour <= alpha + 1e-5)) and
              bool(np.all(alpha <= 1.0 + 1e-6)) and float(np.max(alpha)) > 0.0,
              "%s: float image %dx%d, premultiplied (max alpha %.3f)" % (
                  what, floats.shape[1], floats.shape[0], float(np.max(alpha))))
        if floats.shape[:2] != a.shape[:2]:
            continue
        p, rmse = psnr(floats, b, white)
        covered = float(np.mean(alpha > 0.5 / 255.0))
        check(stats_ok, "%s: TetSpan rendered (%d intersections)" % (
            what, mapper.GetLastNumberOfIntersections()))
        check(covered > 0.05, "%s: the volume covers %.0f%% of the view" % (what, 100 * covered))
        check(p >= MINIMUM_PSNR, "%s: against VTK's screenshot, PSNR %.2f dB (RMSE %.5f) "
              ">= %.0f dB" % (what, p, rmse, MINIMUM_PSNR))
        worst = min(worst, p)
        shown = rounded_display_error(floats, a, white)
        check(shown <= white, "%s: TetSpan's screenshot is its image rounded (largest "
              "difference %g levels)" % (what, shown))
print("lowest PSNR against VTK's exact integrator: %.2f dB (at least %.0f required)"
      % (worst, MINIMUM_PSNR))
finish(NAME)
