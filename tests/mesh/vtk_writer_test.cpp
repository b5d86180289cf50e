// The VTK XML writer: counts, components, binary and ascii arrays, the convention's FieldData,
// depth-to-elevation restatement and the axisymmetric stress tensor with its principal values.
#include <cmath>
#include <cstdint>
#include <cstring>

#include <gtest/gtest.h>

#include "mesh/vtk_writer.hpp"

namespace gm = granpen::mesh;

namespace {

gm::TriangleMesh one_triangle() {
  gm::TriangleMesh m;
  m.points = {{0, 0}, {1, 0}, {0, 1}};
  m.triangles = {{0, 1, 2}};
  return m;
}

TEST(VtkWriter, AsciiArraysCountsAndFieldData) {
  gm::VtkContent c;
  c.ascii = true;
  c.point_data = {{"p", {1.0, 2.0, 3.0}}, {"v", {1, 2, 3, 4, 5, 6, 7, 8, 9}, 3}};
  c.cell_data = {{"folded", {1.0}}};
  c.field_data = gm::convention_field_data("here");
  const std::string vtu = gm::to_vtu(one_triangle(), c);
  EXPECT_NE(vtu.find("NumberOfPoints=\"3\" NumberOfCells=\"1\""), std::string::npos);
  EXPECT_NE(vtu.find("Name=\"v\" NumberOfComponents=\"3\" format=\"ascii\""), std::string::npos);
  EXPECT_NE(vtu.find("<CellData>\n<DataArray type=\"Float64\" Name=\"folded\""), std::string::npos);
  EXPECT_NE(vtu.find("<Array type=\"String\" Name=\"stress_sign\""), std::string::npos);
  EXPECT_EQ(vtu.find("AppendedData"), std::string::npos);
  c.point_data[1].values.pop_back();
  EXPECT_THROW(gm::to_vtu(one_triangle(), c), std::exception);
}

TEST(VtkWriter, BinaryIsAppendedRawWithByteCounts) {
  gm::VtkContent c;
  c.point_data = {{"p", {1.5, -2.0, std::nan("")}}};
  const std::string vtu = gm::to_vtu(one_triangle(), c);
  EXPECT_NE(vtu.find("Name=\"p\" format=\"appended\" offset=\"0\"/>"), std::string::npos);
  const auto at = vtu.find("<AppendedData encoding=\"raw\">\n_");
  ASSERT_NE(at, std::string::npos);
  const char* blob = vtu.data() + at + std::strlen("<AppendedData encoding=\"raw\">\n_");
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, blob, sizeof bytes);
  EXPECT_EQ(bytes, 3 * sizeof(double));
  double v[3];
  std::memcpy(v, blob + sizeof bytes, sizeof v);
  EXPECT_EQ(v[0], 1.5);
  EXPECT_EQ(v[1], -2.0);
  EXPECT_TRUE(std::isnan(v[2]));
  // the points follow the 8 + 24 bytes of p
  EXPECT_NE(vtu.find("Name=\"Points\" NumberOfComponents=\"3\" format=\"appended\" offset=\"32\""),
            std::string::npos);
}

TEST(VtkWriter, DepthToElevationReversesRowsAndFlipsY) {
  gm::Grid g{0.0, -1.0, 1.0, 1.0, 2, 3};  // y = depth -1, 0, 1
  std::vector<gm::NamedField> f{{"s", {1, 2, 3, 4, 5, 6}}, {"v", {1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4, 5, 5, 5, 6, 6, 6}, 3}};
  gm::depth_to_elevation(g, f);
  EXPECT_EQ(g.y0, -1.0);  // the deepest row (depth 1) is now first, at elevation -1
  EXPECT_EQ(f[0].values, (std::vector<double>{5, 6, 3, 4, 1, 2}));
  EXPECT_EQ(f[1].values[0], 5.0);
  EXPECT_EQ(f[1].values[17], 2.0);
  const gm::TriangleMesh m = gm::depth_to_elevation(one_triangle());
  EXPECT_EQ(m.points[2].y, -1.0);
  EXPECT_EQ(m.triangles[0], (std::array<std::size_t, 3>{0, 2, 1}));
}

TEST(VtkWriter, AxisymmetricStressTensorAndPrincipalValues) {
  // rr = -1, yy = -3, ry = 1: in-plane eigenvalues -2 +- sqrt(2); hoop -5 is the most compressive
  const auto [t, p] = gm::axisymmetric_stress("x_", {-1.0}, {-3.0}, {-5.0}, {1.0});
  EXPECT_EQ(t.name, "x_stress_Pa");
  EXPECT_EQ(t.components, 6);
  EXPECT_EQ(t.values, (std::vector<double>{-1, -3, -5, 1, 0, 0}));
  EXPECT_EQ(p.components, 3);
  EXPECT_NEAR(p.values[0], -2.0 + std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(p.values[1], -2.0 - std::sqrt(2.0), 1e-12);
  EXPECT_EQ(p.values[2], -5.0);
}

TEST(VtkWriter, PolyDataAndCollection) {
  gm::PolyMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.vertices = true;
  m.polygons = {{0, 1, 2}};
  gm::VtkContent c;
  c.cell_data = {{"k", {0, 1, 2, 3}}};  // three vertices, one polygon
  const std::string vtp = gm::to_vtp(m, c);
  EXPECT_NE(vtp.find("NumberOfVerts=\"3\""), std::string::npos);
  EXPECT_NE(vtp.find("NumberOfPolys=\"1\""), std::string::npos);
  m.polygons = {{0, 1, 5}};
  EXPECT_THROW(gm::to_vtp(m, c), std::exception);
  const std::string pvd = gm::to_pvd({{0.5, 0, "a.vtp"}, {0.5, 1, "b.vtp"}});
  EXPECT_NE(pvd.find("<DataSet timestep=\"0.5\" group=\"\" part=\"1\" file=\"b.vtp\"/>"), std::string::npos);
}

}  // namespace
