#include "store/summary_file.hpp"

#include <fstream>
#include <system_error>

#include "simtune/error.hpp"

namespace simtune {

void write_summary_file(const std::filesystem::path& dir, const nlohmann::json& summary) {
  const std::filesystem::path tmp = dir / "summary.json.tmp";
  const std::filesystem::path file = dir / "summary.json";
  {
    std::ofstream out(tmp);
    out << summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    out.close();
    if (!out) throw RuntimeFailure("cannot write " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw RuntimeFailure("cannot replace " + file.string() + ": " + ec.message());
}

}  // namespace simtune
