#include "store/trace_csv.hpp"

#include <cstdio>
#include <fstream>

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
  char buf[32];
  auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.10g", v);
    out << buf;
  };
  for (std::size_t k = 0; k < trace.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.10g", trace.time[k]);
    out << buf;
    for (std::size_t c = 0; c < trace.channels.size(); ++c) {
      put(trace.q[c][k]);
      put(trace.q_ref[c][k]);
      put(trace.qd[c][k]);
      put(trace.effort[c][k]);
    }
    for (const auto& s : trace.telemetry) put(s[k]);
    for (const auto& s : trace.extras) put(s[k]);
    out << '\n';
  }
}

}  // namespace simtune
