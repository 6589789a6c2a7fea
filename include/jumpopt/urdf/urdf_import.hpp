#pragma once
/// @file
/// A planar jumpopt Model from a 3D URDF robot (docs/urdf.md).
///
/// The URDF's root link becomes the body; its origin projected into the sagittal plane is the
/// body point (x, z) and its rotation about the plane's normal n̂ is the pitch alpha. Each
/// revolute or continuous joint whose axis is ±n̂ (after every rotation of the frames above it)
/// becomes a planar joint carrying its child link; fixed joints, and joints the user locks, merge
/// their child link into the parent (masses added, centres of mass combined, inertias moved by
/// the parallel-axis theorem). A link's planar inertia is n̂ᵀ C R I Rᵀ Cᵀ n̂ about the axis n̂
/// through its centre of mass, where R is the inertial frame's rotation and C the constant
/// rotation of the link frame relative to the planar frame that carries it; positions are the
/// in-plane components of C p (out-of-plane offsets do not enter the planar dynamics).
///
/// What URDF lacks comes from the options: the base's coordinate modes, the feet, the motors'
/// gear ratio and corner speed (the stall torque and no-load speed follow from
/// `<limit effort velocity>`: joint torque limit = effort, joint speed limit = velocity) and the
/// guides' friction. A URDF written by exportUrdf() carries all of it in a `<jumpopt>` element
/// (ignored by other tools), which the importer reads as the defaults of these options.
///
/// Errors are InputError naming the file, the joint or link and why: malformed XML (with its
/// line), an out-of-plane joint, a prismatic, planar or floating joint inside the tree, a mimic
/// joint, a link with two parents (a closed loop), an unknown name in the options.

#include <array>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "jumpopt/model/model.hpp"

namespace jumpopt::urdf {

/// The sagittal plane, named by its two axes (the second one is vertical: URDF's z is up).
/// xz: pitch about +y. yz: pitch about −x (so that a positive angle still turns the plane's first
/// axis toward −z, as jumpopt's angles do; see types.hpp, rotate()).
enum class SagittalPlane { XZ, YZ };

/// A point foot: a link and a point in its URDF frame, or (no point) the centre of the link's
/// collision sphere.
struct FootSpec {
  std::string name;
  std::string link;
  std::optional<Eigen::Vector3d> point;  ///< [m] in the link's URDF frame
  std::optional<FootRail> rail;
};

/// The motor of an actuated joint, beyond what `<limit effort velocity>` says.
struct MotorSpec {
  std::optional<double> gear_ratio;    ///< γ [-], default 1
  std::optional<double> corner_speed;  ///< ω_c on the motor side [rad/s]; default 0.9 ω_max
};

struct UrdfImportOptions {
  /// Names the URDF in error messages (a path, or a label for text).
  std::string file_label = "<urdf>";
  /// Default: the URDF's `<jumpopt>` element's, else xz.
  std::optional<SagittalPlane> plane;
  /// Modes of x, z, alpha (BodyAxis order); default: floating (all free).
  std::optional<std::array<BodyCoordinate, 3>> base;
  /// The feet; empty: the URDF's `<jumpopt>` feet if it has them, else none.
  std::vector<FootSpec> feet;
  /// Joints merged as fixed at this position [rad, or m for a prismatic joint].
  std::map<std::string, double> locked;
  /// Joints imported without a motor even though their limits give effort and velocity.
  std::set<std::string> passive;
  /// Per joint; the entry "" applies to every joint without its own.
  std::map<std::string, MotorSpec> motors;
  std::optional<double> gravity;    ///< [m/s²], default 9.81
  std::optional<std::string> name;  ///< the model's name, default the URDF robot's
};

/// What the import did, for `jumpopt model describe` and for the user to check.
struct ImportReport {
  std::vector<std::string> coordinates;  ///< each planar coordinate and where it came from
  std::vector<std::string> merged;       ///< links merged by fixed joints
  std::vector<std::string> locked;       ///< joints locked and at what position
  std::vector<std::string> dropped;      ///< what the planar model leaves out, and why
  std::vector<std::string> assumptions;  ///< defaults taken for what the URDF does not say
  /// All of it as indented text, one item a line.
  std::string text() const;
};

/// The planar model of a URDF (the text of a .urdf file). Returns a finalized Model whose mass
/// matrix has been checked. Throws InputError as the file comment says; `report` (may be null)
/// receives what was merged, locked, dropped and assumed.
Model importUrdf(const std::string& urdf_text, const UrdfImportOptions& options,
                 ImportReport* report = nullptr);

/// importUrdf() of a file; options.file_label is set to the path. Throws InputError for an
/// unreadable file.
Model loadUrdfFile(const std::string& path, UrdfImportOptions options,
                   ImportReport* report = nullptr);

/// Reads a command-line foot, NAME=LINK or NAME=LINK@X,Y,Z. Throws InputError (field `what`).
FootSpec parseFootSpec(const std::string& text, const std::string& what = "--foot");

}  // namespace jumpopt::urdf
