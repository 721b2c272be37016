#include "text/tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace simtune::cli {

std::string terminal_safe(const std::string& text, bool keep_newlines) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && !(keep_newlines && ch == '\n')) || c == 0x7f) {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      out += escaped;
    } else {
      out += ch;
    }
  }
  return out;
}

std::string Table::str() const {
  std::vector<std::size_t> width(header.size(), 0);
  for (std::size_t c = 0; c < header.size(); ++c) width[c] = terminal_safe(header[c]).size();
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size() && c < width.size(); ++c)
      width[c] = std::max(width[c], terminal_safe(r[c]).size());
  std::ostringstream out;
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t c = 0; c < width.size(); ++c) {
      const std::string cell = c < cells.size() ? terminal_safe(cells[c]) : "";
      const bool right = c < right_align.size() && right_align[c];
      const std::string pad(width[c] - cell.size(), ' ');
      out << (c ? "  " : "") << (right ? pad + cell : cell + (c + 1 < width.size() ? pad : ""));
    }
    out << '\n';
  };
  line(header);
  std::vector<std::string> rule;
  for (auto w : width) rule.emplace_back(w, '-');
  line(rule);
  for (const auto& r : rows) line(r);
  return out.str();
}

std::string format_number(double v, int significant) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

std::string format_percent(double fraction) {
  if (!std::isfinite(fraction)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%+.1f %%", 100.0 * fraction);
  return buf;
}

Table report_table(const nlohmann::json& table) {
  Table t;
  if (!table.is_object() || !table.contains("header") || !table["header"].is_array() ||
      !table.contains("rows") || !table["rows"].is_array())
    return t;
  std::vector<std::string> header;
  for (const auto& h : table["header"])
    header.push_back(terminal_safe(h.is_string() ? h.get<std::string>() : h.dump()));
  std::vector<bool> numeric(header.size(), !table["rows"].empty());
  for (const auto& row : table["rows"]) {
    if (!row.is_array() || row.size() != header.size()) return {};
    std::vector<std::string> cells;
    for (std::size_t i = 0; i < row.size(); ++i) {
      const auto& v = row[i];
      if (v.is_number())
        cells.push_back(format_number(v.get<double>()));
      else if (v.is_null())
        cells.push_back("-");
      else
        cells.push_back(terminal_safe(v.is_string() ? v.get<std::string>() : v.dump()));
      if (!v.is_number() && !v.is_null()) numeric[i] = false;
    }
    t.rows.push_back(std::move(cells));
  }
  t.header = std::move(header);
  t.right_align = std::move(numeric);
  return t;
}

}  // namespace simtune::cli
