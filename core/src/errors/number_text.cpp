#include "errors/number_text.hpp"

#include <cstdio>

namespace simtune {

std::string short_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string out_of_range_message(const std::string& value, const std::string& allowed) {
  // Built with append() rather than a chain of operator+ (GCC 12 -Wrestrict false positive).
  std::string out = "value ";
  out.append(value).append(" is out of range; allowed: ").append(allowed);
  return out;
}

}  // namespace simtune
