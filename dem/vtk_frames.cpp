#include "dem/vtk_frames.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "dem/layer.hpp"
#include "mesh/vtk_writer.hpp"

namespace granpen::dem {
namespace {

// The engine's (x, y, z) in the VTK frame: a rotation about x (vectors) plus the origin shift.
std::array<double, 3> rotate(double x, double y, double z) { return {x, z, -y}; }

mesh::NamedField vector_field(const std::string& name, const std::vector<double>& x,
                              const std::vector<double>& y, const std::vector<double>& z) {
  mesh::NamedField f{name, {}, 3};
  f.values.reserve(3 * x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto v = rotate(x[i], y[i], z[i]);
    f.values.insert(f.values.end(), v.begin(), v.end());
  }
  return f;
}

std::string step_file(const char* stem, std::int64_t step, const char* ext) {
  return std::string(stem) + "_" + std::to_string(step) + ext;
}

}  // namespace

std::string particles_vtp(const Particles& p, const VtkFrame& frame,
                          const std::vector<double>& coordination, bool ascii) {
  mesh::PolyMesh m;
  m.vertices = true;
  m.points.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    m.points.push_back(rotate(p.x[i] - frame.axis_x, p.y[i] - frame.axis_y, p.z[i] - frame.surface_z));
  mesh::VtkContent c;
  c.ascii = ascii;
  c.point_data.push_back({"id", std::vector<double>(p.id.begin(), p.id.end())});
  c.point_data.push_back({"radius_m", p.radius});
  c.point_data.push_back(vector_field("velocity_m_s", p.vx, p.vy, p.vz));
  c.point_data.push_back(vector_field("angular_velocity_rad_s", p.wx, p.wy, p.wz));
  c.point_data.push_back(vector_field("force_N", p.fx, p.fy, p.fz));
  c.point_data.push_back(vector_field("torque_N_m", p.tx, p.ty, p.tz));
  if (!coordination.empty()) c.point_data.push_back({"coordination_number", coordination});
  c.field_data = mesh::convention_field_data(frame.origin);
  return mesh::to_vtp(m, c);
}

void write_vtp(const std::filesystem::path& path, const Particles& p, const VtkFrame& frame) {
  write_file_atomic(path, particles_vtp(p, frame));
}

std::string cone_vtp(const ConeGeometry& g, const Vec3& tip, const VtkFrame& frame, int segments) {
  // Points: the tip, then rings at the face's top (z = h) and the shaft's top (z = h + L),
  // then the top cap's centre.
  const double h = g.height(), top = g.top();
  mesh::PolyMesh m;
  auto add = [&](double x, double y, double z) {
    m.points.push_back(rotate(tip.x + x - frame.axis_x, tip.y + y - frame.axis_y, tip.z + z - frame.surface_z));
  };
  add(0.0, 0.0, 0.0);
  const auto n = static_cast<std::size_t>(segments);
  for (const double z : {h, top})
    for (std::size_t k = 0; k < n; ++k) {
      const double a = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
      add(g.radius * std::cos(a), g.radius * std::sin(a), z);
    }
  add(0.0, 0.0, top);
  const std::size_t ring1 = 1, ring2 = 1 + n, cap = 1 + 2 * n;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t k1 = (k + 1) % n;
    m.polygons.push_back({0, ring1 + k1, ring1 + k});                                // face
    if (g.shaft_length > 0.0) m.polygons.push_back({ring1 + k, ring1 + k1, ring2 + k1, ring2 + k});  // shaft
    m.polygons.push_back({cap, ring2 + k, ring2 + k1});                              // top
  }
  mesh::VtkContent c;
  c.field_data = mesh::convention_field_data(frame.origin);
  c.field_data.emplace_back("tip_elevation_m", std::to_string(tip.z - frame.surface_z));
  return mesh::to_vtp(m, c);
}

std::vector<double> coordination_numbers(const std::vector<ContactRecord>& contacts, std::size_t n) {
  std::vector<double> z(n, 0.0);
  for (const ContactRecord& r : contacts) {
    if (r.j == ContactRecord::kFloor || r.j == ContactRecord::kCone) continue;
    if (r.i < n) z[r.i] += 1.0;
    if (r.j < n) z[r.j] += 1.0;
  }
  return z;
}

ParticleOutput parse_particle_output(const std::string& s) {
  if (s == "vtk") return ParticleOutput::kVtk;
  if (s == "dump") return ParticleOutput::kDump;
  if (s == "both") return ParticleOutput::kBoth;
  throw InputError("particle output '" + s + "': vtk, dump or both expected");
}

FrameSeries::FrameSeries(std::filesystem::path dir, ParticleOutput what, double dt, std::int64_t every,
                         std::int64_t first_step, VtkFrame frame, double width_x, double width_y,
                         double height)
    : dir_(std::move(dir)), what_(what), dt_(dt), every_(every), frame_(std::move(frame)),
      width_x_(width_x), width_y_(width_y), height_(height) {
  // A fresh run (first_step 0) or a resume: drop the frames after first_step.
  const std::filesystem::path dump = dir_ / "particles.dump";
  if (what_ != ParticleOutput::kVtk && std::filesystem::exists(dump)) {
    std::ifstream in(dump, std::ios::binary);
    std::string kept, frame_text, line;
    bool keep = true;
    while (std::getline(in, line)) {
      if (line == "ITEM: TIMESTEP") {
        if (keep) kept += frame_text;
        frame_text.clear();
        std::string step;
        std::getline(in, step);
        long long t = 0;
        try {
          t = std::stoll(step);
        } catch (const std::exception&) {
          throw FileError(dump.string() + ": ITEM: TIMESTEP followed by '" + step + "', not a step");
        }
        keep = first_step > 0 && t <= first_step;
        frame_text = line + "\n" + step + "\n";
        continue;
      }
      frame_text += line + "\n";
    }
    if (keep) kept += frame_text;
    write_file_atomic(dump, kept);
  }
  if (what_ != ParticleOutput::kDump) write_pvd(first_step);
}

void FrameSeries::write(const Particles& p, const std::vector<ContactRecord>& contacts, std::int64_t step,
                        const std::optional<std::pair<ConeGeometry, Vec3>>& cone) {
  if (what_ != ParticleOutput::kDump) {
    write_file_atomic(dir_ / step_file("particles", step, ".vtp"),
                      particles_vtp(p, frame_, coordination_numbers(contacts, p.size())));
    const auto cone_file = dir_ / step_file("cone", step, ".vtp");
    if (cone)
      write_file_atomic(cone_file, cone_vtp(cone->first, cone->second, frame_));
    else
      std::filesystem::remove(cone_file);
    write_pvd(step);
  }
  if (what_ != ParticleOutput::kVtk) {
    std::ofstream out(dir_ / "particles.dump", std::ios::app | std::ios::binary);
    out << dump_frame(p, width_x_, width_y_, height_, step, true);
    if (!out) throw FileError((dir_ / "particles.dump").string() + ": cannot append a frame");
  }
}

void FrameSeries::write_pvd(std::int64_t last_step) const {
  std::vector<mesh::PvdEntry> entries;
  if (every_ > 0)
    for (std::int64_t s = every_; s <= last_step && s > 0; s += every_) {
      const std::string pf = step_file("particles", s, ".vtp"), cf = step_file("cone", s, ".vtp");
      if (!std::filesystem::exists(dir_ / pf)) continue;
      const double t = static_cast<double>(s) * dt_;
      entries.push_back({t, 0, pf});
      if (std::filesystem::exists(dir_ / cf)) entries.push_back({t, 1, cf});
    }
  write_file_atomic(dir_ / "particles.pvd", mesh::to_pvd(entries));
}

}  // namespace granpen::dem
