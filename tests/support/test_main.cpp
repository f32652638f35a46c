// The test main of every host test. In the host-asan preset it arms floating-point
// traps, so an invalid operation, a division by zero or an overflow anywhere in the
// code under test kills the test instead of quietly producing inf or NaN.
#include <gtest/gtest.h>

#include <cfenv>

#include "fp_traps.hpp"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (saw::test::kFpTrapsRequested) {
    saw::test::arm_fp_traps();
  }
  return RUN_ALL_TESTS();
}
