#include "core/citations.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace granpen {
namespace {

constexpr std::array kCitations{
    Citation{"iikawa2024", "Iikawa & Katsuragi, Acta Geotechnica 19(3) 1279-1295 (2024)"},
    Citation{"kang2018", "Kang, Feng, Liu & Blumenfeld, Nat. Commun. 9, 1101 (2018)"},
    Citation{"reissner1924", "Reissner, Proc. 1st Int. Congr. Appl. Mech., Delft, 295-311 (1924)"},
    Citation{"prandtl1920", "Prandtl, Nachr. Ges. Wiss. Goettingen, Math.-Phys. Kl., 74-85 (1920)"},
    Citation{"shield1955", "Shield, Proc. R. Soc. Lond. A 233, 267-287 (1955)"},
    Citation{"coxeasonhopkins1961", "Cox, Eason & Hopkins, Phil. Trans. R. Soc. A 254, 1-45 (1961)"},
    Citation{"sokolovskii1965", "Sokolovskii, Statics of Granular Media, Pergamon (1965)"},
    Citation{"eason1960", "Eason & Shield, ZAMP 11, 33-43 (1960)"},
    Citation{"martin2005", "Martin, Proc. 11th IACMAG, Turin, vol. 4, 441-450 (2005)"},
    Citation{"bolton1993", "Bolton & Lau, Can. Geotech. J. 30, 1024-1033 (1993)"},
    Citation{"jiang2015", "Jiang, Shen, Wang, Comput. Geotech. 65, 147-163 (2015)"},
    Citation{"tsuji1992", "Tsuji, Tanaka, Ishida, Powder Technol. 71, 239-250 (1992)"},
    Citation{"otsubo2017", "Otsubo, O'Sullivan, Shire, Comput. Geotech. 86, 67-79 (2017)"},
    Citation{"kloss2012", "Kloss, Goniva, Hager, Amberger, Pirker, Prog. Comput. Fluid Dyn. 12, 140-152 (2012)"},
    Citation{"hertz1882", "Hertz, J. reine angew. Math. 92, 156-171 (1882)"},
    Citation{"mindlin1953", "Mindlin & Deresiewicz, J. Appl. Mech. 20, 327-344 (1953)"},
};

}  // namespace

const Citation& citation(std::string_view key) {
  for (const auto& c : kCitations)
    if (c.key == key) return c;
  throw std::out_of_range("unknown citation key '" + std::string(key) + "'");
}

nlohmann::json citations_json(const std::vector<std::string_view>& keys) {
  nlohmann::json out = nlohmann::json::array();
  std::vector<std::string_view> seen;
  for (auto k : keys) {
    if (std::find(seen.begin(), seen.end(), k) != seen.end()) continue;
    seen.push_back(k);
    const auto& c = citation(k);
    out.push_back({{"key", std::string(c.key)}, {"ref", std::string(c.short_form)}});
  }
  return out;
}

}  // namespace granpen
