#pragma once
// Validated parameters from a few given values, the rest filled with the schema's defaults as the
// core would (complete() also checks types, bounds and choices).
#include <string>
#include <utility>
#include <vector>

#include "simtune/parameters.hpp"

namespace simtune::testing {

using Settings = std::vector<std::pair<std::string, Value>>;

inline Parameters make_parameters(const Schema& schema, const Settings& given) {
  Parameters p;
  for (const auto& [name, value] : given) p.set(name, value);
  return complete(schema, std::move(p));
}

}  // namespace simtune::testing
