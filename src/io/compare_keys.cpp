// The keys of `apogee compare`: a pattern of dotted components matched against a field's key
// anywhere in it (what --ignore and --tol name), the tolerance of a key, and which field an
// error estimate estimates.

#include "compare_keys.hpp"

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace apogee {

namespace compare_keys {

Components split(std::string_view key) {
  Components out;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = std::min(key.find('.', start), key.size());
    const std::string_view part = key.substr(start, dot - start);
    const std::size_t bracket = std::min(part.find('['), part.size());
    out.push_back({part.substr(0, bracket), part.substr(bracket)});
    if (dot == key.size())
      return out;
    start = dot + 1;
  }
}

namespace {

bool component_matches(const Component& key, const Component& pattern) {
  return key.name == pattern.name && (pattern.indices.empty() || key.indices == pattern.indices);
}

//! A pattern's components, or none when it cannot match (empty, or a part without a name).
Components pattern_components(std::string_view pattern) {
  Components p = pattern.empty() ? Components{} : split(pattern);
  const bool named = std::all_of(p.begin(), p.end(), [](const Component& c) { return !c.name.empty(); });
  return named ? p : Components{};
}

}  // namespace

bool contains(const Components& key, const Components& pattern) {
  if (pattern.empty() || pattern.size() > key.size())
    return false;
  for (std::size_t i = 0; i + pattern.size() <= key.size(); ++i) {
    if (std::equal(pattern.begin(), pattern.end(), key.begin() + static_cast<std::ptrdiff_t>(i),
                   [](const Component& p, const Component& k) { return component_matches(k, p); }))
      return true;
  }
  return false;
}

CompiledKeys::CompiledKeys(const CompareOptions& options) : rtol_(options.rtol) {
  texts_.reserve(options.ignore.size() + options.field_rtol.size() + 1);
  texts_.emplace_back("meta.tool_version");  // always ignored
  texts_.insert(texts_.end(), options.ignore.begin(), options.ignore.end());
  for (const auto& [pattern, tolerance] : options.field_rtol)
    texts_.push_back(pattern);
  const std::size_t ignored = options.ignore.size() + 1;
  for (std::size_t i = 0; i < texts_.size(); ++i) {
    Components p = pattern_components(texts_[i]);
    if (p.empty())
      continue;
    if (i < ignored)
      ignored_.push_back(std::move(p));
    else
      tolerances_.emplace_back(std::move(p), options.field_rtol[i - ignored].second);
  }
}

bool CompiledKeys::ignored(const Components& key) const {
  return std::any_of(ignored_.begin(), ignored_.end(),
                     [&](const Components& p) { return contains(key, p); });
}

double CompiledKeys::rtol(const Components& key) const {
  double rtol = rtol_;
  std::size_t most = 0;
  for (const auto& [pattern, tolerance] : tolerances_) {
    if (pattern.size() >= most && contains(key, pattern)) {
      most = pattern.size();
      rtol = tolerance;
    }
  }
  return rtol;
}

}  // namespace compare_keys

using compare_keys::CompiledKeys;
using compare_keys::split;

bool valid_key_pattern(const std::string& pattern) {
  return !compare_keys::pattern_components(pattern).empty();
}

bool key_matches(const std::string& key, const std::string& pattern) {
  return compare_keys::contains(split(key), compare_keys::pattern_components(pattern));
}

bool is_ignored(const std::string& key, const CompareOptions& options) {
  return CompiledKeys(options).ignored(split(key));
}

double rtol_of(const std::string& key, const CompareOptions& options) {
  return CompiledKeys(options).rtol(split(key));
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
