#include "dem/contact_model.hpp"

#include "core/error.hpp"

namespace granpen::dem {

ContactModel ContactModel::from_spec(const ContactSpec& s) {
  ContactModel m;
  m.elastic = elastic_pair(s.youngs_modulus, s.poisson_ratio);
  m.xi = damping_xi(s.restitution);
  m.mu_pp = s.friction_pp;
  m.mu_floor = s.friction_floor;
  m.mu_cone = s.friction_cone;
  m.chi = s.chi;
  m.rolling = s.rolling;
  m.twisting = s.twisting;
  m.epsd3 = {s.epsd3_mu_r, s.epsd3_stiffness, s.epsd3_damping};
  m.cohesive = s.cohesion > 0.0;
  if (m.cohesive) {
    if (s.friction_pp <= 0.0)
      throw InputError("bond (Eq. 6, C = " + format_number(s.cohesion) +
                       " Pa) needs tangential friction mu_gg > 0: the attraction is C / mu_gg");
    m.bond = {s.cohesion / s.friction_pp, s.bond_range};
  }
  if (m.rolling == RollingModel::kEpsd3 && m.epsd3.mu_r <= 0.0 && m.epsd3.damping > 0.0)
    throw InputError("rolling epsd3 with mu_r = 0 but damping eta_r > 0: the epsd3 damping "
                     "scales with k_r = 0; set contact.epsd3_mu_r > 0 or rolling_model = \"none\"");
  int off = kTangentialHistory;
  if (history_size(m.rolling) > 0) { m.off_rolling = off; off += history_size(m.rolling); }
  if (history_size(m.twisting) > 0) { m.off_twisting = off; off += history_size(m.twisting); }
  m.wall_stride = off;
  if (m.cohesive) { m.off_bond = off; off += kBondHistory; }
  m.stride = off;
  return m;
}

std::vector<std::string_view> ContactModel::citations() const {
  std::vector<std::string_view> keys{"iikawa2024", "hertz1882", "mindlin1953", "kloss2012"};
  if (rolling == RollingModel::kJiang || twisting == TwistingModel::kJiang) keys.push_back("jiang2015");
  if (cohesive) keys.push_back("tsuji1992");
  return keys;
}

std::string ContactModel::describe() const {
  std::string d = "hertz + tangential history";
  d += " + rolling " + std::string(to_string(rolling));
  d += " + twisting " + std::string(to_string(twisting));
  d += cohesive ? " + bond (Eq. 6)" : " + no bond";
  return d;
}

}  // namespace granpen::dem
