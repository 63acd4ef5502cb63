// The lift-off check (liftoff.hpp): thrust above the weight at launch, one message for every
// burn, and the least mass flow that lifts off.

#include "apogee/models/liftoff.hpp"

#include <fmt/format.h>

#include "apogee/core/message_text.hpp"

namespace apogee {

void check_liftoff(double thrust_N, double weight_N, std::string_view burn) {
  if (thrust_N == weight_N) {
    throw LiftoffError(
        fmt::format("{} gives a thrust at lift-off equal to the weight, {} N: it must exceed it",
                    burn, weight_N));
  }
  if (!(thrust_N > weight_N)) {
    throw LiftoffError(fmt::format("{} gives thrust {} at lift-off, not above the weight {}", burn,
                                   quantity_text(thrust_N, "N"), quantity_text(weight_N, "N")));
  }
}

void check_flow_liftoff(const PaperModel& model, double mass_flow) {
  const double thrust = mass_flow * model.v_j;
  const double weight = model.m_o * model.g;
  if (!(thrust > weight))
    check_liftoff(thrust, weight,
                  fmt::format("constant mass flow {}", quantity_text(mass_flow, "kg/s")));
}

double liftoff_mass_flow(const PaperModel& model) {
  return model.m_o * model.g / model.v_j;
}

}  // namespace apogee
