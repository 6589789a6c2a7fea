#pragma once
// Declares the instantiations that src/model/dynamics.cpp provides, so that users of dynamics.hpp
// compile none of the template bodies themselves. Included at the end of dynamics.hpp.

#define JUMPOPT_DYNAMICS_INSTANTIATIONS(PREFIX, S)                                                \
  PREFIX template FrameKinematics<S> forwardKinematics(const ModelTpl<S>&, const DofVector<S>&,   \
                                                       const DofVector<S>&);                      \
  PREFIX template Vec2<S> pointPosition(const FrameKinematics<S>&, const FramePoint<S>&);         \
  PREFIX template Vec2<S> pointVelocity(const FrameKinematics<S>&, const FramePoint<S>&);         \
  PREFIX template PointJacobian<S> pointJacobian(const ModelTpl<S>&, const FrameKinematics<S>&,   \
                                                 const FramePoint<S>&);                           \
  PREFIX template Vec2<S> pointBiasAcceleration(const ModelTpl<S>&, const FrameKinematics<S>&,    \
                                                const FramePoint<S>&);                            \
  PREFIX template Vec2<S> comPosition(const ModelTpl<S>&, const FrameKinematics<S>&);             \
  PREFIX template Vec2<S> comVelocity(const ModelTpl<S>&, const FrameKinematics<S>&);             \
  PREFIX template PointJacobian<S> comJacobian(const ModelTpl<S>&, const FrameKinematics<S>&);    \
  PREFIX template DofMatrix<S> massMatrix(const ModelTpl<S>&, const FrameKinematics<S>&);         \
  PREFIX template DofVector<S> nonlinearEffects(const ModelTpl<S>&, const FrameKinematics<S>&);   \
  PREFIX template void massMatrixAndNonlinearEffects(const ModelTpl<S>&,                          \
                                                     const FrameKinematics<S>&, DofMatrix<S>&,    \
                                                     DofVector<S>&);                              \
  PREFIX template DofVector<S> gravityForces(const ModelTpl<S>&, const FrameKinematics<S>&);      \
  PREFIX template DofVector<S> actuationForces(const ModelTpl<S>&, const ActuatorVector<S>&);     \
  PREFIX template S kineticEnergy(const ModelTpl<S>&, const FrameKinematics<S>&);                 \
  PREFIX template S potentialEnergy(const ModelTpl<S>&, const FrameKinematics<S>&);               \
  PREFIX template ConstraintVector<S> constraintValues(const ModelTpl<S>&,                        \
                                                       const FrameKinematics<S>&,                 \
                                                       const ConstraintSet&);                     \
  PREFIX template ConstraintMatrix<S> constraintJacobian(const ModelTpl<S>&,                      \
                                                         const FrameKinematics<S>&,               \
                                                         const ConstraintSet&);                   \
  PREFIX template ConstraintVector<S> constraintVelocities(const ModelTpl<S>&,                    \
                                                           const FrameKinematics<S>&,             \
                                                           const ConstraintSet&);                 \
  PREFIX template ConstraintVector<S> constraintBiasAcceleration(const ModelTpl<S>&,              \
                                                                 const FrameKinematics<S>&,       \
                                                                 const ConstraintSet&);           \
  PREFIX template DofVector<S> guideFrictionForces(const ModelTpl<S>&, const FrameKinematics<S>&, \
                                                   const ConstraintSet&);                         \
  PREFIX template Acceleration<S> forwardDynamics(const ModelTpl<S>&, const FrameKinematics<S>&,  \
                                                  const ActuatorVector<S>&, const ConstraintSet&, \
                                                  const DofVector<S>&,                            \
                                                  const ConstraintVector<S>&);

namespace jumpopt {
JUMPOPT_DYNAMICS_INSTANTIATIONS(extern, double)
JUMPOPT_DYNAMICS_INSTANTIATIONS(extern, ADScalar)
}  // namespace jumpopt
