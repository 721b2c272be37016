#include "errors/number_text.hpp"

#include <cstdio>

namespace simtune {

std::string short_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace simtune
