#pragma once
// The contact composite: one sub-model per role, evaluated in a fixed order
//   normal (Hertz) + damping -> tangential (history, Coulomb cap) -> rolling (none | Jiang |
//   epsd3 | cdt) -> twisting (none | Jiang) -> bond (none | Eq. 6)
// Each sub-model declares its history size as data; the composite lays out the per-pair
// history record and init() rejects inconsistent combinations.
#include <string>

#include "dem/bond.hpp"
#include "dem/case.hpp"
#include "dem/hertz.hpp"
#include "dem/rolling.hpp"

namespace granpen::dem {

/// History doubles each sub-model keeps per contact.
constexpr int history_size(RollingModel m) {
  return m == RollingModel::kNone || m == RollingModel::kCdt ? 0 : 3;  // cdt keeps no history
}
constexpr int history_size(TwistingModel m) { return m == TwistingModel::kNone ? 0 : 1; }
inline constexpr int kTangentialHistory = 3;
inline constexpr int kBondHistory = 1;

/// The history record layout that ContactModel::from_spec builds for one sub-model choice, as
/// compile-time constants for the contact kernels: tangential spring, then rolling, twisting
/// (both also kept for walls), then the bond.
template <RollingModel R, bool Twist, bool Bond>
struct HistoryLayout {
  static constexpr int kOffRolling = kTangentialHistory;
  static constexpr int kOffTwisting = kOffRolling + history_size(R);
  static constexpr int kWallStride = kOffTwisting + (Twist ? history_size(TwistingModel::kJiang) : 0);
  static constexpr int kOffBond = kWallStride;
  static constexpr int kStride = kWallStride + (Bond ? kBondHistory : 0);
};

struct ContactModel {
  ElasticPair elastic;
  double xi = 0.0;            // damping parameter from e
  double mu_pp = 0.0, mu_floor = 0.0, mu_cone = 0.0;
  double chi = 0.0;
  RollingModel rolling = RollingModel::kNone;
  TwistingModel twisting = TwistingModel::kNone;
  Epsd3Params epsd3;
  BondParams bond;
  bool cohesive = false;

  // History layout (offsets into a pair's record; -1: absent).
  int stride = kTangentialHistory;
  int off_rolling = -1, off_twisting = -1, off_bond = -1;
  // Wall contacts (floor, cone) carry no bond.
  int wall_stride = kTangentialHistory;

  /// Builds the composite from case parameters; throws InputError on a bad combination.
  static ContactModel from_spec(const ContactSpec& spec);
  /// The citation keys of the sub-models in use.
  [[nodiscard]] std::vector<std::string_view> citations() const;
  /// One-line description ("hertz + tangential history + rolling jiang + twisting jiang + bond").
  [[nodiscard]] std::string describe() const;
};

}  // namespace granpen::dem
