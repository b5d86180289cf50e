#include "mesh/vtk_writer.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "core/error.hpp"

namespace granpen::mesh {
namespace {

static_assert(std::endian::native == std::endian::little, "the VTK files say LittleEndian");

// Full double precision; NaN written as "nan", which VTK's ASCII reader accepts.
void put(std::ostream& out, double v) {
  if (std::isnan(v)) {
    out << "nan";
    return;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  out << buf;
}
void put(std::ostream& out, std::int64_t v) { out << v; }
void put(std::ostream& out, std::uint8_t v) { out << static_cast<int>(v); }

template <class T> constexpr const char* vtk_type();
template <> constexpr const char* vtk_type<double>() { return "Float64"; }
template <> constexpr const char* vtk_type<std::int64_t>() { return "Int64"; }
template <> constexpr const char* vtk_type<std::uint8_t>() { return "UInt8"; }

// The XML text and, in binary mode, the appended block (each array: UInt64 byte count, data).
class Writer {
 public:
  Writer(const char* type, bool ascii) : type_(type), ascii_(ascii) {
    xml_ << "<?xml version=\"1.0\"?>\n<VTKFile type=\"" << type
         << "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  }
  std::ostringstream& xml() { return xml_; }

  template <class T>
  void array(const std::string& name, int components, const std::vector<T>& v) {
    xml_ << "<DataArray type=\"" << vtk_type<T>() << "\"";
    if (!name.empty()) xml_ << " Name=\"" << name << "\"";
    if (components != 1) xml_ << " NumberOfComponents=\"" << components << "\"";
    if (!ascii_) {
      xml_ << " format=\"appended\" offset=\"" << blob_.size() << "\"/>\n";
      const std::uint64_t bytes = v.size() * sizeof(T);
      blob_.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
      blob_.append(reinterpret_cast<const char*>(v.data()), bytes);
      return;
    }
    xml_ << " format=\"ascii\">\n";
    const std::size_t per_line = static_cast<std::size_t>(std::max(components, 6));
    for (std::size_t i = 0; i < v.size(); ++i) {
      put(xml_, v[i]);
      xml_ << ((i + 1) % per_line == 0 || i + 1 == v.size() ? "\n" : " ");
    }
    xml_ << "</DataArray>\n";
  }

  void fields(const char* tag, const std::vector<NamedField>& fields, std::size_t count) {
    xml_ << "<" << tag << ">\n";
    for (const auto& f : fields) {
      if (f.components < 1 || f.values.size() != count * static_cast<std::size_t>(f.components))
        throw ComputeError("VTK writer: field '" + f.name + "' has " + std::to_string(f.values.size()) +
                           " values for " + std::to_string(count) + " " +
                           (std::strcmp(tag, "CellData") == 0 ? "cells" : "points") + " of " +
                           std::to_string(f.components) + " component(s)");
      array(f.name, f.components, f.values);
    }
    xml_ << "</" << tag << ">\n";
  }

  // String FieldData: ascii character codes, each string ended by 0 (as VTK writes them).
  void field_data(const std::vector<std::pair<std::string, std::string>>& strings) {
    if (strings.empty()) return;
    xml_ << "<FieldData>\n";
    for (const auto& [name, value] : strings) {
      xml_ << "<Array type=\"String\" Name=\"" << name << "\" NumberOfTuples=\"1\" format=\"ascii\">\n";
      for (const char c : value) xml_ << static_cast<int>(static_cast<unsigned char>(c)) << " ";
      xml_ << "0\n</Array>\n";
    }
    xml_ << "</FieldData>\n";
  }

  void points(const std::vector<double>& xyz) {
    xml_ << "<Points>\n";
    array("Points", 3, xyz);
    xml_ << "</Points>\n";
  }

  std::string finish() {
    xml_ << "</" << type_ << ">\n";
    if (!ascii_) xml_ << "<AppendedData encoding=\"raw\">\n_" << blob_ << "\n</AppendedData>\n";
    xml_ << "</VTKFile>\n";
    return xml_.str();
  }

 private:
  const char* type_;
  bool ascii_;
  std::ostringstream xml_;
  std::string blob_;
};

void check_cells(const std::vector<NamedField>& cell_data, std::size_t cells) {
  if (!cell_data.empty() && cells == 0)
    throw ComputeError("VTK writer: cell data '" + cell_data.front().name + "' for a file without cells");
}

}  // namespace

std::vector<std::pair<std::string, std::string>> convention_field_data(std::string_view origin) {
  return {{"convention",
           "x = r (horizontal), y = elevation (up; 0 on the undisturbed free surface), z = hoop "
           "direction (axisymmetric fields) or the third horizontal axis"},
          {"length_unit", "m"},
          {"stress_unit", "Pa"},
          {"stress_sign", "tension positive"},
          {"tensor_order", "XX YY ZZ XY YZ XZ = rr zz theta-theta rz 0 0 (axisymmetric)"},
          {"origin", std::string(origin)}};
}

std::string to_vtu(const TriangleMesh& mesh, const VtkContent& c) {
  const std::size_t np = mesh.points.size(), nt = mesh.triangles.size();
  Writer w("UnstructuredGrid", c.ascii);
  w.xml() << "<UnstructuredGrid>\n";
  w.field_data(c.field_data);
  w.xml() << "<Piece NumberOfPoints=\"" << np << "\" NumberOfCells=\"" << nt << "\">\n";
  w.fields("PointData", c.point_data, np);
  w.fields("CellData", c.cell_data, nt);
  std::vector<double> xyz;
  xyz.reserve(3 * np);
  for (const auto& p : mesh.points) xyz.insert(xyz.end(), {p.x, p.y, 0.0});
  w.points(xyz);
  std::vector<std::int64_t> conn, offsets;
  conn.reserve(3 * nt);
  for (const auto& t : mesh.triangles)
    for (const std::size_t v : t) conn.push_back(static_cast<std::int64_t>(v));
  for (std::size_t i = 0; i < nt; ++i) offsets.push_back(static_cast<std::int64_t>(3 * (i + 1)));
  constexpr std::uint8_t kVtkTriangle = 5;  // VTK cell type id of a linear triangle
  w.xml() << "<Cells>\n";
  w.array("connectivity", 1, conn);
  w.array("offsets", 1, offsets);
  w.array("types", 1, std::vector<std::uint8_t>(nt, kVtkTriangle));
  w.xml() << "</Cells>\n</Piece>\n";
  return w.finish();
}

std::string to_vti(const Grid& grid, const VtkContent& c) {
  check_cells(c.cell_data, 0);
  Writer w("ImageData", c.ascii);
  auto& x = w.xml();
  x << "<ImageData WholeExtent=\"0 " << grid.nx - 1 << " 0 " << grid.ny - 1 << " 0 0\" Origin=\"";
  put(x, grid.x0);
  x << " ";
  put(x, grid.y0);
  x << " 0\" Spacing=\"";
  put(x, grid.dx);
  x << " ";
  put(x, grid.dy);
  x << " 1\">\n";
  w.field_data(c.field_data);
  x << "<Piece Extent=\"0 " << grid.nx - 1 << " 0 " << grid.ny - 1 << " 0 0\">\n";
  w.fields("PointData", c.point_data, grid.nx * grid.ny);
  x << "</Piece>\n";
  return w.finish();
}

std::string to_vtp(const PolyMesh& mesh, const VtkContent& c) {
  const std::size_t np = mesh.points.size();
  const std::size_t nv = mesh.vertices ? np : 0, npoly = mesh.polygons.size();
  Writer w("PolyData", c.ascii);
  w.xml() << "<PolyData>\n";
  w.field_data(c.field_data);
  w.xml() << "<Piece NumberOfPoints=\"" << np << "\" NumberOfVerts=\"" << nv
          << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" << npoly << "\">\n";
  w.fields("PointData", c.point_data, np);
  w.fields("CellData", c.cell_data, nv + npoly);
  std::vector<double> xyz;
  xyz.reserve(3 * np);
  for (const auto& p : mesh.points) xyz.insert(xyz.end(), p.begin(), p.end());
  w.points(xyz);
  if (nv > 0) {
    std::vector<std::int64_t> conn(nv), offsets(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      conn[i] = static_cast<std::int64_t>(i);
      offsets[i] = static_cast<std::int64_t>(i + 1);
    }
    w.xml() << "<Verts>\n";
    w.array("connectivity", 1, conn);
    w.array("offsets", 1, offsets);
    w.xml() << "</Verts>\n";
  }
  if (npoly > 0) {
    std::vector<std::int64_t> conn, offsets;
    for (const auto& poly : mesh.polygons) {
      for (const std::size_t v : poly) {
        if (v >= np) throw ComputeError("VTK writer: polygon vertex " + std::to_string(v) + " of " +
                                        std::to_string(np) + " points");
        conn.push_back(static_cast<std::int64_t>(v));
      }
      offsets.push_back(static_cast<std::int64_t>(conn.size()));
    }
    w.xml() << "<Polys>\n";
    w.array("connectivity", 1, conn);
    w.array("offsets", 1, offsets);
    w.xml() << "</Polys>\n";
  }
  w.xml() << "</Piece>\n";
  return w.finish();
}

std::string to_pvd(const std::vector<PvdEntry>& entries) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const auto& e : entries) {
    out << "<DataSet timestep=\"";
    put(out, e.time);
    out << "\" group=\"\" part=\"" << e.part << "\" file=\"" << e.file << "\"/>\n";
  }
  out << "</Collection>\n</VTKFile>\n";
  return out.str();
}

TriangleMesh depth_to_elevation(const TriangleMesh& mesh) {
  TriangleMesh m = mesh;
  for (auto& p : m.points) p.y = -p.y;
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

void depth_to_elevation(Grid& grid, std::vector<NamedField>& fields) {
  const std::size_t nx = grid.nx, ny = grid.ny;
  for (auto& f : fields) {
    const std::size_t row = nx * static_cast<std::size_t>(f.components);
    for (std::size_t j = 0; j < ny / 2; ++j)
      std::swap_ranges(f.values.begin() + static_cast<std::ptrdiff_t>(j * row),
                       f.values.begin() + static_cast<std::ptrdiff_t>((j + 1) * row),
                       f.values.begin() + static_cast<std::ptrdiff_t>((ny - 1 - j) * row));
  }
  grid.y0 = -(grid.y0 + static_cast<double>(ny - 1) * grid.dy);
}

std::vector<NamedField> sample_fields(const Triangulation& tri, const std::vector<NamedField>& fields,
                                      const Grid& grid, const std::string& inside_name) {
  std::vector<std::vector<double>> scalars;
  for (const auto& f : fields) {
    const auto nc = static_cast<std::size_t>(f.components);
    for (std::size_t c = 0; c < nc; ++c) {
      std::vector<double> s(f.values.size() / nc);
      for (std::size_t i = 0; i < s.size(); ++i) s[i] = f.values[i * nc + c];
      scalars.push_back(std::move(s));
    }
  }
  const GridSample gs = sample(tri, scalars, grid);
  std::vector<NamedField> out;
  std::size_t k = 0;
  for (const auto& f : fields) {
    const auto nc = static_cast<std::size_t>(f.components);
    NamedField g{f.name, std::vector<double>(gs.inside.size() * nc), f.components};
    for (std::size_t c = 0; c < nc; ++c, ++k)
      for (std::size_t i = 0; i < gs.inside.size(); ++i) g.values[i * nc + c] = gs.fields[k][i];
    out.push_back(std::move(g));
  }
  if (!inside_name.empty()) out.push_back({inside_name, gs.inside});
  return out;
}

std::array<NamedField, 2> axisymmetric_stress(const std::string& prefix, const std::vector<double>& rr,
                                              const std::vector<double>& yy,
                                              const std::vector<double>& hoop,
                                              const std::vector<double>& ry) {
  std::array<NamedField, 2> out{NamedField{prefix + "stress_Pa", {}, 6},
                                NamedField{prefix + "principal_stress_Pa", {}, 3}};
  const std::size_t n = rr.size();
  out[0].values.reserve(6 * n);
  out[1].values.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    out[0].values.insert(out[0].values.end(), {rr[i], yy[i], hoop[i], ry[i], 0.0, 0.0});
    // in-plane eigenvalues, then the hoop stress among them (NaN stays NaN)
    const double c = 0.5 * (rr[i] + yy[i]), rad = std::hypot(0.5 * (rr[i] - yy[i]), ry[i]);
    std::array<double, 3> s{c + rad, c - rad, hoop[i]};
    if (std::isnan(c + rad + hoop[i]))
      s.fill(std::nan(""));
    else
      std::sort(s.begin(), s.end(), [](double a, double b) { return a > b; });
    out[1].values.insert(out[1].values.end(), s.begin(), s.end());
  }
  return out;
}

NamedField planar_vector(const std::string& name, const std::vector<double>& x,
                         const std::vector<double>& y) {
  NamedField f{name, {}, 3};
  f.values.reserve(3 * x.size());
  for (std::size_t i = 0; i < x.size(); ++i) f.values.insert(f.values.end(), {x[i], y[i], 0.0});
  return f;
}

}  // namespace granpen::mesh
