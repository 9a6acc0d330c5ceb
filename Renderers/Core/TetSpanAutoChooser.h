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
 * then releases the caches of those no remembered scene chose). A candidate's first frame pays
 * for its cold buffers (Melting Cells' about 1.3x its later frames on the Combustor), which with
 * one trial each let a noisy machine keep a slower candidate for the whole scene. The images are
 * the same whichever is used.
 */
class AutoChooser
{
public:
  static constexpr int NumCandidates = 3;
  static constexpr Algorithm Candidates[NumCandidates] = { Algorithm::Koyamada,
    Algorithm::HSBRC_BBA, Algorithm::MeltingCells };
  static constexpr int ExploreFrames = 6;
  static constexpr int Explore[ExploreFrames] = { 0, 1, 2, 0, 1, 2 };
  /// Scenes whose trials and choice are remembered: the interactive frames' smaller images
  /// (vtkTetSpanVolumeMapper::ChooseImageSampleDistance) and the still frames' are two scenes
  /// that alternate, and each would start its trials again if only one were kept.
  static constexpr int RememberedScenes = 4;

  /// The candidate (index) to render this frame with; the frame's scene becomes the current
  /// one (a new scene takes the place of the one used longest ago).
  int Choose(const Mesh* mesh, const Camera& camera, const RenderOptions& options)
  {
    const Key key{ mesh, camera.Width, camera.Height, camera.Perspective, options.Sampling,
      options.SampleDistance, options.NumberOfThreads };
    int found = -1, oldest = 0;
    for (int k = 0; k < RememberedScenes; ++k)
    {
      if (this->Scenes[k].InUse() && this->Scenes[k].Scene == key)
      {
        found = k;
      }
      if (this->Scenes[k].LastUse < this->Scenes[oldest].LastUse)
      {
        oldest = k;
      }
    }
    if (found < 0)
    {
      found = oldest;
      this->Scenes[found] = SceneState();
      this->Scenes[found].Scene = key;
    }
    this->Current = found;
    this->Scenes[found].LastUse = ++this->Clock;
    return this->Exploring() ? Explore[this->Scenes[found].Explored] : this->Fastest();
  }

  /// Whether the current scene's first frames are still trying the candidates.
  bool Exploring() const { return this->Scenes[this->Current].Explored < ExploreFrames; }

  /// The candidate with the current scene's fastest recorded frame.
  int Fastest() const { return this->Scenes[this->Current].Fastest(); }

  /// Whether a remembered scene that has finished its trials renders with candidate c.
  bool Chosen(int c) const
  {
    for (const SceneState& s : this->Scenes)
    {
      if (s.InUse() && s.Explored >= ExploreFrames && s.Fastest() == c)
      {
        return true;
      }
    }
    return false;
  }

  /// A finished (not aborted) frame's time with candidate c, in the current scene.
  void Record(int c, double seconds)
  {
    SceneState& s = this->Scenes[this->Current];
    s.Seconds[c] = std::min(s.Seconds[c], seconds);
    if (s.Explored < ExploreFrames && Explore[s.Explored] == c)
    {
      ++s.Explored;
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
  struct SceneState
  {
    Key Scene;
    int64_t LastUse = 0; // the Clock of its last frame; 0: no scene yet
    int Explored = 0;
    double Seconds[NumCandidates] = { HUGE_VAL, HUGE_VAL, HUGE_VAL };
    bool InUse() const { return this->LastUse > 0; }
    int Fastest() const
    {
      return static_cast<int>(std::min_element(this->Seconds, this->Seconds + NumCandidates) -
        this->Seconds);
    }
  };
  SceneState Scenes[RememberedScenes];
  int Current = 0;
  int64_t Clock = 0;
};

} // namespace tetspan

#endif
