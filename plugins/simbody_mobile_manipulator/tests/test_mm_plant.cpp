#include <gtest/gtest.h>
TEST(Placeholder, plant) {}
