#include "mesh/triangulation.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "core/error.hpp"

namespace granpen::mesh {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
constexpr std::size_t kNoIndex = std::numeric_limits<std::size_t>::max();
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::size_t, Kernel>;
struct FaceInfo {
  bool inside = false;
};
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>;
using Fb = CGAL::Constrained_triangulation_face_base_2<Kernel, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using KPoint = Kernel::Point_2;

}  // namespace

struct Triangulation::Impl {
  Cdt cdt;
};

Triangulation::Triangulation(const std::vector<Point>& points,
                             const std::vector<std::size_t>& boundary,
                             const std::vector<std::vector<std::size_t>>& constraints)
    : impl_(std::make_unique<Impl>()) {
  mesh_.points = points;
  Cdt& cdt = impl_->cdt;
  std::vector<Cdt::Vertex_handle> handle(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    handle[i] = cdt.insert(KPoint(points[i].x, points[i].y));
  // Vertex info: the first input index at that location.
  for (std::size_t i = points.size(); i-- > 0;) handle[i]->info() = i;
  const std::set<Cdt::Vertex_handle> known(handle.begin(), handle.end());
  auto add_polyline = [&](const std::vector<std::size_t>& line, bool closed) {
    for (std::size_t j = 0; j + 1 < line.size() + (closed ? 1 : 0); ++j) {
      const auto u = handle.at(line[j]), v = handle.at(line[(j + 1) % line.size()]);
      if (u != v) cdt.insert_constraint(u, v);
    }
  };
  add_polyline(boundary, true);
  for (const auto& line : constraints) add_polyline(line, false);
  // Vertices created where constraints cross (a folded input) carry no input index.
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
    if (known.count(v) == 0) v->info() = kNoIndex;

  CGAL::Polygon_2<Kernel> polygon;
  for (std::size_t idx : boundary) {
    const KPoint p(points.at(idx).x, points.at(idx).y);
    if (polygon.is_empty() || polygon.vertex(polygon.size() - 1) != p) polygon.push_back(p);
  }
  if (polygon.size() > 1 && polygon.vertex(0) == polygon.vertex(polygon.size() - 1))
    polygon.erase(polygon.vertices_end() - 1);
  if (polygon.size() < 3) throw ComputeError("triangulation: the domain boundary has < 3 points");
  const bool simple = polygon.is_simple();
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const KPoint c = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(),
                                    f->vertex(2)->point());
    // A non-simple boundary (folded net) is tested by the odd-even rule, which CGAL's
    // bounded_side requires simplicity for; fall back to a crossing count.
    bool inside = false;
    if (simple) {
      inside = polygon.bounded_side(c) == CGAL::ON_BOUNDED_SIDE;
    } else {
      for (std::size_t j = 0, m = polygon.size(); j < m; ++j) {
        const KPoint& a = polygon.vertex(j);
        const KPoint& b = polygon.vertex((j + 1) % m);
        if ((a.y() > c.y()) != (b.y() > c.y()) &&
            c.x() < a.x() + (c.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
          inside = !inside;
      }
    }
    bool indexed = true;
    for (int q = 0; q < 3; ++q) indexed = indexed && f->vertex(q)->info() != kNoIndex;
    f->info().inside = inside && indexed;
    if (f->info().inside)
      mesh_.triangles.push_back(
          {f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
  if (mesh_.triangles.empty()) throw ComputeError("triangulation: no triangle inside the domain");
}

Triangulation::~Triangulation() = default;
Triangulation::Triangulation(Triangulation&&) noexcept = default;
Triangulation& Triangulation::operator=(Triangulation&&) noexcept = default;

std::optional<Stencil> Triangulation::locate(double x, double y) const {
  const Cdt& cdt = impl_->cdt;
  Cdt::Locate_type type;
  int li = 0;
  const KPoint p(x, y);
  const auto f = cdt.locate(p, type, li);
  if (type == Cdt::OUTSIDE_CONVEX_HULL || type == Cdt::OUTSIDE_AFFINE_HULL || cdt.is_infinite(f))
    return std::nullopt;
  if (!f->info().inside) return std::nullopt;
  Stencil st;
  const KPoint& a = f->vertex(0)->point();
  const KPoint& b = f->vertex(1)->point();
  const KPoint& c = f->vertex(2)->point();
  const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
  if (det == 0.0) return std::nullopt;
  const double w1 = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
  const double w2 = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
  st.weight = {1.0 - w1 - w2, w1, w2};
  for (int q = 0; q < 3; ++q) st.vertex[static_cast<std::size_t>(q)] = f->vertex(q)->info();
  return st;
}

std::optional<double> Triangulation::interpolate(const std::vector<double>& field, double x,
                                                 double y) const {
  const auto st = locate(x, y);
  if (!st) return std::nullopt;
  double v = 0.0;
  for (std::size_t q = 0; q < 3; ++q) v += st->weight[q] * field.at(st->vertex[q]);
  return v;
}

GridSample sample(const Triangulation& tri, const std::vector<std::vector<double>>& fields,
                  const Grid& grid) {
  GridSample out;
  out.grid = grid;
  const std::size_t count = grid.nx * grid.ny;
  out.fields.assign(fields.size(), std::vector<double>(count, std::nan("")));
  out.inside.assign(count, 0.0);
  for (std::size_t j = 0; j < grid.ny; ++j)
    for (std::size_t i = 0; i < grid.nx; ++i) {
      const double x = grid.x0 + static_cast<double>(i) * grid.dx;
      const double y = grid.y0 + static_cast<double>(j) * grid.dy;
      const auto st = tri.locate(x, y);
      if (!st) continue;
      const std::size_t at = j * grid.nx + i;
      out.inside[at] = 1.0;
      for (std::size_t f = 0; f < fields.size(); ++f) {
        double v = 0.0;
        for (std::size_t q = 0; q < 3; ++q) v += st->weight[q] * fields[f][st->vertex[q]];
        out.fields[f][at] = v;
      }
    }
  return out;
}

}  // namespace granpen::mesh
