#pragma once
// Numbers in messages and progress lines, written alike wherever they come from.
#include <string>

namespace simtune {

// A number as six significant digits ("%.6g"): "0.1", "1.5e+06", "inf".
std::string short_number(double v);

}  // namespace simtune
