#include "joint_selection.hpp"

#include <algorithm>

#include "simtune/error.hpp"
#include "simtune/objective.hpp"

namespace simtune::objectives {

JointSelection::JointSelection(std::vector<std::string> names, const std::string& key)
    : names_(std::move(names)) {
  if (names_.size() == 1 && names_.front() == "all") names_.clear();
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == "all")
      throw ParameterError(key,
                           "'all' cannot be combined with joint names; give either 'all' "
                           "(or an empty list) or a list of joints");
    if (std::find(names_.begin(), names_.begin() + static_cast<std::ptrdiff_t>(i), names_[i]) !=
        names_.begin() + static_cast<std::ptrdiff_t>(i))
      throw ParameterError(key, "joint '" + names_[i] + "' is listed twice");
  }
}

std::vector<std::size_t> JointSelection::resolve(const Trace& trace,
                                                 const std::string& objective_name) const {
  std::vector<std::size_t> indices;
  if (names_.empty()) {
    for (std::size_t c = 0; c < trace.channels.size(); ++c) indices.push_back(c);
    return indices;
  }
  for (const auto& name : names_) {
    const std::size_t c = trace.channel_index(name);
    if (c >= trace.channels.size()) {
      std::string known;
      for (const auto& ch : trace.channels) known += (known.empty() ? "" : ", ") + ch;
      throw RuntimeFailure(objective_name + ": joint '" + name +
                           "' is not a channel of the plant; its channels are: " + known);
    }
    indices.push_back(c);
  }
  return indices;
}

std::vector<double> per_selected_joint(const std::vector<double>& values, std::size_t joints,
                                       const std::string& key, const std::string& objective_name) {
  if (values.size() == 1) return std::vector<double>(joints, values.front());
  if (values.size() != joints)
    throw RuntimeFailure(objective_name + ": '" + key + "' has " + std::to_string(values.size()) +
                         " values; expected 1 or " + std::to_string(joints) +
                         " (one per scored joint)");
  return values;
}

void check_per_joint_length(const std::vector<double>& values, const JointSelection& selection,
                            const std::string& key) {
  if (values.empty())
    throw ParameterError(key, "'" + key + "' is empty; give one value or one per joint");
  if (selection.all() || values.size() == 1) return;
  if (values.size() != selection.names().size())
    throw ParameterError(key, "'" + key + "' has " + std::to_string(values.size()) +
                                  " values; expected 1 or " +
                                  std::to_string(selection.names().size()) +
                                  " (one per joint in "
                                  "'joints')");
}

void add_joints_parameter(Schema& schema) {
  // The name the core writes the tuned joints into (cost_on: tuned_joints).
  schema.string_list(kObjectiveJointsParameter, std::vector<std::string>{},
                     "joints to score, by channel name; empty or [all] = every channel");
}

}  // namespace simtune::objectives
