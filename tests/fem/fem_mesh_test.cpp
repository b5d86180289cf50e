// Quadratic triangle meshes of the r-z half-space under a flat intruder (fem/fem_mesh).
#include "fem/fem_mesh.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace granpen::mesh {
namespace {

FemMeshSpec spec() { return {1.0, 5.0, 4.0, 0.05, 0.8, 0.25}; }

TEST(FemMesh, CoversTheDomainWithPositiveElements) {
  const FemMesh m = build_fem_mesh(spec());
  EXPECT_NEAR(total_area(m), 5.0 * 4.0, 1e-9);
  for (const Tri6& e : m.elements) {
    const Point &p = m.nodes[e[0]], &q = m.nodes[e[1]], &r = m.nodes[e[2]];
    EXPECT_GT((q.x - p.x) * (r.y - p.y) - (r.x - p.x) * (q.y - p.y), 0.0);
    // Mid-side nodes at the edge midpoints.
    EXPECT_NEAR(m.nodes[e[3]].x, 0.5 * (p.x + q.x), 1e-14);
    EXPECT_NEAR(m.nodes[e[4]].y, 0.5 * (q.y + r.y), 1e-14);
  }
  EXPECT_EQ(m.nodes.size(), m.tags.size());
  EXPECT_GT(m.nodes.size(), m.vertex_count);
}

TEST(FemMesh, ConformsToTheIntruderAndGradesTowardsItsEdge) {
  const FemMeshSpec s = spec();
  const FemMesh m = build_fem_mesh(s);
  bool edge_vertex = false;
  double intruder_length = 0.0, surface_length = 0.0;
  for (std::size_t i = 0; i < m.vertex_count; ++i)
    if (std::abs(m.nodes[i].x - 1.0) < 1e-12 && std::abs(m.nodes[i].y) < 1e-12) {
      edge_vertex = true;
      EXPECT_EQ(m.tags[i] & (kTagIntruder | kTagSurface), kTagIntruder | kTagSurface);
    }
  EXPECT_TRUE(edge_vertex);
  for (const auto& e : m.surface_edges) surface_length += std::abs(m.nodes[e[2]].x - m.nodes[e[0]].x);
  EXPECT_NEAR(surface_length, 4.0, 1e-9);  // r from a to R
  // Elements touching the edge are about h_edge; far ones are up to h_far.
  double near_max = 0.0, far_max = 0.0;
  for (const Tri6& e : m.elements)
    for (int k = 0; k < 3; ++k) {
      const Point& p = m.nodes[e[k]];
      const Point& q = m.nodes[e[(k + 1) % 3]];
      const double len = std::hypot(q.x - p.x, q.y - p.y);
      const double d = std::hypot(0.5 * (p.x + q.x) - 1.0, 0.5 * (p.y + q.y));
      if (d < 0.05) near_max = std::max(near_max, len);
      if (d > 3.5) far_max = std::max(far_max, len);
    }
  EXPECT_LE(near_max, 1.5 * s.h_edge);
  EXPECT_GT(far_max, 5.0 * s.h_edge);
  EXPECT_LE(far_max, s.h_far * 1.0001);
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    if ((m.tags[i] & kTagIntruder) != 0U) intruder_length = std::max(intruder_length, m.nodes[i].x);
  EXPECT_NEAR(intruder_length, 1.0, 1e-12);
}

TEST(FemMesh, RefinesWithTheSizeControl) {
  FemMeshSpec coarse = spec(), fine = spec();
  fine.h_edge = coarse.h_edge / 2.0;
  fine.h_far = coarse.h_far / 2.0;
  EXPECT_GT(build_fem_mesh(fine).elements.size(), 2 * build_fem_mesh(coarse).elements.size());
}

TEST(FemMesh, RejectsBadSpecs) {
  FemMeshSpec s = spec();
  s.extent_r = 0.5;
  try {
    build_fem_mesh(s);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("must exceed the intruder radius"), std::string::npos);
  }
  s = spec();
  s.h_edge = -1.0;
  EXPECT_THROW(build_fem_mesh(s), InputError);
}

TEST(FemMesh, LinearSubdivisionKeepsTheArea) {
  const FemMesh m = build_fem_mesh(spec());
  const TriangleMesh t = linear_subdivision(m);
  EXPECT_EQ(t.triangles.size(), 4 * m.elements.size());
  double area = 0.0;
  for (const auto& tri : t.triangles) {
    const Point &p = t.points[tri[0]], &q = t.points[tri[1]], &r = t.points[tri[2]];
    area += 0.5 * ((q.x - p.x) * (r.y - p.y) - (r.x - p.x) * (q.y - p.y));
  }
  EXPECT_NEAR(area, 20.0, 1e-9);
}

}  // namespace
}  // namespace granpen::mesh
