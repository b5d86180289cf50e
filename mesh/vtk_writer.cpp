#include "mesh/vtk_writer.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.hpp"

namespace granpen::mesh {
namespace {

// Full double precision; NaN written as "nan", which VTK's ASCII reader accepts.
void put(std::ostringstream& out, double v) {
  if (std::isnan(v)) {
    out << "nan";
    return;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  out << buf;
}

void data_arrays(std::ostringstream& out, const std::vector<NamedField>& fields,
                 std::size_t count) {
  out << "      <PointData>\n";
  for (const auto& f : fields) {
    if (f.values.size() != count)
      throw ComputeError("VTK writer: field '" + f.name + "' has " +
                         std::to_string(f.values.size()) + " values for " +
                         std::to_string(count) + " points");
    out << "        <DataArray type=\"Float64\" Name=\"" << f.name << "\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < count; ++i) {
      put(out, f.values[i]);
      out << ((i + 1) % 6 == 0 || i + 1 == count ? "\n" : " ");
    }
    out << "        </DataArray>\n";
  }
  out << "      </PointData>\n";
}

}  // namespace

std::string to_vtu(const TriangleMesh& mesh, const std::vector<NamedField>& point_data) {
  std::ostringstream out;
  const std::size_t np = mesh.points.size(), nt = mesh.triangles.size();
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << np << "\" NumberOfCells=\"" << nt << "\">\n";
  data_arrays(out, point_data, np);
  out << "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" "
         "format=\"ascii\">\n";
  for (const auto& p : mesh.points) {
    put(out, p.x);
    out << " ";
    put(out, p.y);
    out << " 0\n";
  }
  out << "        </DataArray>\n      </Points>\n      <Cells>\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& t : mesh.triangles) out << t[0] << " " << t[1] << " " << t[2] << "\n";
  out << "        </DataArray>\n"
      << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < nt; ++i) out << 3 * (i + 1) << ((i + 1) % 10 == 0 ? "\n" : " ");
  out << "\n        </DataArray>\n"
      << "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  constexpr int kVtkTriangle = 5;  // VTK cell type id of a linear triangle
  for (std::size_t i = 0; i < nt; ++i) out << kVtkTriangle << ((i + 1) % 20 == 0 ? "\n" : " ");
  out << "\n        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
      << "</VTKFile>\n";
  return out.str();
}

std::string to_vti(const Grid& grid, const std::vector<NamedField>& point_data) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"ImageData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <ImageData WholeExtent=\"0 " << grid.nx - 1 << " 0 " << grid.ny - 1 << " 0 0\" Origin=\"";
  put(out, grid.x0);
  out << " ";
  put(out, grid.y0);
  out << " 0\" Spacing=\"";
  put(out, grid.dx);
  out << " ";
  put(out, grid.dy);
  out << " 1\">\n    <Piece Extent=\"0 " << grid.nx - 1 << " 0 " << grid.ny - 1 << " 0 0\">\n";
  data_arrays(out, point_data, grid.nx * grid.ny);
  out << "    </Piece>\n  </ImageData>\n</VTKFile>\n";
  return out.str();
}

}  // namespace granpen::mesh
