#pragma once
// The characteristic net as a field of the r-z plane: its nodes triangulated (CGAL, constrained
// by the free surface, the intruder, the last alpha-line and the region boundaries), the stress
// interpolated at any point and sampled on a regular grid.
#include <string>
#include <vector>

#include "mesh/triangulation.hpp"
#include "mesh/vtk_writer.hpp"
#include "slipline/slipline.hpp"

namespace granpen::slipline {

/// Point fields of the net, one value per node: sigma_r, sigma_z, sigma_theta, tau_rz, p, psi
/// [Pa, rad] and region (0 passive, 1 fan, 2 active).
std::vector<mesh::NamedField> node_fields(const Solution& solution);

/// Triangulation of the net's nodes in the (r, z) plane (x = r, y = z, z downward).
mesh::Triangulation triangulate(const Solution& solution);

/// A grid covering the plastic zone's bounding box with `nr` points across r.
mesh::Grid covering_grid(const Solution& solution, std::size_t nr);

}  // namespace granpen::slipline
