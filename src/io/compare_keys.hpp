#pragma once
// The keys of `apogee compare` as the comparator uses them: a key cut into its components once,
// the options' patterns (--ignore, the bookkeeping, --tol) parsed once. Not part of the API
// (include/apogee/io/compare.hpp is: key_matches, is_ignored, rtol_of).

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "apogee/io/compare.hpp"

namespace apogee::compare_keys {

//! A component of a key: its name and its array indices ("burn[2]": "burn", "[2]").
struct Component {
  std::string_view name, indices;
};
using Components = std::vector<Component>;

//! The dotted components of `key` (views into it); a part may be empty ("a..b").
Components split(std::string_view key);
//! True if the components of `pattern` are consecutive components of `key` (a pattern component
//! without indices matching any indices).
bool contains(const Components& key, const Components& pattern);

//! What CompareOptions ignore and with what tolerance, parsed once.
class CompiledKeys {
 public:
  explicit CompiledKeys(const CompareOptions& options);
  ~CompiledKeys() = default;
  CompiledKeys(const CompiledKeys&) = delete;  // the components view into texts_
  CompiledKeys& operator=(const CompiledKeys&) = delete;
  CompiledKeys(CompiledKeys&&) = delete;
  CompiledKeys& operator=(CompiledKeys&&) = delete;
  bool ignored(const Components& key) const;
  //! The relative tolerance of the most specific matching --tol (most components, then the
  //! last given), else the options' rtol.
  double rtol(const Components& key) const;

 private:
  double rtol_;
  std::vector<std::string> texts_;  // the patterns, never changed once parsed
  std::vector<Components> ignored_;
  std::vector<std::pair<Components, double>> tolerances_;
};

}  // namespace apogee::compare_keys
