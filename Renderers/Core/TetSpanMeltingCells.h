// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanMeltingCells.h
 * @brief The Melting Cells renderer (thesis 3.5), private to the core: its outline.
 *
 * Reached through Renderer::Render with Algorithm::MeltingCells (the frame algorithm made by
 * CreateMeltingCellsAlgorithm); its settings are RenderOptions::MeltingCells, its counters part
 * of RenderStatistics (ViewBuilds, ImageBuilds, Stalls, ForcedCells, WalkedPixels, ...).
 *
 * Summary of the implementation (TetSpanMeltingCells.cxx):
 * - the Screen (every front boundary face scan-converted, per-pixel lists sorted by depth) is the
 *   one of the ray casters (BandScreen), flattened over the whole image;
 * - InDegree(c) = internal dependencies (front internal faces, exact fixed-point orientation,
 *   edge-on faces give none) + external ones (one per ray segment that is not its pixel's first,
 *   released when the previous segment leaves the volume), counted per screen tile over the cells
 *   whose pixel bounding box contains a pixel centre of the tile;
 * - a cell is processed by scan-converting its back faces with the fill rule of TetSpanRaster.h
 *   (the reversed vertex order of a clockwise face is counter-clockwise), so a pixel is covered by
 *   exactly the back face that Koyamada's exit test would choose, and the per-pixel sequence of
 *   (depth, scalar) pairs and integrations is Koyamada's (the exits from the face's plane, equal
 *   to Koyamada's interpolation up to rounding);
 * - a visibility cycle shows up as an empty queue with unprocessed cells: the strongly connected
 *   components of the remaining dependency graph are counted (CellsInCycles), one cell of a
 *   source component is forced (the pixels it covers that have not reached it yet are walked up
 *   to it with Koyamada's exit test) and melting resumes; pixels left active at the end are walked
 *   to completion, so the image is always Koyamada's;
 * - a tile whose rays have all ended (early ray termination) stops: its cells left are skipped
 *   (SkippedOpaqueCells), and a cycle among them is neither broken nor counted; so does a tile
 *   whose rays still going on are fewer than 1/32 of its cells left, after walking those rays to
 *   their end with Koyamada's walk (the cells behind early-terminated rays cost queue and
 *   dependency work that a walk does not);
 * - MidPoint frames step a back face's pixels four at a time (AVX2, where the CPU has it), with
 *   the scalar steps' operations in the same order: the image is the same to the bit;
 * - tiles (row bands) are independent (own pixels, own in-degrees, own queue) and run in
 *   parallel; the image does not depend on the tiling or the number of threads;
 * - MeltingCellsOptions::SortedExternalCells selects the memory variant of thesis 3.6.2:
 *   no Screen and no external dependencies; each pixel holds one entry (ZDepth, SValue, Sample)
 *   and, between segments, the first front boundary face still waiting over it. A front external
 *   cell of in-degree 0 is admitted from the tile's SortedExternalCells only where it is that
 *   face on every pixel it covers (repeated passes, the entries recomputed once per layer of
 *   boundary faces), its front faces start the segments, then it melts as usual. So every pixel
 *   gets the Screen's segments in the Screen's order; where that order cannot be reached (cyclic
 *   overlaps of boundary cells, pixels held by a cycle) the frame falls back to the ray lists
 *   (RenderStatistics::SecFallbacks).
 */
#ifndef TetSpanMeltingCells_h
#define TetSpanMeltingCells_h


#endif
