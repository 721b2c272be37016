// Schemas: declarations are unique.
#include "simtune/parameters.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "expect_throws.hpp"

namespace simtune {
namespace {

TEST(Schema, RefusesADuplicateParameterName) {
  Schema s;
  s.real("kp", 1.0, "proportional gain");
  s.real_list("kd", std::vector<double>{0.0}, "derivative gain");
  SIMTUNE_EXPECT_THROWS_MESSAGE(s.real("kp", 2.0, "again"), std::logic_error,
                                "^duplicate parameter 'kp'$");
  SIMTUNE_EXPECT_THROWS_MESSAGE(s.boolean("kd", false, "another type, same name"), std::logic_error,
                                "duplicate parameter 'kd'");
  // The first declarations stand unchanged.
  ASSERT_EQ(s.params().size(), 2u);
  EXPECT_EQ(std::get<double>(s.find("kp")->default_value), 1.0);
  EXPECT_EQ(s.find("kd")->type, ParamType::kRealList);
}

}  // namespace
}  // namespace simtune
