#pragma once
// Which of a trace's channels an objective scores: a list of names, or all of them.
#include <cstddef>
#include <string>
#include <vector>

#include "simtune/parameters.hpp"
#include "simtune/trace.hpp"

namespace simtune::objectives {

class JointSelection {
 public:
  // `names` empty, or the single name "all", selects every channel. Throws ParameterError(key)
  // for a repeated name.
  JointSelection(std::vector<std::string> names, const std::string& key);

  // Channel indices in the order given (trace order for "all"). Throws RuntimeFailure naming the
  // objective, the missing joint and the trace's channels when a name is not a channel.
  [[nodiscard]] std::vector<std::size_t> resolve(const Trace& trace,
                                                 const std::string& objective_name) const;
  [[nodiscard]] bool all() const { return names_.empty(); }
  [[nodiscard]] const std::vector<std::string>& names() const { return names_; }

 private:
  std::vector<std::string> names_;
};

// A per-joint list parameter (one value, or one per selected joint) expanded to `joints` values.
// Throws RuntimeFailure naming the objective and the key when the length does not fit.
std::vector<double> per_selected_joint(const std::vector<double>& values, std::size_t joints,
                                       const std::string& key, const std::string& objective_name);

// For an explicit joint list the length can be checked at construction: ParameterError(key).
void check_per_joint_length(const std::vector<double>& values, const JointSelection& selection,
                            const std::string& key);

// Declares the `joints` parameter every objective shares.
void add_joints_parameter(Schema& schema);

}  // namespace simtune::objectives
