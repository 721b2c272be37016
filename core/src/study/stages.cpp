#include "study/stages.hpp"

#include <unistd.h>

#include <iostream>

#include "simtune/study_api.hpp"
#include "study/seeds.hpp"
#include "study/study.hpp"

namespace simtune {

void StudyState::put(ResolvedSet set) {
  if (!sets.count(set.name)) set_order.push_back(set.name);
  std::string name = set.name;
  sets[name] = std::move(set);
}

std::string StageContext::tag(const std::string& detail) const {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "[" + std::string + ...
  std::string out = "[";
  out += std::to_string(index + 1);
  out += '/';
  out += std::to_string(spec->study.size());
  out += ' ';
  out += stage.kind_name();
  if (!detail.empty()) {
    out += ' ';
    out += detail;
  }
  out += ']';
  return out;
}

void StageContext::progress(const std::string& line, bool final_line) const {
  if (options.progress) {
    static const bool tty = ::isatty(STDERR_FILENO) != 0;
    if (tty) {
      std::cerr << '\r' << line << "\x1b[K";
      if (final_line) std::cerr << '\n';
    } else {
      std::cerr << line << '\n';
    }
    std::cerr.flush();
  }
  if (options.on_progress) options.on_progress(line);
  if (options.stop_requested && options.stop_requested())
    throw api::RunStopped("stopped at " + tag() +
                          "; every trial recorded so far is in the journal (resume continues)");
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Every evaluation episode of a run uses the same seed: the objective is then a deterministic
// function of the controller parameters, and tuned and baseline sets meet the same noise.
std::uint64_t episode_seed(const Spec& spec) {
  return derive_seed(spec.seed, {hash_name("episode")});
}

std::uint64_t case_episode_seed(const Spec& spec, const std::string& case_name,
                                std::int64_t seed_index) {
  return derive_seed(
      spec.seed, {hash_name("case"), hash_name(case_name), static_cast<std::uint64_t>(seed_index)});
}

std::vector<CaseEpisode> case_episodes(const StageSpec& stage, std::size_t first_factory) {
  std::vector<CaseEpisode> out;
  for (std::size_t c = 0; c < stage.cases.size(); ++c)
    for (std::int64_t k = 0; k < stage.cases[c].seeds; ++k) {
      const PlantCase& pc = stage.cases[c];
      out.push_back(
          {c, first_factory + c, k, pc.seeds == 1 ? pc.name : pc.name + "#" + std::to_string(k)});
    }
  return out;
}

}  // namespace simtune
