// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanAutoChooser.h
 * @brief Auto's choice of algorithm (private to the core).
 */
#ifndef TetSpanAutoChooser_h
#define TetSpanAutoChooser_h

#include "TetSpanScene.h"
#include "TetSpanTypes.h"

#include <algorithm>
#include <cmath>

namespace tetspan
{

/**
 * Auto's rule. The benchmark's tables (Testing/Benchmarks/RESULTS.md) show Koyamada fastest on
 * most scenes, H-SBRC BBA on large images of coarse meshes (long spans) and Melting Cells on a
 * few, by margins that depend on the scene more than any static predictor captured. So Auto
 * measures: the first frames of a scene (same mesh, image size, sampling, threads) try the
 * candidates twice, in turn, and later frames use the one with the fastest frame (the renderer
 * then releases the others' caches). A candidate's first frame pays for its cold buffers
 * (Melting Cells' about 1.3x its later frames on the Combustor), which with one trial each let
 * a noisy machine keep a slower candidate for the whole scene. The images are the same whichever
 * is used.
 */
class AutoChooser
{
public:
  static constexpr int NumCandidates = 3;
  static constexpr Algorithm Candidates[NumCandidates] = { Algorithm::Koyamada,
    Algorithm::HSBRC_BBA, Algorithm::MeltingCells };
  static constexpr int ExploreFrames = 6;
  static constexpr int Explore[ExploreFrames] = { 0, 1, 2, 0, 1, 2 };

  /// The candidate (index) to render this frame with.
  int Choose(const Mesh* mesh, const Camera& camera, const RenderOptions& options)
  {
    const Key key{ mesh, camera.Width, camera.Height, camera.Perspective, options.Sampling,
      options.SampleDistance, options.NumberOfThreads };
    if (!(key == this->Scene))
    {
      *this = AutoChooser();
      this->Scene = key;
    }
    return this->Exploring() ? Explore[this->Explored] : this->Fastest();
  }

  /// Whether the scene's first frames are still trying the candidates.
  bool Exploring() const { return this->Explored < ExploreFrames; }

  /// The candidate with the fastest recorded frame.
  int Fastest() const
  {
    return static_cast<int>(std::min_element(this->Seconds, this->Seconds + NumCandidates) -
      this->Seconds);
  }

  /// A finished (not aborted) frame's time with candidate c.
  void Record(int c, double seconds)
  {
    this->Seconds[c] = std::min(this->Seconds[c], seconds);
    if (this->Explored < ExploreFrames && Explore[this->Explored] == c)
    {
      ++this->Explored;
    }
  }

private:
  struct Key
  {
    const Mesh* M = nullptr;
    int Width = 0, Height = 0;
    bool Perspective = false;
    SamplingMode Sampling = SamplingMode::MidPoint;
    double SampleDistance = 0.0;
    int Threads = 0;
    bool operator==(const Key& o) const
    {
      return M == o.M && Width == o.Width && Height == o.Height &&
        Perspective == o.Perspective && Sampling == o.Sampling &&
        SampleDistance == o.SampleDistance && Threads == o.Threads;
    }
  };
  Key Scene;
  int Explored = 0;
  double Seconds[NumCandidates] = { HUGE_VAL, HUGE_VAL, HUGE_VAL };
};

} // namespace tetspan

#endif
