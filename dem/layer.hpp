#pragma once
// Particle layers on disk: LIGGGHTS/LAMMPS text dumps (`ITEM: ATOMS id type radius x y z ...`),
// read for import (both engines start from the same packing) and written by `granpen dem pack`;
// layer statistics (packing fraction, free surface).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "dem/system.hpp"

namespace granpen::dem {

struct Layer {
  double width_x = 0.0, width_y = 0.0;  // periodic box (from the dump's BOX BOUNDS)
  std::vector<std::int64_t> id;
  std::vector<double> radius, x, y, z;
  std::size_t frame = 0, frames = 0;    // the frame read (0 = first) of the dump's frames
  std::optional<std::int64_t> timestep;  // its ITEM: TIMESTEP, if it has one
};

/// Reads frame `frame` (0 = the first ATOMS section; none: the last) of a LIGGGHTS/LAMMPS text
/// dump; every frame is checked. Throws InputError for a frame the file does not have. Columns are found by name in the
/// `ITEM: ATOMS` header (id, radius, x, y, z required; others ignored). Throws FileError
/// "<file>:<line>: ..." on malformed content.
Layer read_dump(const std::filesystem::path& path, std::optional<std::size_t> frame = std::nullopt);
/// One dump frame, rows by id, box [0, Lx) x [0, Ly) periodic and [0, height] fixed: columns
/// `id type radius x y z`, or with `dynamics` the LIGGGHTS/OVITO custom columns `id type x y z
/// vx vy vz fx fy fz omegax omegay omegaz radius`.
std::string dump_frame(const Particles& p, double width_x, double width_y, double height,
                       std::int64_t step, bool dynamics);
/// Writes dump_frame(..., false) (atomically).
void write_dump(const std::filesystem::path& path, const Particles& p, double width_x,
                double width_y, double height, std::int64_t step);

/// Particles from a layer (masses from the grain density), at rest.
Particles particles_from_layer(const Layer& layer, double density);

struct LayerStats {
  double packing_fraction = 0.0;  // mean slab solid fraction over 20-80 % of the top centre height
  double free_surface = 0.0;      // highest slab centre + dz/2 with solid fraction >= psi/2
  double top = 0.0;               // highest particle top
};

/// Slab solid fractions (dz = 0.2 mm) as in the shared LIGGGHTS benchmark's analyze.py.
LayerStats layer_stats(const Particles& p, double width_x, double width_y);

/// The deepest the cone tip may go into a layer whose free surface is at `thickness` above the
/// floor: one largest grain diameter of `p` must stay between the tip and the floor.
double max_tip_depth(const Particles& p, double thickness);
/// Throws InputError naming the stop depth, the layer thickness and the largest depth allowed
/// if `stop_depth` exceeds max_tip_depth() (the cone would press the grains onto the floor or
/// pass through it).
void require_tip_above_floor(double stop_depth, const Particles& p, double thickness);

}  // namespace granpen::dem
