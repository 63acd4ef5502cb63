#pragma once
// What `apogee size` prints (docs/theory/dispersion.md): per strategy the value of the leaf at
// which its apogee reaches the target, or why it has none (one description, kSizeFields), as JSON,
// CSV or a table.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apogee/case/sizing.hpp"
#include "apogee/io/fields.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {

//! What was asked: the leaf and the target.
struct SizeQuestion {
  std::string path;
  double target_m = 0;
};
//! One strategy's answer.
struct SizeRow {
  const SizeQuestion* question;
  const SizingResult* result;
};
std::span<const Field<SizeRow>> size_fields();

//! {"meta": ..., "target_apogee_m": H, "solve_for": PATH, "strategies": [...]}.
nlohmann::ordered_json sizing_json(const Spec& spec, const SizeQuestion& q,
                                   const std::vector<SizingResult>& results);
std::string sizing_csv(const SizeQuestion& q, const std::vector<SizingResult>& results);
std::string sizing_table(const SizeQuestion& q, const std::vector<SizingResult>& results);

}  // namespace apogee
