#pragma once
// Numbers in messages and progress lines, written alike wherever they come from.
#include <string>

namespace simtune {

// A number as six significant digits ("%.6g"): "0.1", "1.5e+06", "inf".
std::string short_number(double v);

// The one wording of a value outside what is allowed, wherever it is found (a spec, a suite, a
// plugin's parameters, a plugin's own file): "value V is out of range; allowed: A". `value` and
// `allowed` come formatted (with their unit when they have one).
std::string out_of_range_message(const std::string& value, const std::string& allowed);

}  // namespace simtune
