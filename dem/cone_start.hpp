#pragma once
// The cone's start position must be free of grains: a grain the cone is placed into gets, in
// the first step, a contact force of the whole overlap and flies off (the run "diverges"). The
// check below finds such a grain before the run and names it, the overlap and the gap that
// clears the layer.
#include <optional>
#include <string>

#include "dem/cone.hpp"
#include "dem/system.hpp"

namespace granpen::dem {

struct ConeOverlap {
  std::size_t index = 0;  // into the particles
  double overlap = 0.0;   // [m] > 0: how deep the grain reaches into the cone
};

/// The grain that reaches deepest into the cone `g` with its tip at `tip` (axis +z, periodic
/// box lx x ly), or none when no grain touches it.
std::optional<ConeOverlap> deepest_cone_overlap(const Particles& p, const ConeGeometry& g,
                                                const Vec3& tip, double lx, double ly);

/// The least rise of the tip above `tip` that clears every grain (0 when none touches it).
double clearing_rise(const Particles& p, const ConeGeometry& g, const Vec3& tip, double lx, double ly);

/// Throws InputError when a grain overlaps the cone at its start position `tip`, gap = `gap`
/// above the free surface `free_surface`: one line naming the grain, its overlap and the gap
/// that clears it ("set [cone] gap = ... in CASE"). `when` says at which moment ("at the start",
/// "after the relaxation").
void require_clear_cone_start(const Particles& p, const ConeGeometry& g, const Vec3& tip, double lx,
                              double ly, double gap, double free_surface, const std::string& case_file,
                              const std::string& when);

}  // namespace granpen::dem
