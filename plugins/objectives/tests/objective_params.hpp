#pragma once
// Validated parameters for an objective from a few given values (defaults filled by the core).
#include <string>
#include <utility>
#include <vector>

#include "simtune/parameters.hpp"

namespace simtune::testing {

inline Parameters make_params(const Schema& schema,
                              const std::vector<std::pair<std::string, Value>>& given) {
  Parameters p;
  for (const auto& [name, value] : given) p.set(name, value);
  return complete(schema, std::move(p));
}

}  // namespace simtune::testing
