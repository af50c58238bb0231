#include "strategy/face_margin.hpp"

#include "core/types.hpp"

namespace prefpush::engine {
namespace {

Eigen::VectorXd each_point_off_faces(const LatentPosterior& posterior, Eigen::VectorXd x,
                                     int point_dim, double margin) {
  for (Eigen::Index start = 0; start + point_dim <= x.size(); start += point_dim)
    x.segment(start, point_dim) =
        off_faces_the_mean_does_not_favour(posterior, x.segment(start, point_dim), margin);
  return x;
}

}  // namespace

Eigen::VectorXd off_faces_the_mean_does_not_favour(const LatentPosterior& posterior,
                                                   Eigen::VectorXd x, double margin) {
  if (!(margin > 0)) return x;
  // A move changes the mean along the other faces the point is on, so the test is repeated until
  // every coordinate left on a face passes it at the final point (each move leaves a face for
  // good, so at most dim passes).
  for (bool moved = true; moved;) {
    moved = false;
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      if (!on_a_face(x[j])) continue;
      Eigen::VectorXd inside = x;
      inside[j] = x[j] < 0.5 ? margin : 1 - margin;
      if (posterior.mean(inside) >= posterior.mean(x)) x = std::move(inside), moved = true;
    }
  }
  return x;
}

Eigen::VectorXd off_unfavoured_faces(const LatentPosterior& posterior,
                                     const AcquisitionFn& acquisition, const Eigen::VectorXd& x,
                                     int point_dim, double margin) {
  const Eigen::VectorXd stepped = each_point_off_faces(posterior, x, point_dim, margin);
  if (stepped == x) return x;
  // Stepping in along one coordinate leaves the others where the face's maximum had them.
  Eigen::VectorXd lower = Eigen::VectorXd::Zero(x.size()), upper = Eigen::VectorXd::Ones(x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    if (stepped[j] != x[j])
      lower[j] = margin, upper[j] = 1 - margin;
    else if (on_a_face(x[j]))
      lower[j] = upper[j] = x[j];
  }
  const MaximiseResult local = maximise_locally(acquisition, stepped, lower, upper, 100);
  const Eigen::VectorXd best = local.value > acquisition(stepped, nullptr) ? local.x : stepped;
  return each_point_off_faces(posterior, best, point_dim, margin);
}

}  // namespace prefpush::engine
