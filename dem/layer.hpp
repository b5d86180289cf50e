#pragma once
// Particle layers on disk: LIGGGHTS/LAMMPS text dumps (`ITEM: ATOMS id type radius x y z ...`),
// read for import (both engines start from the same packing) and written by `granpen dem pack`;
// VTP (ParaView PolyData) particle files; layer statistics (packing fraction, free surface).
#include <filesystem>
#include <string>

#include "dem/system.hpp"

namespace granpen::dem {

struct Layer {
  double width_x = 0.0, width_y = 0.0;  // periodic box (from the dump's BOX BOUNDS)
  std::vector<std::int64_t> id;
  std::vector<double> radius, x, y, z;
};

/// Reads a LIGGGHTS/LAMMPS text dump (last snapshot). Columns are found by name in the
/// `ITEM: ATOMS` header (id, radius, x, y, z required; others ignored). Throws FileError
/// "<file>:<line>: ..." on malformed content.
Layer read_dump(const std::filesystem::path& path);
/// Writes `id type radius x y z` (atomically).
void write_dump(const std::filesystem::path& path, const Particles& p, double width_x,
                double width_y, double height, std::int64_t step);

/// Particles from a layer (masses from the grain density), at rest.
Particles particles_from_layer(const Layer& layer, double density);

/// Writes particles as VTP PolyData (points, radius, id, velocity), atomically.
void write_vtp(const std::filesystem::path& path, const Particles& p);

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
