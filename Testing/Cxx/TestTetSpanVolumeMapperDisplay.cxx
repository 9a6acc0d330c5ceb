// SPDX-License-Identifier: BSD-3-Clause
// What the window shows is the mapper's image. The Blunt Fin at the thesis's view (45, 45, 45),
// 300x300, Exact:
// - full resolution on black: every framebuffer byte equals the mapper's float image rounded to
//   8 bits (PackTextureRGBA8), pixel for pixel (VTK's vtkRayCastImageDisplayHelper blends
//   neighbouring texels there: up to 22 levels apart on this dataset at 600x600);
// - full resolution on white: the premultiplied blend c + (1 - alpha) exactly, within one level
//   of the framebuffer's own rounding;
// - a reduced image (ImageSampleDistance 2, 150x150 rays) magnified over the viewport: each
//   pixel is the bilinear interpolation of the texels at its centre with texel edges on pixel
//   edges, within one level; the same check with VTK's helper's mapping must fail (a control).
// The volume covers a good part of the window, so the checks are not made on background alone.
#include "TetSpanRenderTestScenes.h"
#include "TetSpanTestUtilities.h"
#include "TetSpanTypes.h"
#include "TetSpanVTKBridge.h"
#include "vtkTetSpanVolumeMapper.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace tetspan_testing;

namespace
{
/// The mapper's last image as the 8-bit texture it draws.
std::vector<unsigned char> Texture(vtkTetSpanVolumeMapper* mapper, int size[2])
{
  vtkNew<vtkFloatArray> rgba;
  mapper->GetLastImage(rgba);
  const int* inUse = mapper->GetImageInUseSize();
  tetspan::Image image;
  image.Width = inUse[0];
  image.Height = inUse[1];
  image.RGBA.assign(rgba->GetPointer(0), rgba->GetPointer(0) + rgba->GetNumberOfValues());
  std::vector<unsigned char> texture;
  tetspan::bridge::PackTextureRGBA8(image, texture, size);
  return texture;
}

int Byte(vtkImageData* img, int x, int y, int c)
{
  auto* px = vtkUnsignedCharArray::SafeDownCast(img->GetPointData()->GetScalars());
  const int* dims = img->GetDimensions();
  return px->GetValue((static_cast<vtkIdType>(y) * dims[0] + x) * px->GetNumberOfComponents() + c);
}
}

int TestTetSpanVolumeMapperDisplay(int argc, char* argv[])
{
  double range[2];
  auto grid = LoadTetDataset(argc, argv, "bluntfin", range);
  TETSPAN_CHECK(grid != nullptr);
  if (!grid)
  {
    return tetspan_test::TestResult("TestTetSpanVolumeMapperDisplay");
  }
  const int size = 300;
  vtkNew<vtkTetSpanVolumeMapper> mapper;
  mapper->SetInputData(grid);
  mapper->SetSamplingModeToExact();
  mapper->AutoAdjustSampleDistancesOff();
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(MakeTestProperty(range, grid->GetLength()));
  vtkNew<vtkRenderer> ren;
  ren->AddVolume(volume);
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(size, size);
  win->AddRenderer(ren);
  SetThesisCamera(ren, grid->GetBounds(), 45, 45, 45);

  // Full resolution, black and white backgrounds.
  for (int white = 0; white < 2; ++white)
  {
    ren->SetBackground(white, white, white);
    auto shot = Grab(win);
    int tsize[2];
    const std::vector<unsigned char> tex = Texture(mapper, tsize);
    TETSPAN_CHECK(tsize[0] == size && tsize[1] == size);
    if (tsize[0] != size || tsize[1] != size)
    {
      continue;
    }
    int worst = 0;
    long covered = 0, off = 0;
    for (int y = 0; y < size; ++y)
    {
      for (int x = 0; x < size; ++x)
      {
        const unsigned char* t = &tex[4 * (static_cast<size_t>(y) * size + x)];
        covered += t[3] > 0 ? 1 : 0;
        for (int c = 0; c < 3; ++c)
        {
          const int expected = white ? std::min(255, t[c] + 255 - t[3]) : t[c];
          const int d = std::abs(Byte(shot, x, y, c) - expected);
          worst = std::max(worst, d);
          off += d > 0 ? 1 : 0;
        }
      }
    }
    std::printf("full resolution on %s: %ld of %d pixels covered, largest difference from the "
                "rounded image %d levels, %ld channels differ\n",
      white ? "white" : "black", covered, size * size, worst, off);
    TETSPAN_CHECK(covered > size * size / 10);
    TETSPAN_CHECK(worst <= (white ? 1 : 0));
  }

  // A reduced image magnified over the viewport.
  ren->SetBackground(0, 0, 0);
  mapper->SetImageSampleDistance(2.0f);
  auto shot = Grab(win);
  int tsize[2];
  const std::vector<unsigned char> tex = Texture(mapper, tsize);
  TETSPAN_CHECK(tsize[0] == size / 2 && tsize[1] == size / 2);
  if (tsize[0] == size / 2 && tsize[1] == size / 2)
  {
    const int w = tsize[0];
    auto texel = [&](int i, int j, int c) {
      i = std::min(std::max(i, 0), w - 1);
      j = std::min(std::max(j, 0), w - 1);
      return static_cast<int>(tex[4 * (static_cast<size_t>(j) * w + i) + c]);
    };
    // Bilinear interpolation of the 8-bit texels at each pixel centre, in texel units (texel
    // k's centre at k + 1/2, clamped at the edges); 2x magnification puts every centre at a
    // quarter texel, weights the rasterizer represents exactly.
    auto bilinear = [&](double u, double v, int c) {
      const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
      const double fu = u - i, fv = v - j;
      return (1 - fv) * ((1 - fu) * texel(i, j, c) + fu * texel(i + 1, j, c)) +
        fv * ((1 - fu) * texel(i, j + 1, c) + fu * texel(i + 1, j + 1, c));
    };
    // Negative control: the same check against vtkRayCastImageDisplayHelper's mapping (texel
    // centres 1/2 .. w - 1/2 across the viewport) must fail, or the check proves nothing.
    double worst = 0.0, worstVTK = 0.0;
    long off = 0;
    for (int y = 0; y < size; ++y)
    {
      for (int x = 0; x < size; ++x)
      {
        const double u = (x + 0.5) * w / size - 0.5, v = (y + 0.5) * w / size - 0.5;
        const double uVTK = (x + 0.5) * (w - 1) / size, vVTK = (y + 0.5) * (w - 1) / size;
        for (int c = 0; c < 3; ++c)
        {
          const int b = Byte(shot, x, y, c);
          const double d = std::fabs(b - bilinear(u, v, c));
          worst = std::max(worst, d);
          worstVTK = std::max(worstVTK, std::fabs(b - bilinear(uVTK, vVTK, c)));
          off += d > 1.0 ? 1 : 0;
        }
      }
    }
    std::printf("magnified %dx%d -> %dx%d: largest difference from bilinear interpolation of the "
                "texels %.2f levels (%ld channels more than one level off); from VTK's helper's "
                "mapping %.2f levels\n",
      w, w, size, size, worst, off, worstVTK);
    TETSPAN_CHECK(worst <= 1.0);
    TETSPAN_CHECK(worstVTK > 2.0);
  }
  return tetspan_test::TestResult("TestTetSpanVolumeMapperDisplay");
}
