#include "store/trace_csv.hpp"

#include <charconv>
#include <fstream>
#include <string>

#include "simtune/error.hpp"

namespace simtune {

void write_trace_csv(const Trace& trace, const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw RuntimeFailure("cannot write " + file.string());
  out << "time";
  for (const auto& c : trace.channels)
    out << ',' << c << ".q," << c << ".q_ref," << c << ".qd," << c << ".effort";
  for (const auto& t : trace.telemetry_names) out << ',' << t;
  for (const auto& x : trace.extra_names) out << ',' << x;
  out << '\n';
  // std::to_chars with 10 significant digits writes what "%.10g" does, without printf's format
  // parsing and locale lookups per number (13 % of a compare episode's profile before); each row
  // is assembled in one buffer and written at once.
  std::string row;
  row.reserve(32 * (1 + 4 * trace.channels.size() + trace.telemetry.size() + trace.extras.size()));
  char number[32];
  auto put = [&](double v, bool comma) {
    if (comma) row.push_back(',');
    const auto r = std::to_chars(number, number + sizeof number, v, std::chars_format::general, 10);
    row.append(number, r.ptr);
  };
  for (std::size_t k = 0; k < trace.size(); ++k) {
    row.clear();
    put(trace.time[k], false);
    for (std::size_t c = 0; c < trace.channels.size(); ++c) {
      put(trace.q[c][k], true);
      put(trace.q_ref[c][k], true);
      put(trace.qd[c][k], true);
      put(trace.effort[c][k], true);
    }
    for (const auto& s : trace.telemetry) put(s[k], true);
    for (const auto& s : trace.extras) put(s[k], true);
    row.push_back('\n');
    out.write(row.data(), static_cast<std::streamsize>(row.size()));
  }
  out.close();
  if (!out) throw RuntimeFailure("cannot write " + file.string() + " (disk full?)");
}

}  // namespace simtune
