// Timings of the rigid-body dynamics for every robot shipped in robots/ and for the paper's
// single-DOF leg built through the C++ API, in double and in ADScalar.
//
// Every benchmark but BM_ForwardKinematics includes forwardKinematics(), because that is how the
// callers use the functions (kinematics once per state, then the quantities they need):
//   BM_ForwardKinematics  forwardKinematics
//   BM_MassMatrix         forwardKinematics + massMatrix                     (M)
//   BM_NonlinearEffects   forwardKinematics + nonlinearEffects               (C)
//   BM_ConstraintJacobian forwardKinematics + constraintJacobian, all feet in stance (J)
//   BM_ForwardDynamics    forwardKinematics + forwardDynamics, all feet in stance
// The ADScalar variants seed q and q̇ with 2n derivative directions (∂/∂q, ∂/∂q̇), as a
// transcription needs for the Jacobian of the dynamics.
//
// The state is fixed and random (seed 42): angles uniform in [-π, π], velocities in [-5, 5].
// See bench/README.md for how to run and for measured medians.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "../tests/paper_robots.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/model/dynamics.hpp"

namespace jumpopt {
namespace {

/// A model in the benchmark's scalar type with its fixed state.
template <class Scalar>
struct Case {
  ModelTpl<Scalar> model;
  ConstraintSet stance;
  DofVector<Scalar> q;
  DofVector<Scalar> qd;
  ActuatorVector<Scalar> tau;
};

struct DoubleState {
  DofVector<double> q;
  DofVector<double> qd;
  ActuatorVector<double> tau;
};

DoubleState randomState(const Model& model) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::uniform_real_distribution<double> speed(-5.0, 5.0);
  std::uniform_real_distribution<double> torque(-1.0, 1.0);
  DoubleState s;
  const int n = model.dof();
  s.q.resize(n);
  s.qd.resize(n);
  for (int i = 0; i < n; ++i) s.q[i] = angle(rng);
  for (int i = 0; i < n; ++i) s.qd[i] = speed(rng);
  s.tau.resize(model.actuatorCount());
  for (int a = 0; a < model.actuatorCount(); ++a) {
    const auto& motor = *model.joints[model.actuatedJoints()[a]].motor;
    s.tau[a] = torque(rng) * motor.jointTorqueLimit();
  }
  return s;
}

/// In ADScalar, q carries the directions 0..n-1 and q̇ the directions n..2n-1; the model's
/// parameters and the torques carry none.
template <class Scalar>
Case<Scalar> makeCase(const Model& model) {
  const DoubleState s = randomState(model);
  if constexpr (std::is_same_v<Scalar, double>) {
    return {model, ConstraintSet::allFeet(model), s.q, s.qd, s.tau};
  } else {
    const int n = model.dof();
    Case<Scalar> c{model.cast<Scalar>(), ConstraintSet::allFeet(model), {}, {}, {}};
    c.q.resize(n);
    c.qd.resize(n);
    for (int i = 0; i < n; ++i) {
      c.q[i] = Scalar(s.q[i], 2 * n, i);
      c.qd[i] = Scalar(s.qd[i], 2 * n, n + i);
    }
    c.tau.resize(s.tau.size());
    for (int a = 0; a < s.tau.size(); ++a) c.tau[a] = Scalar(s.tau[a]);
    return c;
  }
}

template <class Scalar>
void setCounters(benchmark::State& state, const Case<Scalar>& c) {
  state.counters["dof"] = c.model.dof();
  state.counters["rows"] = c.stance.size();
}

template <class Scalar>
void BM_ForwardKinematics(benchmark::State& state, const Model& model) {
  const Case<Scalar> c = makeCase<Scalar>(model);
  for (auto _ : state) {
    auto kin = forwardKinematics(c.model, c.q, c.qd);
    benchmark::DoNotOptimize(kin);
  }
  setCounters(state, c);
}

template <class Scalar>
void BM_MassMatrix(benchmark::State& state, const Model& model) {
  const Case<Scalar> c = makeCase<Scalar>(model);
  for (auto _ : state) {
    const auto kin = forwardKinematics(c.model, c.q, c.qd);
    auto m = massMatrix(c.model, kin);
    benchmark::DoNotOptimize(m);
  }
  setCounters(state, c);
}

template <class Scalar>
void BM_NonlinearEffects(benchmark::State& state, const Model& model) {
  const Case<Scalar> c = makeCase<Scalar>(model);
  for (auto _ : state) {
    const auto kin = forwardKinematics(c.model, c.q, c.qd);
    auto h = nonlinearEffects(c.model, kin);
    benchmark::DoNotOptimize(h);
  }
  setCounters(state, c);
}

template <class Scalar>
void BM_ConstraintJacobian(benchmark::State& state, const Model& model) {
  const Case<Scalar> c = makeCase<Scalar>(model);
  for (auto _ : state) {
    const auto kin = forwardKinematics(c.model, c.q, c.qd);
    auto j = constraintJacobian(c.model, kin, c.stance);
    benchmark::DoNotOptimize(j);
  }
  setCounters(state, c);
}

template <class Scalar>
void BM_ForwardDynamics(benchmark::State& state, const Model& model) {
  const Case<Scalar> c = makeCase<Scalar>(model);
  if (!forwardDynamics(c.model, c.q, c.qd, c.tau, c.stance).ok) {
    state.SkipWithError("forwardDynamics: not positive definite at the benchmark state");
    return;
  }
  for (auto _ : state) {
    auto a = forwardDynamics(c.model, c.q, c.qd, c.tau, c.stance);
    benchmark::DoNotOptimize(a);
  }
  setCounters(state, c);
}

struct NamedModel {
  std::string name;
  Model model;
};

std::vector<NamedModel> benchmarkRobots() {
  std::vector<NamedModel> robots;
  const std::filesystem::path dir = std::filesystem::path(JUMPOPT_SOURCE_DIR) / "robots";
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".yaml")
      robots.push_back({entry.path().stem().string(), loadRobotFile(entry.path().string())});
  std::sort(robots.begin(), robots.end(),
            [](const NamedModel& a, const NamedModel& b) { return a.name < b.name; });
  robots.push_back({"api_single_dof_leg", test::paperLeg(true)});
  return robots;
}

template <class Scalar>
void registerAll(const std::string& scalar_name, const NamedModel& robot) {
  const std::string suffix = "<" + scalar_name + ">/" + robot.name;
  const Model& model = robot.model;
  benchmark::RegisterBenchmark(("BM_ForwardKinematics" + suffix).c_str(),
                               BM_ForwardKinematics<Scalar>, model);
  benchmark::RegisterBenchmark(("BM_MassMatrix" + suffix).c_str(), BM_MassMatrix<Scalar>, model);
  benchmark::RegisterBenchmark(("BM_NonlinearEffects" + suffix).c_str(),
                               BM_NonlinearEffects<Scalar>, model);
  benchmark::RegisterBenchmark(("BM_ConstraintJacobian" + suffix).c_str(),
                               BM_ConstraintJacobian<Scalar>, model);
  benchmark::RegisterBenchmark(("BM_ForwardDynamics" + suffix).c_str(), BM_ForwardDynamics<Scalar>,
                               model);
}

}  // namespace
}  // namespace jumpopt

int main(int argc, char** argv) {
  // The models must outlive the benchmarks, which hold them by reference.
  static const std::vector<jumpopt::NamedModel> robots = jumpopt::benchmarkRobots();
  for (const auto& robot : robots) jumpopt::registerAll<double>("double", robot);
  for (const auto& robot : robots) jumpopt::registerAll<jumpopt::ADScalar>("ADScalar", robot);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
