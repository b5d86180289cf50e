#pragma once
// Quadratic (6-node) triangle meshes of the r-z half-space [0, R] x [-H, 0] under a flat
// intruder of radius (half-width) a on the surface z = 0, or around a pre-embedded rigid cone of
// half-angle Theta whose section at the surface z = 0 has radius a (the cone region
// 0 <= r <= a, 0 >= z >= -(a - r) cot Theta is cut out; its face is a mesh boundary), for the
// finite-element cross-check. CGAL Delaunay refinement with a size field that grows linearly
// away from the intruder edge (a, 0) (cone: away from the whole face); the edge (and the cone
// tip) are mesh vertices, so the mesh conforms to the intruder boundary.
// Knows geometry only: nodes, elements and the boundary each node lies on.
#include <array>
#include <cstddef>
#include <vector>

#include "mesh/triangulation.hpp"

namespace granpen::mesh {

/// Size controls of the mesh [m]; `h_edge` at the intruder edge, growing by `growth` per metre
/// of distance from it, never above `h_far`.
struct FemMeshSpec {
  double intruder_radius = 0.0;  // a: the intruder covers 0 <= r <= a of the surface
  double extent_r = 0.0;         // R: the side boundary r = R
  double extent_z = 0.0;         // H: the bottom boundary z = -H
  double h_edge = 0.0;
  double h_far = 0.0;
  double growth = 0.3;
  double cone_half_angle = 0.0;  // Theta [rad]; 0: flat intruder on the surface
};

/// Boundary tags of a node (bit flags; a corner node carries two).
enum NodeTag : unsigned {
  kTagAxis = 1U,      // r = 0
  kTagOuter = 2U,     // r = R
  kTagBottom = 4U,    // z = -H
  kTagSurface = 8U,   // z = 0, r >= a (free surface; carries the surcharge)
  kTagIntruder = 16U  // the intruder surface: flat, z = 0, r <= a; cone, its face from the tip
                      // (on the axis) to the edge (a, 0); the edge node is also kTagSurface
};

/// A 6-node triangle: vertices 0, 1, 2 counter-clockwise, then the mid-side nodes of the edges
/// 0-1, 1-2, 2-0.
using Tri6 = std::array<std::size_t, 6>;

struct FemMesh {
  std::vector<Point> nodes;                           // (x, y) = (r, z)
  std::vector<unsigned> tags;                         // NodeTag flags, one per node
  std::vector<Tri6> elements;
  std::vector<std::array<std::size_t, 3>> surface_edges;  // free-surface edges: end, mid, end
  std::size_t vertex_count = 0;                       // nodes [0, vertex_count) are vertices
  double min_edge = 0.0;                              // shortest vertex-vertex edge [m]
};

/// Checks the spec and meshes; throws InputError on a bad spec, ComputeError if CGAL fails.
FemMesh build_fem_mesh(const FemMeshSpec& spec);

/// Depth a cot(Theta) of the cone tip below the surface [m] (0 for a flat intruder).
double cone_tip_depth(const FemMeshSpec& spec);

/// The local element size of the spec at (x, y) [m].
double fem_mesh_size(const FemMeshSpec& spec, double x, double y);

/// Each 6-node triangle split into four 3-node triangles over the same nodes (for VTU output).
TriangleMesh linear_subdivision(const FemMesh& mesh);

/// Sum of the element areas [m^2] (a check: equals R H).
double total_area(const FemMesh& mesh);

}  // namespace granpen::mesh
