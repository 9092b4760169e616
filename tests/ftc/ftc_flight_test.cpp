#include <gtest/gtest.h>
TEST(Ftc, Placeholder) {}
