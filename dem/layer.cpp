#include "dem/layer.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"

namespace granpen::dem {

Layer read_dump(const std::filesystem::path& path, std::optional<std::size_t> frame) {
  LineReader in(path, kMaxDataInputBytes, "dump");
  Layer layer;   // the frame being read
  Layer chosen;  // the frame asked for
  std::size_t frames = 0;
  std::optional<std::int64_t> timestep;
  std::string line;
  std::size_t lineno = 0;
  auto fail = [&](const std::string& why) {
    throw FileError(path.string() + ":" + std::to_string(lineno) + ": " + why);
  };
  auto next = [&] {
    const bool ok = in.next(line);
    lineno = in.line_number();
    return ok;
  };
  // The count of the last "ITEM: NUMBER OF ATOMS" (and its line), checked against the rows of
  // the ATOMS section that follows it: a truncated or padded dump is refused.
  std::optional<long long> declared;
  std::size_t declared_line = 0;
  auto check_count = [&] {
    if (declared && static_cast<std::size_t>(*declared) != layer.id.size())
      throw FileError(path.string() + ":" + std::to_string(declared_line) +
                      ": ITEM: NUMBER OF ATOMS declares " + std::to_string(*declared) +
                      " atoms, the ITEM: ATOMS section that follows has " +
                      std::to_string(layer.id.size()) + " rows");
  };
  bool have_box = false, have_atoms = false;
  bool pending = false;  // `line` holds an ITEM line read at the end of an ATOMS section
  while (pending || next()) {
    pending = false;
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      if (!next()) fail("the timestep is missing");
      std::istringstream ss(line);
      long long t = -1;
      std::string rest;
      if (!(ss >> t) || (ss >> rest)) fail("expected a whole timestep, found '" + line + "'");
      timestep = t;
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      double lo[3], hi[3];
      for (int d = 0; d < 3; ++d) {
        if (!next()) fail("box bounds end early");
        std::istringstream ss(line);
        if (!(ss >> lo[d] >> hi[d])) fail("expected two numbers for the box bounds");
      }
      if (std::abs(lo[0]) > 1e-12 || std::abs(lo[1]) > 1e-12)
        fail("box must start at x = y = 0 (granpen's periodic box is [0, Lx) x [0, Ly))");
      layer.width_x = hi[0] - lo[0];
      layer.width_y = hi[1] - lo[1];
      have_box = true;
    } else if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      if (!next()) fail("the number of atoms is missing");
      std::istringstream ss(line);
      long long n = -1;
      std::string rest;
      if (!(ss >> n) || n < 0 || (ss >> rest)) fail("expected a whole number of atoms, found '" + line + "'");
      declared = n;
      declared_line = lineno;
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      std::istringstream hs(line.substr(11));
      std::vector<std::string> cols;
      for (std::string c; hs >> c;) cols.push_back(c);
      auto col = [&](const std::string& name) {
        auto it = std::find(cols.begin(), cols.end(), name);
        if (it == cols.end()) fail("dump has no column '" + name + "'");
        return static_cast<std::size_t>(it - cols.begin());
      };
      const std::size_t ci = col("id"), cr = col("radius"), cx = col("x"), cy = col("y"), cz = col("z");
      layer.id.clear(); layer.radius.clear(); layer.x.clear(); layer.y.clear(); layer.z.clear();
      std::vector<double> v(cols.size());
      while (next()) {
        if (line.rfind("ITEM:", 0) == 0) {
          pending = true;
          break;
        }
        if (line.find_first_not_of(" \t") == std::string::npos) continue;
        std::istringstream ss(line);
        for (auto& x : v)
          if (!(ss >> x)) fail("expected " + std::to_string(cols.size()) + " numbers");
        if (!(v[cr] > 0.0) || !std::isfinite(v[cx] + v[cy] + v[cz])) fail("bad radius or position");
        // Ids are whole numbers in [0, 2^53] (exact in a double); anything else, e.g. 8.9e94,
        // cannot be converted to an integer (found by fuzz/dump_fuzz.cpp).
        if (!(v[ci] >= 0.0 && v[ci] <= 9007199254740992.0) || v[ci] != std::floor(v[ci]))
          fail("bad id (a whole number in [0, 2^53] expected)");
        layer.id.push_back(static_cast<std::int64_t>(v[ci]));
        layer.radius.push_back(v[cr]);
        layer.x.push_back(v[cx]);
        layer.y.push_back(v[cy]);
        layer.z.push_back(v[cz]);
      }
      check_count();
      declared.reset();
      have_atoms = true;
      if (!frame || *frame == frames) {
        chosen = layer;
        chosen.frame = frames;
        chosen.timestep = timestep;
        if (!have_box) throw FileError(path.string() + ": no 'ITEM: BOX BOUNDS' section before frame " +
                                       std::to_string(frames));
      }
      ++frames;
      timestep.reset();
    }
  }
  if (!have_box) throw FileError(path.string() + ": no 'ITEM: BOX BOUNDS' section");
  if (!have_atoms) throw FileError(path.string() + ": no atoms");
  if (frame && *frame >= frames)
    throw InputError("--frame " + std::to_string(*frame) + ": " + path.string() + " has " +
                     std::to_string(frames) + " frame(s), numbered 0 to " + std::to_string(frames - 1));
  if (chosen.id.empty()) throw FileError(path.string() + ": no atoms in frame " + std::to_string(chosen.frame));
  chosen.frames = frames;
  return chosen;
}

std::string dump_frame(const Particles& p, double width_x, double width_y, double height,
                       std::int64_t step, bool dynamics) {
  std::ostringstream out;
  out.precision(10);
  out << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n" << p.size()
      << "\nITEM: BOX BOUNDS pp pp ff\n0 " << width_x << "\n0 " << width_y << "\n0 " << height
      << (dynamics ? "\nITEM: ATOMS id type x y z vx vy vz fx fy fz omegax omegay omegaz radius\n"
                   : "\nITEM: ATOMS id type radius x y z\n");
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&p](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  for (const std::size_t i : order) {
    if (!dynamics) {
      out << p.id[i] << " 1 " << p.radius[i] << " " << p.x[i] << " " << p.y[i] << " " << p.z[i] << "\n";
      continue;
    }
    out << p.id[i] << " 1 " << p.x[i] << " " << p.y[i] << " " << p.z[i] << " " << p.vx[i] << " "
        << p.vy[i] << " " << p.vz[i] << " " << p.fx[i] << " " << p.fy[i] << " " << p.fz[i] << " "
        << p.wx[i] << " " << p.wy[i] << " " << p.wz[i] << " " << p.radius[i] << "\n";
  }
  return out.str();
}

void write_dump(const std::filesystem::path& path, const Particles& p, double width_x,
                double width_y, double height, std::int64_t step) {
  write_file_atomic(path, dump_frame(p, width_x, width_y, height, step, false));
}

Particles particles_from_layer(const Layer& layer, double density) {
  Particles p;
  for (std::size_t k = 0; k < layer.id.size(); ++k) {
    const double r = layer.radius[k];
    p.add(layer.id[k], r, density * 4.0 / 3.0 * std::numbers::pi * r * r * r,
          {layer.x[k], layer.y[k], layer.z[k]});
  }
  return p;
}

LayerStats layer_stats(const Particles& p, double width_x, double width_y) {
  constexpr double kSlab = 2.0e-4;  // dz of the shared benchmark's analyze.py
  LayerStats s;
  if (p.size() == 0) return s;
  double zc_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    s.top = std::max(s.top, p.z[i] + p.radius[i]);
    zc_max = std::max(zc_max, p.z[i]);
  }
  const auto nslab = static_cast<std::size_t>(std::ceil(s.top / kSlab)) + 1;
  std::vector<double> vol(nslab, 0.0);
  auto cap = [](double r, double u) { return r * r * u - u * u * u / 3.0; };
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i], zc = p.z[i];
    const auto k0 = static_cast<std::size_t>(std::max(0.0, std::floor((zc - r) / kSlab)));
    const auto k1 = std::min(nslab - 1, static_cast<std::size_t>(std::max(0.0, std::floor((zc + r) / kSlab))));
    for (std::size_t k = k0; k <= k1; ++k) {
      const double a = static_cast<double>(k) * kSlab, b = a + kSlab;
      const double u1 = std::clamp(a - zc, -r, r), u2 = std::clamp(b - zc, -r, r);
      vol[k] += std::numbers::pi * (cap(r, u2) - cap(r, u1));
    }
  }
  const double slab_volume = width_x * width_y * kSlab;
  double sum = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < nslab; ++k) {
    const double mid = (static_cast<double>(k) + 0.5) * kSlab;
    if (mid > 0.2 * zc_max && mid < 0.8 * zc_max) { sum += vol[k] / slab_volume; ++count; }
  }
  s.packing_fraction = count > 0 ? sum / count : 0.0;
  for (std::size_t k = 0; k < nslab; ++k)
    if (vol[k] / slab_volume >= 0.5 * s.packing_fraction)
      s.free_surface = (static_cast<double>(k) + 0.5) * kSlab + 0.5 * kSlab;
  return s;
}

double max_tip_depth(const Particles& p, double thickness) {
  double largest = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) largest = std::max(largest, 2.0 * p.radius[i]);
  return thickness - largest;
}

void require_tip_above_floor(double stop_depth, const Particles& p, double thickness) {
  const double allowed = max_tip_depth(p, thickness);
  if (stop_depth <= allowed) return;
  throw InputError("stop depth " + format_number(stop_depth * 1e3) +
                   " mm: the cone tip would reach the floor; the layer is " +
                   format_number(thickness * 1e3) + " mm thick (free surface) and the largest "
                   "depth allowed is " + format_number(std::max(allowed, 0.0) * 1e3) +
                   " mm (one largest grain diameter, " + format_number((thickness - allowed) * 1e3) +
                   " mm, above the floor); give --allow-floor-contact to run it anyway");
}

}  // namespace granpen::dem
