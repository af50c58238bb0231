// The bench's count of proposals on a face of the box (a parameter at its bound): what the
// acquisitions' boundary over-exploration is measured with (README, "Benchmarks").
#include <gtest/gtest.h>

#include "cli/bench/bench_runner.hpp"
#include "testfunc/test_functions.hpp"

namespace {

using prefpush::bench::on_a_face;

TEST(BenchFaces, APointIsOnAFaceWhenAnyParameterIsAtEitherBound) {
  const prefpush::engine::Space& s =
      prefpush::engine::test_function("branin").space;  // [-5, 10] x [0, 15]
  EXPECT_FALSE(on_a_face(s, Eigen::Vector2d(9.42, 2.475)));
  EXPECT_TRUE(on_a_face(s, Eigen::Vector2d(10.0, 2.475)));
  EXPECT_TRUE(on_a_face(s, Eigen::Vector2d(-5.0, 7.0)));
  EXPECT_TRUE(on_a_face(s, Eigen::Vector2d(3.0, 0.0)));
  EXPECT_TRUE(on_a_face(s, Eigen::Vector2d(3.0, 15.0)));
  // A millionth of the range inside is not on the face; the unit map's roundoff is.
  EXPECT_FALSE(on_a_face(s, Eigen::Vector2d(10.0 - 15e-6, 2.475)));
  EXPECT_TRUE(on_a_face(s, s.from_unit(Eigen::Vector2d(1.0, 0.5))));
}

}  // namespace
