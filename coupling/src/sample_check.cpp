#include "partita/coupling/sample_check.hpp"

#include <fmt/format.h>

#include <cmath>

namespace partita {

std::optional<std::string> check_sample(const contract::FieldSample& s, const ExpectedSample& e) {
  const auto& tag = s.tag();
  const std::string what = fmt::format("rejected sample on {} mesh '{}' from '{}' tagged step {} iteration {}",
                                       e.topic, s.mesh_id(), s.producer(), tag.step(), tag.iteration());
  if (tag.run_id() != e.run_id) return fmt::format("{}: run id '{}', expected '{}'", what, tag.run_id(), e.run_id);
  if (s.producer() != e.producer)
    return fmt::format("{}: the run plan names '{}' as its producer", what, e.producer);
  if (s.components() != e.components)
    return fmt::format("{}: {} components per point, expected {}", what, s.components(), e.components);
  const std::size_t expected_size = std::size_t{e.count} * e.components;
  if (s.values().size() != expected_size)
    return fmt::format("{}: {} values, expected {} ({} points x {} components)", what, s.values().size(),
                       expected_size, e.count, e.components);
  for (std::size_t i = 0; i < s.values().size(); ++i)
    if (!std::isfinite(s.values()[i]))
      return fmt::format("{}: value {} (point {}, component {}) is {}", what, i, i / e.components,
                         i % e.components, std::isnan(s.values()[i]) ? "NaN" : "infinite");
  if (!std::isfinite(tag.time())) return fmt::format("{}: time is not finite", what);
  const bool stale = tag.step() < e.step || (tag.step() == e.step && tag.iteration() < e.iteration);
  if (stale)
    return fmt::format("{}: stale, the consumer is at step {} iteration {}", what, e.step, e.iteration);
  if (tag.step() > e.step + 1)
    return fmt::format("{}: from the future, the consumer is at step {}", what, e.step);
  return std::nullopt;
}

}  // namespace partita
