#pragma once
// DEM output that ParaView and OVITO read: particles and the cone surface as VTK PolyData in the
// one convention of mesh/vtk_writer.hpp (docs/vtk-output.md), a .pvd series with physical time,
// and LIGGGHTS/LAMMPS custom text dumps (one frame per ITEM: TIMESTEP block).
//
// The VTK frame of a DEM file: x, z horizontal with the cone axis (or the pile's disk centre)
// at x = z = 0, y = elevation above `surface_z` (the undisturbed free surface; the floor for a
// pile); the engine's (x, y, z) maps to (x - axis_x, z - surface_z, axis_y - y), a rotation, so
// vectors (velocity, force, spin, torque) keep their handedness. Dumps keep the engine's frame.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dem/system.hpp"

namespace granpen::dem {

struct VtkFrame {
  double axis_x = 0.0, axis_y = 0.0;  // the vertical axis of the file [m]
  double surface_z = 0.0;             // the engine's z written as y = 0 [m]
  std::string origin;                 // stated in the file's `origin` FieldData
};

/// Particles as .vtp: one vertex per particle with id, radius_m, velocity_m_s,
/// angular_velocity_rad_s, force_N, torque_N_m and, when `coordination` is not empty,
/// coordination_number (particle-particle contacts).
std::string particles_vtp(const Particles& p, const VtkFrame& frame,
                          const std::vector<double>& coordination = {}, bool ascii = false);
/// particles_vtp written atomically to `path`.
void write_vtp(const std::filesystem::path& path, const Particles& p, const VtkFrame& frame);

/// The cone's surface (face, shaft and top cap; `segments` around) with its tip at `tip`
/// (engine frame), as .vtp polygons in the VTK frame.
std::string cone_vtp(const ConeGeometry& g, const Vec3& tip, const VtkFrame& frame, int segments = 48);

/// Particle-particle contacts per particle from recorded contacts (System::contacts()).
std::vector<double> coordination_numbers(const std::vector<ContactRecord>& contacts, std::size_t n);

/// Which particle files `dem penetrate` writes every run.vtk_interval.
enum class ParticleOutput { kVtk, kDump, kBoth };
ParticleOutput parse_particle_output(const std::string& s);  // vtk, dump or both

/// The frames of a penetration run in `dir`: particles_<step>.vtp and cone_<step>.vtp, listed
/// with their time (step * dt) in particles.pvd, and/or frames appended to particles.dump.
/// A resumed run keeps the frames up to its first step and drops any later ones.
class FrameSeries {
 public:
  FrameSeries(std::filesystem::path dir, ParticleOutput what, double dt, std::int64_t every,
              std::int64_t first_step, VtkFrame frame, double width_x, double width_y, double height);
  /// Writes the frame of `step` (cone: its geometry and tip, if it is in the box yet).
  void write(const Particles& p, const std::vector<ContactRecord>& contacts, std::int64_t step,
             const std::optional<std::pair<ConeGeometry, Vec3>>& cone);

 private:
  std::filesystem::path dir_;
  ParticleOutput what_;
  double dt_;
  std::int64_t every_;
  VtkFrame frame_;
  double width_x_, width_y_, height_;
  void write_pvd(std::int64_t last_step) const;
};

}  // namespace granpen::dem
