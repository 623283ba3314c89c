// The tiled mesh front end (mesh_tiles.h, issue 14): a mesh built tile by tile, never whole,
// gives every DP the curvature the whole mesh gives its vertex (the margin holds the fit's
// rings, even on an irregular mesh), faces outward whatever the file's winding on a closed
// surface, faces an open one as orient_outward faces the whole, and counts the soup's repairs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "analytic_meshes.h"
#include "build_pipeline.h"
#include "mesh_curvature.h"
#include "mesh_reader.h"
#include "mesh_text.h"

namespace dp {
namespace {

BuildOptions tiled_options(double tile_size) {
  BuildOptions options;
  options.eps = 0.1;
  options.delta = 0.2;
  options.levels = 3;
  options.tile_size = tile_size;
  return options;
}

// The OBJ with every face's winding reversed.
std::string reversed_obj(const TriMesh& mesh) {
  const std::string text = obj_text(mesh);
  std::string out;
  size_t at = 0;
  while (at < text.size()) {
    const size_t end = text.find('\n', at);
    std::string line = text.substr(at, end - at);
    if (line.rfind("f ", 0) == 0) {
      std::istringstream in(line.substr(2));
      int a, b, c;
      in >> a >> b >> c;
      line = "f " + std::to_string(a) + ' ' + std::to_string(c) + ' ' + std::to_string(b);
    }
    out += line + '\n';
    at = end + 1;
  }
  return out;
}

TEST(MeshTiles, CurvatureIsTheWholeMeshsAtEveryDp) {
  const analytic::AnalyticMesh torus = analytic::torus(1.0, 0.4, 12000, true, 5);
  const std::string bytes = obj_text(torus.mesh);
  const BuildResult r = build_differential_points(bytes, "torus.obj", tiled_options(0.6));
  ASSERT_GE(r.steps.at(0).tiles.tiles, 8u) << "the tile grid must cut the model";

  MeshReadReport report;
  TriMesh whole = read_mesh(bytes, "torus.obj", &report);
  orient_outward(whole);
  const std::vector<PrincipalFrame> frames = quadric_curvature(whole);
  for (const DpLevel& level : r.levels)
    for (const DifferentialPoint& d : level.dps) {
      const PrincipalFrame& f = frames.at(size_t(d.src.i));
      ASSERT_NEAR(d.frame.ku, f.ku, 1e-9 * std::max(1.0, std::abs(f.ku))) << "vertex " << d.src.i;
      ASSERT_NEAR(d.frame.kv, f.kv, 1e-9 * std::max(1.0, std::abs(f.kv))) << "vertex " << d.src.i;
      ASSERT_GT(d.frame.n.dot(f.n), 1.0 - 1e-9) << "vertex " << d.src.i;
    }
}

TEST(MeshTiles, AClosedSurfaceFacesOutwardWhateverItsWinding) {
  const analytic::AnalyticMesh torus = analytic::torus(1.0, 0.4, 12000, true, 5);
  for (const bool reverse : {false, true}) {
    SCOPED_TRACE(reverse ? "inside out" : "as made");
    const std::string bytes = reverse ? reversed_obj(torus.mesh) : obj_text(torus.mesh);
    const BuildResult r = build_differential_points(bytes, "torus.obj", tiled_options(0.6));
    ASSERT_GE(r.steps.at(0).tiles.tiles, 8u);
    for (const DifferentialPoint& d : r.levels[0].dps) {
      // Outward on the torus: away from the tube's core circle.
      const Vec3 core = Vec3(d.x.x(), d.x.y(), 0.0).normalized();
      ASSERT_GT(d.frame.n.dot(d.x - core), 0.0) << "vertex " << d.src.i;
      // ku, kv are signed along n: the outer equator curves away from the outward normal.
      ASSERT_NEAR(d.frame.n.dot(d.frame.u.cross(d.frame.v)), 1.0, 1e-9);
    }
  }
}

TEST(MeshTiles, AnOpenSurfaceFacesAsTheWholeMeshWould) {
  // A cylinder's side, open at both ends: as made it faces out and keeps its winding;
  // reversed it is clearly inside out, and orient_outward turns it (both ways, the tiles
  // agree with the whole mesh, though no tile holds the whole tube).
  const analytic::AnalyticMesh tube = analytic::cylinder(1.0, 2.0, 12000, true, 3);
  for (const bool reverse : {false, true}) {
    SCOPED_TRACE(reverse ? "reversed" : "as made");
    const std::string bytes = reverse ? reversed_obj(tube.mesh) : obj_text(tube.mesh);
    MeshReadReport report;
    TriMesh whole = read_mesh(bytes, "tube.obj", &report);
    orient_outward(whole);
    const BuildResult r = build_differential_points(bytes, "tube.obj", tiled_options(0.5));
    ASSERT_GE(r.steps.at(0).tiles.tiles, 4u);
    for (const DifferentialPoint& d : r.levels[0].dps) {
      const auto& n = whole.normal(TriMesh::VertexHandle(d.src.i));
      ASSERT_GT(d.frame.n.dot(Vec3(n[0], n[1], n[2])), 0.0) << "vertex " << d.src.i;
    }
  }
}

TEST(MeshTiles, RepairsAreCountedOnceAcrossTiles) {
  const analytic::AnalyticMesh torus = analytic::torus(1.0, 0.4, 12000, false, 1);
  std::string bytes = obj_text(torus.mesh);
  // Three faces repeated and one vertex that no face uses.
  const size_t first_face = bytes.find("\nf ") + 1;
  size_t end = first_face;
  for (int k = 0; k < 3; ++k) end = bytes.find('\n', end) + 1;
  bytes += bytes.substr(first_face, end - first_face);
  bytes += "v 5 5 5\n";
  const BuildResult r = build_differential_points(bytes, "torus.obj", tiled_options(0.6));
  ASSERT_GE(r.steps.at(0).tiles.tiles, 8u);
  EXPECT_EQ(r.mesh_report.duplicate_faces, 3u);
  EXPECT_EQ(r.mesh_report.isolated_vertices, 1u);
  EXPECT_EQ(r.mesh_report.vertices, torus.mesh.n_vertices());
  EXPECT_EQ(r.mesh_report.faces, torus.mesh.n_faces());
  EXPECT_EQ(r.mesh_report.nonmanifold_faces, 0u);
}

}  // namespace
}  // namespace dp
