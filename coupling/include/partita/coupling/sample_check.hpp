#pragma once
// Validation of received field samples: a sample that fails any check is reported to
// the coordinator and never reaches a solver.
#include <cstdint>
#include <optional>
#include <string>

#include "partitaPubSubTypes.h"

namespace partita {

struct ExpectedSample {
  std::string run_id;
  std::string topic;
  std::string mesh_id;
  std::string producer;
  std::uint32_t count = 0;
  std::uint32_t components = 0;
  std::uint32_t step = 0;       // time level the consumer is at
  std::uint32_t iteration = 0;
};

// Returns a message naming the topic, mesh, producer, time level and the problem, or
// nothing when the sample is fit to use. Samples from an earlier (step, iteration) than
// the consumer's are stale; samples more than one step ahead cannot exist in lock step.
std::optional<std::string> check_sample(const ::partita::contract::FieldSample& sample,
                                        const ExpectedSample& expected);

}  // namespace partita
