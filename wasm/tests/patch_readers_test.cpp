#include "patch_readers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "input_error.h"
#include "parametric_sampling.h"
#include "test_files.h"

namespace dp {
namespace {

Vec3 normal_at(const NurbsSurface& s, double u, double v) {
  return principal_frame(nurbs_derivatives(s, u, v)).n;
}

// Throws InputError and the message holds every fragment.
template <class Read>
void expect_error(Read read, std::string_view text, std::vector<std::string> fragments) {
  try {
    read(text, "bad.file");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
    for (const std::string& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << msg << "\n  lacks: " << f;
  }
}

TEST(PatchReaderBpt, TeapotHas32BicubicPatchesInFileOrder) {
  const std::vector<NurbsSurface> patches = read_bpt(read_test_model("teapot.bpt"), "teapot.bpt");
  ASSERT_EQ(patches.size(), 32u);
  for (const NurbsSurface& s : patches) {
    EXPECT_EQ(s.degree_u, 3);
    EXPECT_EQ(s.degree_v, 3);
    EXPECT_EQ(s.count_u, 4);
    EXPECT_EQ(s.count_v, 4);
    EXPECT_EQ(s.knots_u, (std::vector<double>{0, 0, 0, 0, 1, 1, 1, 1}));
    EXPECT_EQ(s.knots_v, s.knots_u);
    for (const Eigen::Vector4d& c : s.control) EXPECT_EQ(c.w(), 1.0);
  }
  // A row of the file runs along u; the rows follow one another along v.
  const NurbsSurface& rim = patches[0];
  EXPECT_EQ(rim.control[0], Eigen::Vector4d(1.4, 0, 2.4, 1));
  EXPECT_EQ(rim.control[3], Eigen::Vector4d(0, -1.4, 2.4, 1));
  EXPECT_EQ(rim.control[4], Eigen::Vector4d(1.3375, 0, 2.53125, 1));
  EXPECT_EQ(rim.control[15], Eigen::Vector4d(0, -1.5, 2.4, 1));
}

TEST(PatchReaderBpt, NonSquareDegreesMapRowsToV) {
  // du = 1: 2 rows of dv + 1 = 3 points.
  const auto p = read_bpt("1\n1 2\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 1\n", "p.bpt");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].degree_u, 2);
  EXPECT_EQ(p[0].degree_v, 1);
  EXPECT_EQ(p[0].count_u, 3);
  EXPECT_EQ(p[0].count_v, 2);
  EXPECT_LT((nurbs_derivatives(p[0], 1, 0).S - Vec3(2, 0, 0)).norm(), 1e-15);
  EXPECT_LT((nurbs_derivatives(p[0], 0, 1).S - Vec3(0, 1, 0)).norm(), 1e-15);
}

// Every component of the teapot faces out: the body, rim and bottom (patches 0–11, 28–31)
// away from the z axis or down, the knob and lid (20–27) up, the handle (12–15) and spout (16–19)
// away from their own tubes, seen at the points farthest along ±y.
TEST(PatchReaderBpt, TeapotNormalsPointOutward) {
  const std::vector<NurbsSurface> patches = read_bpt(read_test_model("teapot.bpt"), "teapot.bpt");
  for (int k = 4; k < 12; ++k) {  // body
    for (double u : {0.2, 0.5, 0.8})
      for (double v : {0.1, 0.5, 0.9}) {
        const Vec3 x = nurbs_derivatives(patches[k], u, v).S;
        const Vec3 radial = Vec3(x.x(), x.y(), 0).normalized();
        EXPECT_GT(normal_at(patches[k], u, v).dot(radial), 0.5) << "body patch " << k;
      }
  }
  for (int k = 0; k < 4; ++k) {  // rim: its outer face at v = 1 looks away from the axis
    const Vec3 x = nurbs_derivatives(patches[k], 0.5, 1).S;
    EXPECT_GT(normal_at(patches[k], 0.5, 1).dot(Vec3(x.x(), x.y(), 0).normalized()), 0.9) << k;
  }
  for (int k = 20; k < 24; ++k) {  // knob: its top faces up, its bulb away from the axis
    EXPECT_GT(normal_at(patches[k], 0.5, 0.2).z(), 0.5) << "knob patch " << k;
    const Vec3 x = nurbs_derivatives(patches[k], 0.5, 0.5).S;
    EXPECT_GT(normal_at(patches[k], 0.5, 0.5).dot(Vec3(x.x(), x.y(), 0).normalized()), 0.5) << k;
  }
  for (int k = 24; k < 28; ++k)  // lid
    for (double v : {0.3, 0.7}) EXPECT_GT(normal_at(patches[k], 0.5, v).z(), 0.2) << "lid patch " << k;
  for (int k = 28; k < 32; ++k)  // bottom
    EXPECT_LT(normal_at(patches[k], 0.5, 0.5).z(), -0.9) << "bottom patch " << k;
  for (int first : {12, 16}) {  // handle, spout: four patches each, two per side of y = 0
    for (double side : {1.0, -1.0}) {
      double best = -1e9;
      Vec3 n_best;
      for (int k = first; k < first + 4; ++k)
        for (int i = 0; i <= 20; ++i)
          for (int j = 0; j <= 20; ++j) {
            const SurfaceDerivatives d = nurbs_derivatives(patches[k], i / 20.0, j / 20.0);
            if (side * d.S.y() > best) {
              best = side * d.S.y();
              n_best = principal_frame(d).n;
            }
          }
      EXPECT_GT(side * n_best.y(), 0.9) << "patches " << first << "+ at their extreme in y " << side;
    }
  }
}

// Where two patches share a whole edge, their normals agree in sign along it: the
// orientation is consistent across the patch network, not only where checked above.
TEST(PatchReaderBpt, TeapotOrientationIsConsistentAcrossSharedEdges) {
  const std::vector<NurbsSurface> patches = read_bpt(read_test_model("teapot.bpt"), "teapot.bpt");
  const int grid = 9;
  const auto samples = sample_patches(patches, grid);
  std::map<std::pair<int, int>, std::vector<std::pair<Vec3, Vec3>>> shared;  // normals per patch pair
  for (size_t a = 0; a < samples.size(); ++a)
    for (size_t b = a + 1; b < samples.size(); ++b)
      if (samples[a].src.patch != samples[b].src.patch && (samples[a].x - samples[b].x).norm() < 1e-9)
        shared[{samples[a].src.patch, samples[b].src.patch}].emplace_back(samples[a].frame.n, samples[b].frame.n);
  int edges = 0;
  for (const auto& [pair, normals] : shared) {
    if (normals.size() < size_t(grid)) continue;  // a corner or a touching point, not an edge
    ++edges;
    for (const auto& [na, nb] : normals) EXPECT_GT(na.dot(nb), 0.5) << pair.first << " / " << pair.second;
  }
  EXPECT_GE(edges, 40);  // 12 rim/body/bottom rows + 12 round them + lid, handle and spout seams
}

TEST(PatchReaderBpt, MalformedFilesAreInputErrors) {
  const std::string point = "0 0 0\n";
  std::string bicubic = "3 3\n";
  for (int i = 0; i < 16; ++i) bicubic += point;
  auto read = [](std::string_view t, const std::string& n) { return read_bpt(t, n); };
  expect_error(read, "", {"bad.file", "empty"});
  expect_error(read, "  \n\n", {"empty"});
  expect_error(read, "teapot\n", {"bad.file:1", "patch count", "not an integer"});
  expect_error(read, "0\n", {"patch count", "out of range"});
  expect_error(read, "-4\n", {"patch count", "out of range"});
  expect_error(read, "1000000000000\n" + bicubic, {"patch count", "out of range"});
  expect_error(read, "1e12\n" + bicubic, {"patch count", "not an integer"});
  expect_error(read, "2\n" + bicubic, {"ends after 1 of 2 patches"});
  expect_error(read, "1\n3 x\n", {"bad.file:2", "degree dv", "not an integer"});
  expect_error(read, "1\n0 3\n", {"degree du", "out of range"});
  expect_error(read, "1\n3 1000000\n", {"degree dv", "out of range"});
  expect_error(read, "1\n3 3\n0 0 0\n1 1 1\n", {"truncated"});
  expect_error(read, "1\n" + bicubic.substr(0, bicubic.size() - 2) + "x\n", {"bad.file:18", "'x'", "not a number"});
  std::string with_nan = bicubic;
  with_nan.replace(with_nan.find("0 0 0"), 5, "0 nan 0");
  expect_error(read, "1\n" + with_nan, {"bad.file:3", "not finite"});
  std::string with_inf = bicubic;
  with_inf.replace(with_inf.rfind("0 0 0"), 5, "0 0 -inf");
  expect_error(read, "1\n" + with_inf, {"not finite"});
  expect_error(read, "1\n" + bicubic + "3 3\n", {"unexpected text", "patch count"});
  EXPECT_EQ(read_bpt("1\n" + bicubic + "\n\n", "ok.bpt").size(), 1u);
}

TEST(PatchReaderObj, DetectsFreeformStatements) {
  EXPECT_TRUE(obj_has_freeform("v 0 0 0\ncstype bspline\n"));
  EXPECT_TRUE(obj_has_freeform("  cstype rat bspline\n"));
  EXPECT_FALSE(obj_has_freeform("v 0 0 0\nf 1 2 3\n# cstype bspline\n"));
  EXPECT_FALSE(obj_has_freeform("v 0 0 0\nvt 0 0\n"));
  EXPECT_FALSE(obj_has_freeform(""));
}

// A quarter cylinder of radius 1, height 2, as a rational quadratic × linear B-spline.
// Control points are Cartesian with the weight as fourth value.
const char* kQuarterCylinder = R"(# quarter cylinder
mtllib scene.mtl
o part
v 1 0 0
v 1 1 0 0.7071067811865476
v 0 1 0
v 1 0 2
v 1 1 2 0.7071067811865476
v 0 1 2
vt 0 0
vn 0 0 1
g patch
usemtl steel
s 1
cstype rat bspline
deg 2 1
surf 0 1 0 1 1/1/1 2/1 3 \
  -3 -2//1 -1
parm u 0 0 0 1 1 1
parm v 0 0 1 1
trim 0 1 1
end
f 1 2 3
)";

TEST(PatchReaderObj, ReadsARationalBspline) {
  ASSERT_TRUE(obj_has_freeform(kQuarterCylinder));
  const auto surfaces = read_obj_freeform(kQuarterCylinder, "quarter.obj");
  ASSERT_EQ(surfaces.size(), 1u);
  const NurbsSurface& s = surfaces[0];
  EXPECT_EQ(s.degree_u, 2);
  EXPECT_EQ(s.degree_v, 1);
  EXPECT_EQ(s.count_u, 3);
  EXPECT_EQ(s.count_v, 2);
  EXPECT_EQ(s.control[4], Eigen::Vector4d(1, 1, 2, 0.7071067811865476));
  for (double u : {0.0, 0.3, 0.5, 0.9, 1.0}) {
    const SurfaceDerivatives d = nurbs_derivatives(s, u, 0.25);
    EXPECT_NEAR(std::hypot(d.S.x(), d.S.y()), 1, 1e-15) << "the weights make it a circle";
    EXPECT_NEAR(d.S.z(), 0.5, 1e-15);
    const PrincipalFrame f = principal_frame(d);
    EXPECT_NEAR(std::abs(f.ku), 1, 1e-12);
  }
}

TEST(PatchReaderObj, NonRationalIgnoresWeightsAndBezierSegmentsBecomeKnots) {
  // Two cubic Bézier segments in u (7 points), one linear in v; weights ignored.
  std::string text = "cstype bezier\ndeg 3 1\n";
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 7; ++i)
      text += "v " + std::to_string(i) + " " + std::to_string(j) + " " + std::to_string(i % 3) + " 5\n";
  text += "surf 0 2 0 1";
  for (int k = 1; k <= 14; ++k) text += " " + std::to_string(k);
  text += "\nparm u 0 1 2\nparm v 0 1\nend\n";
  // A second surface, referencing the same points backwards.
  text += "cstype bspline\ndeg 1 1\nsurf 0 1 0 1 -14 -13 -7 -6\nparm u 0 0 1 1\nparm v 0 0 1 1\nend\n";
  const auto surfaces = read_obj_freeform(text, "segments.obj");
  ASSERT_EQ(surfaces.size(), 2u);
  const NurbsSurface& s = surfaces[0];
  EXPECT_EQ(s.knots_u, (std::vector<double>{0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2}));
  EXPECT_EQ(s.knots_v, (std::vector<double>{0, 0, 1, 1}));
  EXPECT_EQ(s.count_u, 7);
  for (const Eigen::Vector4d& c : s.control) EXPECT_EQ(c.w(), 1.0);
  // The segments join at control point 4 (index 3), the end of the first Bézier segment.
  EXPECT_LT((nurbs_derivatives(s, 1, 0).S - Vec3(3, 0, 0)).norm(), 1e-14);
  EXPECT_LT((nurbs_derivatives(s, 2, 1).S - Vec3(6, 1, 0)).norm(), 1e-14);
  EXPECT_EQ(surfaces[1].control[0], Eigen::Vector4d(0, 0, 0, 1));
  EXPECT_EQ(surfaces[1].control[3], Eigen::Vector4d(1, 1, 1, 1));
}

TEST(PatchReaderObj, MalformedFilesAreInputErrors) {
  auto read = [](std::string_view t, const std::string& n) { return read_obj_freeform(t, n); };
  const std::string verts = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";                    // lines 1-4
  const std::string head = verts + "cstype bspline\ndeg 1 1\n";                         // lines 5-6
  const std::string parms = "parm u 0 0 1 1\nparm v 0 0 1 1\nend\n";
  expect_error(read, head + "surf 0 1 0 1 1 2 3 9\n" + parms, {"bad.file:7", "index 9", "out of range"});
  expect_error(read, head + "surf 0 1 0 1 1 2 3 0\n" + parms, {"bad.file:7", "'0'"});
  expect_error(read, head + "surf 0 1 0 1 1 2 3 -5\n" + parms, {"bad.file:7", "out of range"});
  expect_error(read, head + "surf 0 1 0 1 1 2 3 x\n" + parms, {"bad.file:7", "'x'"});
  expect_error(read, head + "surf 0 1 0 1 1 2 3 4\nparm u 0 0 1 1\nend\n", {"bad.file:7", "parm v"});
  expect_error(read, head + "surf 0 1 0 1 1 2 3 4\nparm u 0 0 0.5 1 1\nparm v 0 0 1 1\nend\n",
               {"bad.file:7", "knot count mismatch"});
  expect_error(read, head + "surf 0 1 0 1 1 2 3 4\nparm u 0 0 1\nparm v 0 0 1 1\nend\n",
               {"bad.file:7", "needs at least 4"});
  expect_error(read, head + "surf 0 1 0 1 1 2 3 4\nparm u 0 0 1 1\nparm v 0 0 1 1\n", {"bad.file:7", "no `end`"});
  expect_error(read, head + "surf 0 2 0 1 1 2 3 4\n" + parms, {"bad.file:7", "surface 0", "outside"});
  expect_error(read, head + "surf 0 1 0 1 1 2 3 4\nparm u 0 0 1 1\nparm v 0 0 q 1\nend\n", {"bad.file:9", "'q'"});
  expect_error(read, verts + "cstype taylor\n", {"bad.file:5", "unsupported cstype"});
  expect_error(read, verts + "cstype bspline\ndeg 3\nsurf 0 1 0 1 1 2 3 4\n", {"bad.file:7", "two degrees"});
  expect_error(read, verts + "deg 1 1\nsurf 0 1 0 1 1 2 3 4\n", {"bad.file:6", "cstype"});
  expect_error(read, verts + "cstype bspline\ndeg 0 1\n", {"bad.file:6", "out of range"});
  expect_error(read, "v 0 zero 0\ncstype bspline\n", {"bad.file:1", "'zero'"});
  expect_error(read, "v 0 nan 0\ncstype bspline\n", {"bad.file:1", "not finite"});
  expect_error(read, "v 0 0\ncstype bspline\n", {"bad.file:1", "missing"});
  expect_error(read, verts + "cstype bspline\n", {"no free-form surface"});
  expect_error(read, verts + "cstype rat bspline\nv 0 0 0 -1\ndeg 1 1\nsurf 0 1 0 1 1 2 3 5\n" + parms,
               {"bad.file:8", "weight"});
  expect_error(read, head + "end\n", {"bad.file:7", "`end` without"});
  expect_error(read, head + "surf 0 1 0 1 1 2 3 4\nsurf 0 1 0 1 1 2 3 4\n", {"bad.file:8", "line 7"});
}

}  // namespace
}  // namespace dp
