#pragma once
// Names from specs and suites that become file or folder names (the run folder out/<name>, the
// compare traces traces/compare_<set>.csv, out/bench-<suite>): each must be one safe path
// component, so that no name can write outside its run folder or be read as an option.
#include <string>

namespace simtune {

// Why `name` cannot be used as one file name component, or "" when it can.
inline std::string file_name_problem(const std::string& name) {
  if (name.empty()) return "the name is empty";
  if (name == "." || name == "..") return "'" + name + "' names a folder, not a file";
  if (name.size() > 200) return "the name is longer than 200 characters";
  if (name.front() == '-') return "the name starts with '-' (it would read as an option)";
  for (const char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '/' || ch == '\\') return "the name contains '" + std::string(1, ch) + "'";
    if (c < 0x20 || c == 0x7f)
      return "the name contains the control character " + std::to_string(c) +
             " (escapes, newlines and tabs are not allowed)";
  }
  return "";
}

// The message for a name that cannot become a file name: why, and what is allowed.
inline std::string file_name_error(const std::string& what, const std::string& why) {
  return why + "; " + what +
         " becomes a file name, so it is one path component: no '/', '\\', '.' or '..' alone, "
         "no control characters, no leading '-'";
}

}  // namespace simtune
