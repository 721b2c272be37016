#pragma once
// Plain-text tables for the terminal: the CLI's, and what a stage kind prints of its result
// (spec/stage_kind.hpp), which is why they live in the core.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "simtune/export.hpp"

namespace simtune::cli {

struct SIMTUNE_API Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> right_align;  // per column; default left
  [[nodiscard]] std::string str() const;
};

SIMTUNE_API std::string format_number(double v, int significant = 6);

// A table a plugin wrote into a report as {"header": [...], "rows": [[...], ...]}: numbers
// formatted (and right-aligned), null as "-", strings made terminal-safe. Anything else (no header,
// a row of another length) gives a table without header, which callers skip.
SIMTUNE_API Table report_table(const nlohmann::json& table);

// Text from input files and plugins made safe for a terminal: control characters (escape
// sequences, carriage returns, and newlines unless `keep_newlines`) are written as \xNN, so a
// name cannot recolour, move the cursor or fake lines of output.
SIMTUNE_API std::string terminal_safe(const std::string& text, bool keep_newlines = false);
SIMTUNE_API std::string format_percent(double fraction);

}  // namespace simtune::cli
