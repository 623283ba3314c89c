// The reference view's geometry: the surface the DPs are built from, as the GPU takes it.
// Meshes: the repaired, outward-oriented mesh with the normals every mesh stage reads
// (orient_outward: angle-weighted vertex normals). Patches: each tessellated on a
// kReferenceGrid × kReferenceGrid lattice of its domain, with the exact unit normals of
// sample_patches (Su × Sv, the limit from inside where it vanishes).
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "nurbs_surface.h"
#include "triangle_mesh.h"

namespace dp {

// Samples per patch side: 48 segments, fine enough that the teapot's silhouette shows no
// facets at 800×600, independent of the build's grid.
constexpr int kReferenceGrid = 49;

struct ReferenceGeometry {
  std::vector<float> positions;  // x, y, z per vertex
  std::vector<float> normals;    // unit, per vertex
  std::vector<uint32_t> indices; // three vertices per triangle
  bool double_sided = false;     // patches: their orientation is their own, not outward
};

// Reads mesh.normal(v): call after orient_outward.
ReferenceGeometry mesh_reference_geometry(const TriMesh& mesh);

// Grid vertex (i, j) at u_i, v_j as in sample_patches; cell (i, j) → two triangles with the
// Su × Sv side in front.
ReferenceGeometry patch_reference_geometry(const std::vector<NurbsSurface>& patches, int grid = kReferenceGrid);

// Reads a model file (the formats of build_differential_points) into its reference
// geometry alone, without building DPs. Throws InputError.
ReferenceGeometry read_reference_geometry(std::string_view bytes, const std::string& name);

}  // namespace dp
