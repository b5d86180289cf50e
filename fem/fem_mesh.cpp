#include "fem/fem_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <utility>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "core/error.hpp"

namespace granpen::mesh {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<Kernel>;
using Fb = CGAL::Delaunay_mesh_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using KPoint = Kernel::Point_2;

// Shape bound of the refinement: B = sin^2 of the smallest angle, 0.125 ~ 20.7 deg (CGAL's
// default, the largest bound for which Delaunay refinement is guaranteed to terminate).
constexpr double kShapeBound = 0.125;
// Relative tolerance for "lies on a boundary line", in units of the domain size.
constexpr double kOnLineTolerance = 1e-9;
// Cone half-angles accepted [deg] (0 is the flat intruder).
constexpr double kMinConeDeg = 5.0;
constexpr double kMaxConeDeg = 89.0;
// Most vertices the mesher may create (a guard against a size field far too fine).
constexpr std::size_t kMaxVertices = 400000;

// Size-field criteria: CGAL's size criteria with the bound evaluated at the face centroid.
class SizeFieldCriteria : public CGAL::Delaunay_mesh_size_criteria_2<Cdt> {
 public:
  using Base = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;
  explicit SizeFieldCriteria(const FemMeshSpec& spec) : Base(kShapeBound, 1.0), spec_(spec) {}

  class Is_bad : public Base::Is_bad {
   public:
    Is_bad(const FemMeshSpec& spec, const Cdt::Geom_traits& geom_traits)
        : Base::Is_bad(kShapeBound, 1.0, geom_traits), spec_(spec) {}
    using Base::Is_bad::operator();
    CGAL::Mesh_2::Face_badness operator()(const Cdt::Face_handle& fh, Quality& q) const {
      const KPoint& a = fh->vertex(0)->point();
      const KPoint& b = fh->vertex(1)->point();
      const KPoint& c = fh->vertex(2)->point();
      const double la = CGAL::to_double(CGAL::squared_distance(b, c));
      const double lb = CGAL::to_double(CGAL::squared_distance(c, a));
      const double lc = CGAL::to_double(CGAL::squared_distance(a, b));
      std::array<double, 3> l{la, lb, lc};
      std::sort(l.begin(), l.end());
      const double h = fem_mesh_size(spec_, (a.x() + b.x() + c.x()) / 3.0,
                                     (a.y() + b.y() + c.y()) / 3.0);
      q.second = l[2] / (h * h);
      if (q.size() > 1.0) {
        q.first = 1.0;
        return CGAL::Mesh_2::IMPERATIVELY_BAD;
      }
      const double area = 2.0 * CGAL::to_double(CGAL::area(a, b, c));
      q.first = area * area / (l[2] * l[1]);
      return q.sine() < this->B ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }

   private:
    FemMeshSpec spec_;
  };
  Is_bad is_bad_object() const { return Is_bad(spec_, traits); }

 private:
  FemMeshSpec spec_;
};

void validate(const FemMeshSpec& s) {
  auto positive = [](const char* what, double v) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(std::string(what) + " = " + std::to_string(v) + " m must be > 0");
  };
  positive("intruder radius a", s.intruder_radius);
  positive("mesh extent_r", s.extent_r);
  positive("mesh extent_z", s.extent_z);
  positive("mesh h_edge", s.h_edge);
  positive("mesh h_far", s.h_far);
  if (!(s.growth >= 0.0)) throw InputError("mesh growth must be >= 0");
  if (s.extent_r <= s.intruder_radius)
    throw InputError("mesh extent_r = " + std::to_string(s.extent_r) +
                     " m must exceed the intruder radius a = " + std::to_string(s.intruder_radius) +
                     " m");
  if (s.h_edge > s.h_far) throw InputError("mesh h_edge must not exceed h_far");
  if (s.cone_half_angle != 0.0) {
    constexpr double kDeg = std::numbers::pi / 180.0;
    require_in_range("cone half-angle Theta", s.cone_half_angle,
                     Range::closed(kMinConeDeg * kDeg, kMaxConeDeg * kDeg), kDeg, "deg");
    const double tip = s.intruder_radius / std::tan(s.cone_half_angle);
    if (tip >= 0.9 * s.extent_z)
      throw InputError("mesh extent_z = " + std::to_string(s.extent_z) +
                       " m must exceed the cone tip depth a cot(Theta) = " + std::to_string(tip) +
                       " m by 10 %");
  }
  const double area = s.extent_r * s.extent_z;
  if (area / (s.h_edge * s.h_edge) > static_cast<double>(kMaxVertices) * 1e3)
    throw InputError("mesh h_edge is too small for the extent (too many elements)");
}

// Points of the segment p -> q (p included, q excluded) spaced by the size field.
void discretize(const FemMeshSpec& s, Point p, Point q, std::vector<Point>& out) {
  const double length = std::hypot(q.x - p.x, q.y - p.y);
  // March the arc length with the local size; the first step past q is then scaled onto q, so
  // every interval shrinks by the same factor (< 1 + h / length) and none is left tiny.
  std::vector<double> t{0.0};
  double end = 1.0;
  while (true) {
    const double u = t.back();
    const double h = fem_mesh_size(s, p.x + (q.x - p.x) * u, p.y + (q.y - p.y) * u);
    const double next = u + h / length;
    if (next >= 1.0) {
      // Land on q with the nearer of `u` and `next` (merge a short last piece).
      end = (next - 1.0 < 1.0 - u || t.size() == 1) ? next : u;
      if (end == u) t.pop_back();
      break;
    }
    t.push_back(next);
  }
  for (const double ti : t) {
    const double u = ti / end;
    out.push_back({p.x + (q.x - p.x) * u, p.y + (q.y - p.y) * u});
  }
}

}  // namespace

double cone_tip_depth(const FemMeshSpec& s) {
  return s.cone_half_angle > 0.0 ? s.intruder_radius / std::tan(s.cone_half_angle) : 0.0;
}

double fem_mesh_size(const FemMeshSpec& s, double x, double y) {
  double d = std::hypot(x - s.intruder_radius, y);
  if (s.cone_half_angle > 0.0) {
    // Distance to the face segment from the tip (0, -h) to the edge (a, 0).
    const double h = cone_tip_depth(s), a = s.intruder_radius;
    const double ex = a, ey = h, len2 = a * a + h * h;
    const double t = std::clamp((x * ex + (y + h) * ey) / len2, 0.0, 1.0);
    d = std::hypot(x - t * ex, y + h - t * ey);
  }
  return std::min(s.h_far, s.h_edge + s.growth * d);
}

FemMesh build_fem_mesh(const FemMeshSpec& spec) {
  validate(spec);
  const double a = spec.intruder_radius, R = spec.extent_r, H = spec.extent_z;
  // Boundary polygon, counter-clockwise: axis top (0, 0) -> down the axis -> bottom -> up the
  // outer side -> along the surface back to the edge (a, 0) and the axis.
  // Cone: the axis starts at the tip (0, -h) and the surface part ends at the edge, from which
  // the face runs back to the tip.
  const double tip = cone_tip_depth(spec);
  std::vector<Point> ring;
  discretize(spec, {0.0, -tip}, {0.0, -H}, ring);
  discretize(spec, {0.0, -H}, {R, -H}, ring);
  discretize(spec, {R, -H}, {R, 0.0}, ring);
  discretize(spec, {R, 0.0}, {a, 0.0}, ring);
  discretize(spec, {a, 0.0}, {0.0, -tip}, ring);

  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles;
  handles.reserve(ring.size());
  for (const Point& p : ring) handles.push_back(cdt.insert(KPoint(p.x, p.y)));
  for (std::size_t i = 0; i < handles.size(); ++i)
    cdt.insert_constraint(handles[i], handles[(i + 1) % handles.size()]);
  CGAL::Delaunay_mesher_2<Cdt, SizeFieldCriteria> mesher(cdt, SizeFieldCriteria(spec));
  mesher.refine_mesh();
  if (cdt.number_of_vertices() > kMaxVertices)
    throw ComputeError("the finite-element mesh has too many vertices");

  FemMesh m;
  std::map<Cdt::Vertex_handle, std::size_t> index;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    index.emplace(v, m.nodes.size());
    m.nodes.push_back({CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y())});
  }
  m.vertex_count = m.nodes.size();
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> midside;
  auto mid = [&](std::size_t i, std::size_t j) {
    const auto key = std::minmax(i, j);
    const auto it = midside.find(key);
    if (it != midside.end()) return it->second;
    const std::size_t k = m.nodes.size();
    m.nodes.push_back({0.5 * (m.nodes[i].x + m.nodes[j].x), 0.5 * (m.nodes[i].y + m.nodes[j].y)});
    midside.emplace(key, k);
    return k;
  };
  double min_edge = R + H;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    const std::size_t v0 = index.at(f->vertex(0)), v1 = index.at(f->vertex(1)),
                      v2 = index.at(f->vertex(2));
    m.elements.push_back({v0, v1, v2, mid(v0, v1), mid(v1, v2), mid(v2, v0)});
    for (auto [i, j] : {std::pair{v0, v1}, std::pair{v1, v2}, std::pair{v2, v0}})
      min_edge = std::min(min_edge, std::hypot(m.nodes[i].x - m.nodes[j].x,
                                               m.nodes[i].y - m.nodes[j].y));
  }
  if (m.elements.empty()) throw ComputeError("the finite-element mesh has no elements");
  m.min_edge = min_edge;

  const double tol = kOnLineTolerance * (R + H);
  m.tags.assign(m.nodes.size(), 0U);
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    const Point& p = m.nodes[i];
    unsigned t = 0U;
    if (std::abs(p.x) <= tol) t |= kTagAxis;
    if (std::abs(p.x - R) <= tol) t |= kTagOuter;
    if (std::abs(p.y + H) <= tol) t |= kTagBottom;
    if (std::abs(p.y) <= tol) {
      if (tip == 0.0 && p.x <= a + tol) t |= kTagIntruder;
      if (p.x >= a - tol) t |= kTagSurface;
    }
    // Cone face: z = -(a - r) cot(Theta), 0 <= r <= a (distance to the line below tol).
    if (tip > 0.0 && p.x <= a + tol &&
        std::abs(p.y + (a - p.x) * tip / a) * a / std::hypot(a, tip) <= tol)
      t |= kTagIntruder;
    m.tags[i] = t;
  }
  for (const auto& [key, k] : midside) {
    const unsigned both = m.tags[key.first] & m.tags[key.second] & kTagSurface;
    if (both != 0U && (m.tags[k] & kTagSurface) != 0U)
      m.surface_edges.push_back({key.first, k, key.second});
  }
  return m;
}

TriangleMesh linear_subdivision(const FemMesh& mesh) {
  TriangleMesh out;
  out.points = mesh.nodes;
  out.triangles.reserve(4 * mesh.elements.size());
  for (const Tri6& e : mesh.elements) {
    out.triangles.push_back({e[0], e[3], e[5]});
    out.triangles.push_back({e[3], e[1], e[4]});
    out.triangles.push_back({e[5], e[4], e[2]});
    out.triangles.push_back({e[3], e[4], e[5]});
  }
  return out;
}

double total_area(const FemMesh& mesh) {
  double sum = 0.0;
  for (const Tri6& e : mesh.elements) {
    const Point &p = mesh.nodes[e[0]], &q = mesh.nodes[e[1]], &r = mesh.nodes[e[2]];
    sum += 0.5 * ((q.x - p.x) * (r.y - p.y) - (r.x - p.x) * (q.y - p.y));
  }
  return sum;
}

}  // namespace granpen::mesh
