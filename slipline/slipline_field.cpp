#include "slipline/slipline_field.hpp"

#include <algorithm>
#include <cmath>

namespace granpen::slipline {

std::vector<mesh::NamedField> node_fields(const Solution& solution) {
  const std::size_t n = solution.nodes.size();
  std::vector<mesh::NamedField> f{{"sigma_r_Pa", {}}, {"sigma_z_Pa", {}}, {"sigma_theta_Pa", {}},
                                  {"tau_rz_Pa", {}},  {"p_Pa", {}},       {"psi_rad", {}},
                                  {"region", {}}};
  for (auto& field : f) field.values.reserve(n);
  for (const Node& node : solution.nodes) {
    const Stress s = stress_at(solution.problem, node);
    f[0].values.push_back(s.sigma_r);
    f[1].values.push_back(s.sigma_z);
    f[2].values.push_back(s.sigma_theta);
    f[3].values.push_back(s.tau_rz);
    f[4].values.push_back(s.p);
    f[5].values.push_back(node.psi);
    f[6].values.push_back(static_cast<double>(static_cast<int>(node.region)));
  }
  return f;
}

mesh::Triangulation triangulate(const Solution& solution) {
  std::vector<mesh::Point> points;
  points.reserve(solution.nodes.size());
  for (const Node& node : solution.nodes) points.push_back({node.r, node.z});
  // Boundary: free surface from its far end to the edge, the intruder to the axis, then the
  // last alpha-line back from the axis to the free surface.
  std::vector<std::size_t> boundary(solution.surface_nodes.rbegin(), solution.surface_nodes.rend());
  boundary.insert(boundary.end(), solution.wall_nodes.begin() + 1, solution.wall_nodes.end());
  boundary.insert(boundary.end(), solution.outer_alpha.rbegin() + 1, solution.outer_alpha.rend() - 1);
  return mesh::Triangulation(points, boundary, solution.region_boundaries);
}

mesh::Grid covering_grid(const Solution& solution, std::size_t nr) {
  double rmin = 0.0, rmax = 0.0, zmax = 0.0;
  for (const Node& node : solution.nodes) {
    rmin = std::min(rmin, node.r);
    rmax = std::max(rmax, node.r);
    zmax = std::max(zmax, node.z);
  }
  mesh::Grid g;
  g.nx = std::max<std::size_t>(nr, 2);
  g.dx = (rmax - rmin) / static_cast<double>(g.nx - 1);
  g.x0 = rmin;
  g.y0 = 0.0;
  g.dy = g.dx;
  g.ny = static_cast<std::size_t>(std::ceil(zmax / g.dy)) + 1;
  return g;
}

}  // namespace granpen::slipline
