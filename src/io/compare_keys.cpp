// The keys of `apogee compare`: a pattern of dotted components matched against a field's key
// anywhere in it (what --ignore and --tol name), the tolerance of a key, and which field an
// error estimate estimates.

#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "apogee/io/compare.hpp"

namespace apogee {

namespace {

//! A component of a key: its name and its array indices ("burn[2]": "burn", "[2]").
struct Component {
  std::string_view name, indices;
};

//! The dotted components of a key; nullopt if one is empty ("a..b", ".a").
std::optional<std::vector<Component>> components(std::string_view key) {
  std::vector<Component> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = std::min(key.find('.', start), key.size());
    const std::string_view part = key.substr(start, dot - start);
    const std::size_t bracket = std::min(part.find('['), part.size());
    if (bracket == 0)
      return std::nullopt;
    out.push_back({part.substr(0, bracket), part.substr(bracket)});
    if (dot == key.size())
      return out;
    start = dot + 1;
  }
}

bool component_matches(const Component& key, const Component& pattern) {
  return key.name == pattern.name && (pattern.indices.empty() || key.indices == pattern.indices);
}

//! How many components `pattern` has (0 when it matches nothing).
std::size_t specificity(const std::string& pattern) {
  const auto p = pattern.empty() ? std::nullopt : components(pattern);
  return p ? p->size() : 0;
}

}  // namespace

bool valid_key_pattern(const std::string& pattern) { return specificity(pattern) > 0; }

bool key_matches(const std::string& key, const std::string& pattern) {
  if (pattern.empty())
    return false;
  const auto p = components(pattern);
  const auto k = components(key);
  if (!p || !k || p->size() > k->size())
    return false;
  for (std::size_t i = 0; i + p->size() <= k->size(); ++i) {
    if (std::equal(p->begin(), p->end(), k->begin() + static_cast<std::ptrdiff_t>(i),
                   [](const Component& pc, const Component& kc) {
                     return component_matches(kc, pc);
                   }))
      return true;
  }
  return false;
}

bool is_ignored(const std::string& key, const CompareOptions& options) {
  auto matches = [&](const std::string& k) { return key_matches(key, k); };
  return matches("meta.tool_version") ||
         std::any_of(options.ignore.begin(), options.ignore.end(), matches);
}

double rtol_of(const std::string& key, const CompareOptions& options) {
  double rtol = options.rtol;
  std::size_t most = 0;
  for (const auto& [pattern, tolerance] : options.field_rtol) {
    const std::size_t n = specificity(pattern);
    if (n > 0 && n >= most && key_matches(key, pattern)) {
      most = n;
      rtol = tolerance;
    }
  }
  return rtol;
}

std::string estimated_key(const std::string& key) {
  static constexpr std::string_view kEstimate = "_error_estimate";
  const std::size_t last = key.rfind('.') == std::string::npos ? 0 : key.rfind('.') + 1;
  const std::size_t at = key.find(kEstimate, last);
  if (at == std::string::npos || at == last)
    return "";
  std::string x = key;
  x.erase(at, kEstimate.size());
  return x;
}

}  // namespace apogee
