#include <gtest/gtest.h>
TEST(Placeholder, pendulum) {}
