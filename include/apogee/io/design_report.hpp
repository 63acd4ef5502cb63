#pragma once
// The outputs of `apogee dispersion` and `apogee size` (README "Dispersion and sizing"): JSON
// documents with the spec's meta, CSV tables, and the dispersion's samples (JSON Lines or CSV).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apogee/case/dispersion.hpp"
#include "apogee/case/sizing.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {

inline constexpr const char* kDispersionSchema = "apogee.dispersion";
inline constexpr const char* kSizeSchema = "apogee.size";

//! The dispersion's settings as the output's meta states them.
struct DispersionRun {
  const DispersionSettings& settings;
  std::vector<std::pair<Strategy, RobustBurn>> robust;  //!< --robust, per strategy
};

//! {"meta": ..., "strategies": [...]}: per strategy its decision, nominal apogee, sample and
//! failure counts, and the statistics of the apogee and the peak loads.
nlohmann::ordered_json dispersion_json(const Spec& spec, const DispersionRun& run,
                                       const DispersionResult& r);
//! One row per strategy and quantity (apogee_m, max_dynamic_pressure_Pa, max_acceleration_m_s2).
std::string dispersion_csv(const DispersionResult& r);
//! The samples, one per line (JSON Lines) or row (CSV, with a header): index, the varied
//! values, and per strategy the apogee, the peak loads and the error of a failed sample.
std::string samples_jsonl(const DispersionResult& r);
std::string samples_csv(const DispersionResult& r);

//! {"meta": ..., "target_apogee_m": H, "solve_for": PATH, "strategies": [...]}.
nlohmann::ordered_json sizing_json(const Spec& spec, const std::string& path, double target_m,
                                   const std::vector<SizingResult>& results);
std::string sizing_csv(const std::string& path, double target_m,
                       const std::vector<SizingResult>& results);

}  // namespace apogee
