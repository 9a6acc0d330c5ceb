// SPDX-License-Identifier: BSD-3-Clause
// H-SBRC's cost model fitted on the running machine (thesis Eqs. 10-11).
#include "TetSpanRenderer.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tetspan
{

HybridCost CalibrateHybridCost(Renderer& renderer, const Camera& camera,
  const TransferFunction& tf, const RenderOptions& options, std::string* report)
{
  HybridCost cost;
  RenderOptions opt = options;
  opt.NumberOfThreads = 1;
  opt.Dissect = true;
  opt.Progress = nullptr;
  double deltaSum = 0, kappaSum = 0;
  int deltaN = 0, kappaN = 0;
  // Normal equations of y = Lambda x1 + Mu x2.
  double s11 = 0, s12 = 0, s22 = 0, s1y = 0, s2y = 0;
  std::ostringstream log;
  for (const double scale : { 0.5, 1.0, 1.5, 2.0 })
  {
    Camera cam = camera;
    cam.Width = std::max(8, static_cast<int>(camera.Width * scale));
    cam.Height = std::max(8, static_cast<int>(camera.Height * scale));
    cam.Fx *= double(cam.Width) / camera.Width;
    cam.Fy *= double(cam.Height) / camera.Height;
    cam.Cx *= double(cam.Width) / camera.Width;
    cam.Cy *= double(cam.Height) / camera.Height;
    Image img;
    RenderStatistics k, s;
    std::string error;
    opt.Method = Algorithm::Koyamada;
    if (!renderer.Render(cam, tf, opt, img, k, &error) || k.Intersections == 0)
    {
      continue;
    }
    opt.Method = Algorithm::SBRC;
    if (!renderer.Render(cam, tf, opt, img, s, &error) || s.CellsActivated == 0)
    {
      continue;
    }
    const double delta = 1e9 * k.TimeIntersection / (2.0 * k.Intersections);
    const double kappa = 1e9 * s.TimeCellActivation / s.CellsActivated;
    const double y = 1e9 * (s.TimeSpanCreation + s.TimeSpanLookup);
    const double x1 = double(s.Intersections), x2 = double(s.SpansCreated);
    deltaSum += delta;
    ++deltaN;
    kappaSum += kappa;
    ++kappaN;
    s11 += x1 * x1;
    s12 += x1 * x2;
    s22 += x2 * x2;
    s1y += x1 * y;
    s2y += x2 * y;
    log << cam.Width << "x" << cam.Height << ": delta " << delta << " ns, kappa " << kappa
        << " ns, T_SC+T_I' " << y * 1e-6 << " ms over I " << x1 << ", H " << x2 << "\n";
  }
  if (deltaN > 0)
  {
    cost.Delta = deltaSum / deltaN;
    cost.Kappa = kappaSum / kappaN;
    const double det = s11 * s22 - s12 * s12;
    if (std::fabs(det) > 1e-12 * s11 * s22 && deltaN >= 2)
    {
      cost.Lambda = std::max(0.0, (s1y * s22 - s2y * s12) / det);
      cost.Mu = std::max(0.0, (s2y * s11 - s1y * s12) / det);
    }
  }
  log << "fit: delta " << cost.Delta << " kappa " << cost.Kappa << " lambda " << cost.Lambda
      << " mu " << cost.Mu << " (ns)\n";
  if (report)
  {
    *report += log.str();
  }
  return cost;
}

} // namespace tetspan
