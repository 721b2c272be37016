#pragma once
// Expected exceptions with a message pattern, in the style of Drake's DRAKE_EXPECT_THROWS_MESSAGE:
//
//   SIMTUNE_EXPECT_THROWS_MESSAGE(load_spec(file), InputError, "spec.yaml:3:5: .*unknown key");
//
// passes when the statement throws the type (or a subclass) and what() contains a match of the
// ECMAScript regular expression (std::regex_search: anchor with ^ and $ for a whole match). It
// fails at the caller's line, naming the statement, when nothing is thrown, when another
// exception is thrown, or when the message does not match. For further checks on the exception
// (a key, the diagnostics), take it from thrown():
//
//   const auto e = simtune::testing::thrown<ParameterError>([&] { bind(bad); }, "kp_min > kp_max");
//   ASSERT_TRUE(e);
//   EXPECT_EQ(e->key(), "kp_min");
#include <gtest/gtest.h>

#include <exception>
#include <optional>
#include <regex>
#include <source_location>
#include <string>
#include <typeinfo>
#include <utility>

namespace simtune::testing {

template <class Expected, class Statement>
std::optional<Expected> thrown(Statement&& statement, const std::string& pattern,
                               const char* statement_text = "the statement",
                               std::source_location where = std::source_location::current()) {
  try {
    std::forward<Statement>(statement)();
  } catch (const Expected& e) {
    const std::string what = e.what();
    if (!std::regex_search(what, std::regex(pattern)))
      ADD_FAILURE_AT(where.file_name(), static_cast<int>(where.line()))
          << statement_text << " threw the expected exception, but its message\n  " << what
          << "\ndoes not match the pattern\n  " << pattern;
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE_AT(where.file_name(), static_cast<int>(where.line()))
        << statement_text << " threw " << typeid(e).name() << " instead of the expected "
        << typeid(Expected).name() << ": " << e.what();
    return std::nullopt;
  } catch (...) {
    ADD_FAILURE_AT(where.file_name(), static_cast<int>(where.line()))
        << statement_text << " threw something that is not a std::exception";
    return std::nullopt;
  }
  ADD_FAILURE_AT(where.file_name(), static_cast<int>(where.line()))
      << statement_text << " threw nothing; expected " << typeid(Expected).name() << " matching "
      << pattern;
  return std::nullopt;
}

}  // namespace simtune::testing

#define SIMTUNE_EXPECT_THROWS_MESSAGE(statement, exception_type, pattern) \
  static_cast<void>(                                                      \
      ::simtune::testing::thrown<exception_type>([&] { statement; }, pattern, #statement))
