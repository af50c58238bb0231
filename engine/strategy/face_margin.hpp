#pragma once
// Faces of the box that only the posterior variance favours. An acquisition maximised over the box
// often ends on a face, where the variance is largest because the data lie on one side only
// (Siivola et al. 2018, "Correcting boundary over-exploration deficiencies in Bayesian
// optimization with virtual derivative sign observations"). Their remedy asserts that the utility
// falls towards the faces, which would fight a problem whose optimum lies on one (the pusher's
// best pushes mostly do: tau_x or tau_y at 1, tau_theta at 2). This rule lets the data decide: a
// coordinate of a new point on a face stays there only if the posterior mean is higher on the face
// than `margin` inside; otherwise it moves that far inside, and the acquisition is maximised again
// locally with that coordinate kept at least `margin` inside. Off by default
// (MethodOptions::face_margin has the runs): it gained on test functions whose optima lie inside
// and lost on the pusher with the campaigns' initial design.
#include <Eigen/Dense>

#include "model/latent_posterior.hpp"
#include "optimise/maximise.hpp"

namespace prefpush::engine {

// x in the unit box; margin a share of the range in [0, 0.25] (0 leaves x as it is). Coordinates
// on a face are those of on_a_face (core/types.hpp); the others are not touched.
Eigen::VectorXd off_faces_the_mean_does_not_favour(const LatentPosterior& posterior,
                                                   Eigen::VectorXd x, double margin);

// The maximum x of `acquisition` over the box, off the faces the mean does not favour: the rule
// above, then one local run of the acquisition from there (the moved coordinates within
// [margin, 1 - margin], those left on a face held, the others free), then the rule once more. x
// stacks the points of a joint acquisition, each of size point_dim.
Eigen::VectorXd off_unfavoured_faces(const LatentPosterior& posterior,
                                     const AcquisitionFn& acquisition, const Eigen::VectorXd& x,
                                     int point_dim, double margin);

}  // namespace prefpush::engine
