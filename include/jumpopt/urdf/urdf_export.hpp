#pragma once
/// @file
/// A jumpopt robot as URDF (docs/urdf.md), for viewers and other tools, and back (importUrdf()).

#include <string>

#include "jumpopt/model/model.hpp"

namespace jumpopt::urdf {

/// The URDF text of a finalized model, in the x–z plane: one link per frame (the body is the
/// root), one joint per planar joint (revolute about +y, `continuous` when unlimited) with
/// `<limit effort="γ τ_max" velocity="ω_max / γ">` for an actuated one, inertials (the planar
/// inertia as iyy, and as ixx and izz, which the plane does not determine), simple visuals
/// (a box for the body, a cylinder along each link, a sphere at each foot, also as its
/// collision) and a `<jumpopt>` element with what URDF cannot say (the base's coordinate modes,
/// the motors, the feet and their rails, link lengths, gravity), so that importUrdf() gives the
/// same model back.
std::string exportUrdf(const Model& model);

}  // namespace jumpopt::urdf
