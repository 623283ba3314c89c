// Per-vertex principal frames on triangle meshes, with normals oriented consistently
// (outward on closed meshes).
#pragma once
#include <vector>

#include "differential_point.h"
#include "triangle_mesh.h"

namespace dp {

// What orient_outward does with an open group: flip it when clearly inside out, or keep the
// winding its largest patch has (a tile of a model, mesh_tiles.h, where a piece of a closed
// surface is open and its volume says nothing).
enum class OpenGroups { kFlipInsideOut, kKeepWinding };

// Orients faces consistently per connected component, outward where the component is
// closed (positive signed volume), and updates face and vertex normals.
void orient_outward(TriMesh& mesh, OpenGroups open = OpenGroups::kFlipInsideOut);

// The frame of unit normal n, unit tangent t1 of normal curvature k1 and n × t1 of k2:
// ordered so that |ku| >= |kv| and v = n × u. Umbilics (|k1 − k2| <= 1e-6·max|k| + flat):
// u is the tangent-plane projection of the x, y or z axis that projects longest (SPEC §4).
// Shared by both estimators (principal_frame_from_curvatures.cpp).
PrincipalFrame principal_frame_from_curvatures(const Vec3& n, const Vec3& t1, double k1, double k2,
                                               double flat);

// Taubin 1995: the symmetric tensor from one-ring normal curvatures (the paper's method).
std::vector<PrincipalFrame> taubin_curvature(const TriMesh& mesh);

// The default: a local quadric fitted to a vertex's neighbourhood in its tangent frame.
std::vector<PrincipalFrame> quadric_curvature(const TriMesh& mesh);

}  // namespace dp
