#pragma once
// Plain-text tables for the terminal.
#include <string>
#include <vector>

namespace simtune::cli {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> right_align;  // per column; default left
  [[nodiscard]] std::string str() const;
};

std::string format_number(double v, int significant = 6);
std::string format_percent(double fraction);

}  // namespace simtune::cli
