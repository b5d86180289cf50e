#pragma once
// The references granpen's models come from, keyed to docs/references.bib. Summaries and
// reports list the keys (and short forms) of the models they used.
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace granpen {

struct Citation {
  std::string_view key;    // BibTeX key in docs/references.bib
  std::string_view short_form;
};

/// The short form of a known key; throws std::out_of_range for an unknown key (a programming error).
const Citation& citation(std::string_view key);

/// JSON array [{"key": ..., "ref": ...}] for the given keys, in order, without repeats.
nlohmann::json citations_json(const std::vector<std::string_view>& keys);

}  // namespace granpen
