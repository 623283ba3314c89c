// Hole-freeness without rendering: which true surface samples no DP rectangle covers.
#pragma once
#include <functional>
#include <memory>
#include <vector>

#include "differential_point.h"
#include "mesh_soup.h"
#include "nurbs_surface.h"
#include "triangle_mesh.h"

namespace dp {

struct OrientedPoint {
  Vec3 x;
  Vec3 n;          // unit, oriented like the DPs' normals
  double r = 0.0;  // radius of the piece of surface the sample stands for (fit_extents)
};

// How far off a DP's tangent plane a covered sample may lie, as a fraction of max(a, b).
// The eps bound keeps S_p within eps/|k| = (eps/s)·a of τ_p along an axis (≈ 0.1·a at
// eps = 0.02), about twice that at a corner; 0.5 leaves room for estimated curvature on
// meshes, yet stays far below the 2/|k| ≫ a to the other side of a thin part.
inline constexpr double kCoverageDepth = 0.5;

// Indices of the samples that no DP covers. A DP p covers a sample y when y's orthogonal
// projection onto τ_p falls inside the full rectangle r_p, |(y − x_p)·n_p| <=
// depth·max(a, b), and the sample's normal faces the same side (n_y·n_p > 0).
bool covers(const DifferentialPoint& p, const OrientedPoint& y, double depth = kCoverageDepth);

// The squared distance from a DP centre beyond which no DP of `dps` covers a sample.
double cover_radius_sq(const std::vector<DifferentialPoint>& dps, double depth = kCoverageDepth);

// Which samples to keep as they are made: all where empty (a tile's uncovered borders,
// tiled_step.h, which are all a stitch needs to hold).
using SampleFilter = std::function<bool(const OrientedPoint&)>;

// Whether some DP of `dps` covers a sample: a k-d tree over their centres, built once, for
// samples tested one at a time. Keeps a reference to `dps`.
class CoverTest {
 public:
  explicit CoverTest(const std::vector<DifferentialPoint>& dps, double depth = kCoverageDepth);
  ~CoverTest();
  bool covered(const OrientedPoint& y) const;

 private:
  struct Index;
  const std::vector<DifferentialPoint>& dps_;
  double depth_, radius_sq_;
  std::unique_ptr<Index> index_;
};

std::vector<size_t> uncovered_samples(const std::vector<DifferentialPoint>& dps,
                                      const std::vector<OrientedPoint>& samples,
                                      double depth = kCoverageDepth);

// per_side × per_side samples per patch at the cell centres u0 + (k + ½)/per_side·(u1 − u0)
// (likewise v), so they fall between the grid samples of a build; exact points, normals
// Su × Sv normalised as sample_patches orients them, and r a first-order bound on the
// distance to the cell's corners, ½·(|Su|·Δu + |Sv|·Δv), however skewed the cell.
// Degenerate points are skipped, and those `keep` refuses.
std::vector<OrientedPoint> dense_patch_samples(const std::vector<NurbsSurface>& patches,
                                               int per_side, const SampleFilter& keep = {});

// Which way a mesh sample faces. kWinding: its triangle's normal from the winding.
// kUnfolded: the same, except on a triangle folded back against its own vertices (its
// winding normal opposes the normals of two or all three of them, as orient_outward sets
// them): there the vertex normals interpolated at the sample. Such a face is a pleat of a
// scan, a sheet that doubles back under the outer one, and no outward-facing DP takes its
// samples by winding. The bunny has two such faces (4 samples uncovered by winding), suzanne
// two (the same count either way); spot, fandisk and Igea none.
enum class SampleSide { kWinding, kUnfolded };

// Per triangle: the centroid and the three points halfway from it to the edge midpoints.
// Zero-area triangles are skipped, and samples `keep` refuses. Reads the mesh's vertex normals.
std::vector<OrientedPoint> dense_mesh_samples(const TriMesh& mesh, SampleSide side = SampleSide::kUnfolded,
                                              const SampleFilter& keep = {});

// dense_mesh_samples' samples of a soup's triangles, facing by their winding (SampleSide::
// kWinding), reversed where `flip`: for models built in tiles, which have no mesh of the whole.
std::vector<OrientedPoint> dense_soup_samples(const MeshSoup& soup, bool flip, const SampleFilter& keep);

// Each triangle cut into k² triangles on its barycentric grid; per small triangle its
// centroid, the triangle's normal, and r the distance to its farthest corner (fit_extents'
// pieces). Zero-area triangles are skipped.
std::vector<OrientedPoint> mesh_pieces(const TriMesh& mesh, int k);

}  // namespace dp
