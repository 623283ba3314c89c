// The first steps of a big mesh's hierarchy, built tile by tile from its soup (issue 14:
// memory bounded by a tile, not by the model): no mesh of the whole model is ever made, and
// the many DPs of the first steps never exist all at once. Tile t takes the faces whose three
// corners lie within `ring + margin` of its cube (dp_tiles.h), makes their mesh
// (mesh_from_repaired_soup), orients it, estimates curvature on it, sizes the DPs of the
// vertices within `ring` of the cube (or its own, tile_of), simplifies them with the one-ring
// (simplify_mesh, step 0), then runs steps 1 … steps − 1 on what it kept (grow_rectangles,
// simplify_level: build_hierarchy's steps). The ring is the sum of the steps' tile_ring, so
// what a tile's border cut off cannot reach the DPs of its own cube through the steps;
// stitch_tiles then joins the tiles at the last step. `margin` is room for the curvature
// fit's rings (up to 4) around a ring vertex, so every DP a tile sizes sees the
// neighbourhood it would see in the whole mesh.
//
// Orientation: a tile keeps the winding of the soup on pieces cut open by its borders
// (OpenGroups::kKeepWinding) and turns closed parts it holds whole outward, as orient_outward
// does. Whether the model as a whole is inside out is decided once, from every tile's faces:
// closed when no tile finds a border edge of the model, then by the signed volume about the
// model's area centroid (the rule of orient_outward); `flip` then says to reverse every
// normal, and the DPs come out reversed already.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "dp_tiles.h"
#include "mesh_soup.h"
#include "tiled_step.h"

namespace dp {

struct MeshTileOptions {
  double eps = 0.02;
  double delta = 0.0;   // step 0's delta; step j's is delta · 2^j
  int steps = 1;        // steps built inside the tiles
  double shrink = 0.0;  // the simplification's (kSimplifyShrink)
  bool taubin = false;  // the curvature estimator: Taubin 1995, else the quadric fit
  int workers = 1;
};

struct MeshTileFacts {
  TiledStepFacts step;               // the stitch, at the last step
  std::vector<size_t> own_per_step;  // DPs kept per step, each counted by the tile holding it
  std::vector<double> ms_per_step;   // per step, summed over the tiles (CPU time, not wall)
  size_t nonmanifold_faces = 0;      // faces on copies of their vertices, counted by the tile holding their centroid
  size_t largest_tile_faces = 0;
  bool flip = false;                 // the model was inside out: every DP is reversed, and so must its samples be
};

// The ring the tiles are built with: the sum of tile_ring over the steps.
double mesh_tile_ring(double delta, int steps);

// The last step's DPs from a repaired soup (repair_soup), ids its vertex indices, ascending;
// `checks` gives the dense samples to mend seams with (dense_soup_samples, unflipped: the
// stitch runs before the orientation of the whole is known). progress(tiles done, tiles).
TileKept mesh_first_steps(const MeshSoup& soup, const TileGrid& grid, double margin, const MeshTileOptions& options,
                          const CheckSamples& checks, const std::function<void(size_t done, size_t total)>& progress,
                          MeshTileFacts& facts, const BeforeUnion& before_union = {});

}  // namespace dp
