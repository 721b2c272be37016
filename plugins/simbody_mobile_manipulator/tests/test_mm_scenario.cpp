#include <gtest/gtest.h>
TEST(Placeholder, scenario) {}
