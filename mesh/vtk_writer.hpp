#pragma once
// VTK XML files for ParaView, as text: an unstructured grid of triangles (.vtu) and an image
// grid (.vti), each with named point-data arrays (Float64, ASCII). The caller writes the text
// (atomically, core/atomic_file.hpp).
#include <string>
#include <vector>

#include "mesh/triangulation.hpp"

namespace granpen::mesh {

struct NamedField {
  std::string name;
  std::vector<double> values;  // one per point
};

/// .vtu of the triangles of `mesh`; points written as (x, y, 0).
std::string to_vtu(const TriangleMesh& mesh, const std::vector<NamedField>& point_data);

/// .vti of a sampled grid (x fastest); NaN marks points outside the domain.
std::string to_vti(const Grid& grid, const std::vector<NamedField>& point_data);

}  // namespace granpen::mesh
