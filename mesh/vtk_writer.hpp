#pragma once
// VTK XML files for ParaView: an unstructured grid of triangles (.vtu), an image grid (.vti),
// polygon/vertex data (.vtp) and a time series (.pvd). Arrays are Float64 with any number of
// components, point or cell data, written as appended raw binary by default (ascii on request),
// and every file carries the string FieldData of one convention (docs/vtk-output.md):
//   x = r (horizontal), y = elevation (up, 0 on the undisturbed free surface), z = the third
//   axis (the hoop direction of an axisymmetric field); SI units; stress tension positive, as
//   a symmetric tensor XX YY ZZ XY YZ XZ = rr, zz, theta-theta, rz, 0, 0.
// The caller writes the text (atomically, core/atomic_file.hpp).
#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mesh/triangulation.hpp"

namespace granpen::mesh {

struct NamedField {
  std::string name;
  std::vector<double> values;  // `components` per point (or cell), interleaved
  int components = 1;
};

/// What a file holds besides its geometry.
struct VtkContent {
  std::vector<NamedField> point_data;
  std::vector<NamedField> cell_data;
  std::vector<std::pair<std::string, std::string>> field_data;  // string FieldData arrays
  bool ascii = false;  // text arrays (debugging) instead of appended raw binary
};

/// The FieldData of the one convention: `convention`, `length_unit`, `stress_unit`,
/// `stress_sign`, `tensor_order` and `origin` (where y = 0 and the axis lie in this file).
std::vector<std::pair<std::string, std::string>> convention_field_data(std::string_view origin);

/// .vtu of the triangles of `mesh`; points written as (x, y, 0).
std::string to_vtu(const TriangleMesh& mesh, const VtkContent& content);

/// .vti of a sampled grid (x fastest); NaN marks points outside the domain.
std::string to_vti(const Grid& grid, const VtkContent& content);

/// Polygon data: points, optionally one vertex cell per point, and polygons (point indices).
struct PolyMesh {
  std::vector<std::array<double, 3>> points;
  bool vertices = false;
  std::vector<std::vector<std::size_t>> polygons;
};
/// .vtp of `mesh`; cell data are per vertex cell then per polygon.
std::string to_vtp(const PolyMesh& mesh, const VtkContent& content);

/// A .pvd collection: one entry per (time [s], part, file name relative to the .pvd).
struct PvdEntry {
  double time = 0.0;
  int part = 0;
  std::string file;
};
std::string to_pvd(const std::vector<PvdEntry>& entries);

/// Restates a mesh given with y = depth (downward) in elevation: y -> -y (triangles keep their
/// counter-clockwise order).
TriangleMesh depth_to_elevation(const TriangleMesh& mesh);
/// Restates a grid given with y = depth and its point fields in elevation: rows reversed.
void depth_to_elevation(Grid& grid, std::vector<NamedField>& fields);

/// Samples point fields of any number of components on a grid (mesh::sample per component).
/// Appends `inside_name` (1 inside the domain, 0 outside) when it is not empty.
std::vector<NamedField> sample_fields(const Triangulation& tri, const std::vector<NamedField>& fields,
                                      const Grid& grid, const std::string& inside_name);

/// An axisymmetric stress in the file's frame (tension positive, y up), point by point, as the
/// tensor `<prefix>stress_Pa` (6 components) and `<prefix>principal_stress_Pa` (3: sigma_1 >=
/// sigma_2 >= sigma_3, so sigma_3 is the major compression).
std::array<NamedField, 2> axisymmetric_stress(const std::string& prefix, const std::vector<double>& rr,
                                              const std::vector<double>& yy,
                                              const std::vector<double>& hoop,
                                              const std::vector<double>& ry);

/// A vector field (x, y, 0) from two components.
NamedField planar_vector(const std::string& name, const std::vector<double>& x,
                         const std::vector<double>& y);

}  // namespace granpen::mesh
