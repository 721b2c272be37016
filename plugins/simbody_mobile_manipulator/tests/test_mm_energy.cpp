#include <gtest/gtest.h>
TEST(Placeholder, energy) {}
