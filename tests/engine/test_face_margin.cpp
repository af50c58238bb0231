// The face rule of strategy/face_margin.hpp: a new point stays on a face of the box only where
// the posterior mean is higher on the face than options.face_margin inside; a point moved off a
// face is then the acquisition's local maximum with that coordinate inside.
#include <gtest/gtest.h>

#include <cmath>
#include "model/ep.hpp"

#include "optimizer.hpp"
#include "serialise/optimizer_json.hpp"
#include "strategy/face_margin.hpp"
#include "testfunc/test_functions.hpp"

namespace prefpush::engine {
namespace {

// Points on a line in [0, 1] and duels each won by the first point.
LatentPosterior posterior_of_wins(const std::vector<double>& x,
                                  const std::vector<std::pair<int, int>>& wins) {
  PreferenceData data;
  data.X.resize(static_cast<Eigen::Index>(x.size()), 1);
  for (std::size_t i = 0; i < x.size(); ++i) data.X(static_cast<Eigen::Index>(i), 0) = x[i];
  for (const auto& [winner, loser] : wins) {
    data.first.push_back(winner);
    data.second.push_back(loser);
    data.outcome.push_back(Outcome::a_better);
  }
  const EpFit fit = fit_ep(data, Kernel{KernelType::se, Eigen::VectorXd::Constant(1, 0.3), 4.0}, 0);
  EXPECT_TRUE(fit.result.converged);
  return fit.posterior;
}

// In the unit square, one duel that `winner` won against `loser`.
LatentPosterior posterior_of_a_win(const Eigen::Vector2d& winner, const Eigen::Vector2d& loser) {
  PreferenceData data;
  data.X.resize(2, 2);
  data.X.row(0) = winner.transpose();
  data.X.row(1) = loser.transpose();
  data.first = {0};
  data.second = {1};
  data.outcome = {Outcome::a_better};
  return fit_ep(data, Kernel{KernelType::se, Eigen::Vector2d(0.3, 0.3), 4.0}, 0).posterior;
}

Eigen::VectorXd at(double x) {
  return Eigen::VectorXd::Constant(1, x);
}

TEST(FaceMargin, APointStaysOnTheFaceWhereTheMeanRisesToIt) {
  // 1.0 beat 0.6, which beat 0.2: the utility rises towards the face x = 1.
  const LatentPosterior post = posterior_of_wins({1.0, 0.6, 0.2}, {{0, 1}, {1, 2}});
  ASSERT_GT(post.mean(at(1.0)), post.mean(at(0.98)));
  EXPECT_EQ(off_faces_the_mean_does_not_favour(post, at(1.0), 0.02)[0], 1.0);
}

TEST(FaceMargin, APointMovesInsideWhereTheMeanFallsToTheFace) {
  // 0.7 beat both 1.0 and 0.4: the utility falls towards the face x = 1.
  const LatentPosterior post = posterior_of_wins({0.7, 1.0, 0.4}, {{0, 1}, {0, 2}});
  ASSERT_LT(post.mean(at(1.0)), post.mean(at(0.98)));
  EXPECT_DOUBLE_EQ(off_faces_the_mean_does_not_favour(post, at(1.0), 0.02)[0], 0.98);
  EXPECT_DOUBLE_EQ(off_faces_the_mean_does_not_favour(post, at(1.0), 0.1)[0], 0.9);
  // A margin of 0 keeps the acquisition's point; a point off the faces is never moved.
  EXPECT_EQ(off_faces_the_mean_does_not_favour(post, at(1.0), 0.0)[0], 1.0);
  EXPECT_EQ(off_faces_the_mean_does_not_favour(post, at(0.99), 0.02)[0], 0.99);
}

TEST(FaceMargin, OnlyTheCoordinatesOnAFaceMove) {
  // In 2-D the utility falls towards x1 = 0 and does not depend on x2 beyond its lengthscale.
  const LatentPosterior post = posterior_of_a_win({0.6, 0.5}, {0.0, 0.5});
  const Eigen::VectorXd moved =
      off_faces_the_mean_does_not_favour(post, Eigen::Vector2d(0.0, 0.37), 0.02);
  EXPECT_DOUBLE_EQ(moved[0], 0.02);
  EXPECT_EQ(moved[1], 0.37);
}

TEST(FaceMargin, TheLocalRunHoldsACoordinateWhoseBoundsMeet) {
  // -(x1 - 0.7)^2 - (x2 - 0.9)^2 with x2 held at 0.3: the maximum is (0.7, 0.3).
  const AcquisitionFn f = [](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    if (grad) *grad = Eigen::Vector2d(-2 * (x[0] - 0.7), -2 * (x[1] - 0.9));
    return -(x[0] - 0.7) * (x[0] - 0.7) - (x[1] - 0.9) * (x[1] - 0.9);
  };
  const MaximiseResult r = maximise_locally(f, Eigen::Vector2d(0.1, 0.3), Eigen::Vector2d(0, 0.3),
                                            Eigen::Vector2d(1, 0.3), 100);
  EXPECT_NEAR(r.x[0], 0.7, 1e-6);
  EXPECT_EQ(r.x[1], 0.3);
}

TEST(FaceMargin, TheAcquisitionIsMaximisedAgainWithTheMovedCoordinateInside) {
  // (0.6, 0.3) beat (1, 0.3): the mean falls towards the face x1 = 1.
  const LatentPosterior post = posterior_of_a_win({0.6, 0.3}, {1.0, 0.3});
  // An acquisition rising to x1 = 1 along the ridge x2 = 0.3 + 0.5 (1 - x1): its maximum is the
  // face's (1, 0.3), and with x1 at most 0.98 it is (0.98, 0.31).
  const AcquisitionFn ridge = [](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    const double off = x[1] - (0.3 + 0.5 * (1 - x[0]));
    if (grad) *grad = Eigen::Vector2d(1 - 10 * off, -20 * off);
    return x[0] - 10 * off * off;
  };
  const Eigen::Vector2d face(1.0, 0.3);
  ASSERT_LT(post.mean(face), post.mean(Eigen::Vector2d(0.98, 0.3)));
  // The step alone keeps the face's x2; the local run finds the ridge again.
  EXPECT_EQ(off_faces_the_mean_does_not_favour(post, face, 0.02), Eigen::Vector2d(0.98, 0.3));
  const Eigen::VectorXd x = off_unfavoured_faces(post, ridge, face, 2, 0.02);
  EXPECT_NEAR(x[0], 0.98, 1e-6);
  EXPECT_NEAR(x[1], 0.31, 1e-4);
  // Both points of a joint acquisition are checked: here the second copy of the same point.
  const AcquisitionFn twice = [&](const Eigen::VectorXd& z, Eigen::VectorXd* grad) {
    Eigen::VectorXd g1, g2;
    const double v =
        ridge(z.head(2), grad ? &g1 : nullptr) + ridge(z.tail(2), grad ? &g2 : nullptr);
    if (grad) *grad = (Eigen::VectorXd(4) << g1, g2).finished();
    return v;
  };
  const Eigen::VectorXd both =
      off_unfavoured_faces(post, twice, (Eigen::VectorXd(4) << face, face).finished(), 2, 0.02);
  EXPECT_NEAR(both[2], 0.98, 1e-6);
  EXPECT_NEAR(both[3], 0.31, 1e-4);
}

// Over a few duels of each model-based preference method on branin (whose minima are all inside
// the box), counts the new points with a coordinate on a face where the predicted cost is not
// lower than face_margin inside. With the rule there are none; without it there are some, which
// is the over-exploration the rule removes.
int points_on_faces_the_mean_does_not_favour(double face_margin) {
  const TestFunction& f = test_function("branin");
  MethodOptions o;
  o.initial_random_duels = 6;
  o.initial_design = "uniform";
  o.face_margin = face_margin;
  o.mcmc_samples = 200;
  int unfavoured = 0;
  for (const std::string method : {"la-ei", "ep-muc", "eubo", "duel-ts", "hb-ucb"}) {
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      Optimizer opt(f.space, method, o, seed);
      for (int k = 0; k < 12; ++k) {
        const Duel d = opt.next_duel();
        for (const auto& [x, known] :
             {std::pair{d.a, d.a_is_known}, std::pair{d.b, d.b_is_known}}) {
          if (known || k < o.initial_random_duels) continue;
          const Eigen::VectorXd u = f.space.to_unit(x);
          for (Eigen::Index j = 0; j < u.size(); ++j) {
            if (u[j] > 1e-9 && u[j] < 1 - 1e-9) continue;
            Eigen::VectorXd inside = u;
            inside[j] = u[j] <= 1e-9 ? 0.02 : 0.98;
            Eigen::MatrixXd both(2, u.size());
            both.row(0) = x.transpose();
            both.row(1) = f.space.from_unit(inside).transpose();
            const Prediction p = opt.predict(both);
            if (p.mean[0] >= p.mean[1]) ++unfavoured;  // the face's cost is not lower
          }
        }
        opt.tell(d.a, d.b, f.f(d.a) < f.f(d.b) ? Outcome::a_better : Outcome::b_better);
      }
    }
  }
  return unfavoured;
}

TEST(FaceMargin, TheOptionIsOffByDefaultRoundTripsAndRejectsOddValues) {
  EXPECT_EQ(MethodOptions{}.face_margin, 0.0);
  EXPECT_EQ(options_from_json(nlohmann::json{{"face_margin", 0.02}}).face_margin, 0.02);
  EXPECT_EQ(
      options_from_json(options_to_json(options_from_json({{"face_margin", 0.1}}))).face_margin,
      0.1);
  for (const double bad : {-0.01, 0.3, 1e308, std::nan("")}) {
    MethodOptions o;
    o.face_margin = bad;
    EXPECT_THROW(o.check(), std::invalid_argument) << bad;
  }
  EXPECT_THROW(options_from_json(nlohmann::json{{"face_margin", "wide"}}), std::invalid_argument);
}

TEST(FaceMargin, NoMethodProposesAFaceItsMeanDoesNotFavour) {
  EXPECT_EQ(points_on_faces_the_mean_does_not_favour(0.02), 0);
  EXPECT_GT(points_on_faces_the_mean_does_not_favour(0.0), 0);
}

}  // namespace
}  // namespace prefpush::engine
