#pragma once
// The body point's and the joints' heights above the base ground's plane (JumpTask::
// joint_clearance), shared by the single stance's family (joint_clearance.cpp) and the
// sequence's rows (sequence/sequence_joint_clearance.cpp).
#include <cmath>
#include <string>
#include <vector>

#include "jumpopt/model/dynamics.hpp"

namespace jumpopt::trajopt::detail {

/// The body (frame 0) and each joint's frame, but a joint at the body point (a hip on the body's
/// origin): its row would repeat the body's, and two identical active rows have no unique
/// multipliers.
std::vector<int> clearanceFrames(const Model& model);

/// "body" or the joint's name: the suffix of a frame's clearance row.
std::string clearanceFrameName(const Model& model, int frame);

/// The signed distances of the frames' origins above the plane z = x tan β, n · p with
/// n = (−sin β, cos β), into f[0 .. frames.size()).
template <class S>
void frameHeights(const FrameKinematics<S>& kin, const std::vector<int>& frames, double slope,
                  S* f) {
  const double sb = std::sin(slope), cb = std::cos(slope);
  for (std::size_t i = 0; i < frames.size(); ++i)
    f[i] = -sb * kin.origin(0, frames[i]) + cb * kin.origin(1, frames[i]);
}

}  // namespace jumpopt::trajopt::detail
