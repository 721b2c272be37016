// The trace CSV: a header naming every column, then one row per sample whose numbers are what
// printf's "%.10g" writes (the format the report script and users' tools read), for ordinary,
// tiny, huge, negative-zero and non-finite values.
#include "store/trace_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace simtune {
namespace {

std::string printf_g10(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

TEST(TraceCsv, HeaderNamesEveryColumnAndNumbersMatchPrintfG10) {
  const double values[] = {0.0,
                           -0.0,
                           1.0 / 3.0,
                           -2.5e-300,
                           6.02214076e23,
                           1e-5,
                           123456789012.0,
                           0.1 + 0.2,
                           std::numeric_limits<double>::infinity(),
                           std::nan("")};
  Trace trace;
  trace.channels = {"pan"};
  trace.telemetry_names = {"pan.kp"};
  trace.extra_names = {"base_x"};
  trace.q.resize(1);
  trace.qd.resize(1);
  trace.q_ref.resize(1);
  trace.effort.resize(1);
  trace.telemetry.resize(1);
  trace.extras.resize(1);
  for (std::size_t k = 0; k < std::size(values); ++k) {
    trace.time.push_back(static_cast<double>(k) * 1e-3);
    trace.q[0].push_back(values[k]);
    trace.q_ref[0].push_back(-values[k]);
    trace.qd[0].push_back(values[k] * 7);
    trace.effort[0].push_back(values[k] / 3);
    trace.telemetry[0].push_back(values[k] + 1);
    trace.extras[0].push_back(values[k] * 1e-7);
  }
  const auto file = std::filesystem::temp_directory_path() / "simtune_trace_csv_test.csv";
  write_trace_csv(trace, file);
  std::ifstream in(file);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "time,pan.q,pan.q_ref,pan.qd,pan.effort,pan.kp,base_x");
  for (std::size_t k = 0; k < std::size(values); ++k) {
    ASSERT_TRUE(std::getline(in, line)) << "row " << k;
    const double v = values[k];
    const std::string expected = printf_g10(static_cast<double>(k) * 1e-3) + "," + printf_g10(v) +
                                 "," + printf_g10(-v) + "," + printf_g10(v * 7) + "," +
                                 printf_g10(v / 3) + "," + printf_g10(v + 1) + "," +
                                 printf_g10(v * 1e-7);
    EXPECT_EQ(line, expected) << "row " << k;
  }
  EXPECT_FALSE(std::getline(in, line)) << "one row per sample";
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace simtune
