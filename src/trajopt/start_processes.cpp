#include "start_processes.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string_view>

#include <nlohmann/json.hpp>

#include "jumpopt/io/process_pool.hpp"

namespace jumpopt::trajopt::detail {
namespace {

using json = nlohmann::json;

/// A double as JSON: the number (nlohmann writes the shortest text that reads back to the same
/// double), or "nan" / "inf" / "-inf", which JSON has no numbers for.
json number(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
}

double numberOf(const json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (s == "inf" || s == "-inf")
    return (s[0] == '-' ? -1 : 1) * std::numeric_limits<double>::infinity();
  throw std::runtime_error("a start's process sent the number '" + s + "'");
}

json vector(const Eigen::VectorXd& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(number(v[i]));
  return out;
}

Eigen::VectorXd vectorOf(const json& j) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = numberOf(j[i]);
  return v;
}

/// The pool's payload for a SolveResult (the multistart's message: one per start).
std::string encode(const SolveResult& r) {
  const json j = {{"status", static_cast<int>(r.status)},
                  {"message", r.message},
                  {"solver_status", r.solver_status},
                  {"iterations", r.iterations},
                  {"wall_time", number(r.wall_time)},
                  {"x", vector(r.x)},
                  {"objective", number(r.objective)},
                  {"constraint_violation", number(r.constraint_violation)},
                  {"constraint_values", vector(r.constraint_values)},
                  {"lambda", vector(r.lambda)},
                  {"z_lower", vector(r.z_lower)},
                  {"z_upper", vector(r.z_upper)},
                  {"best",
                   {{"x", vector(r.best.x)},
                    {"objective", number(r.best.objective)},
                    {"constraint_violation", number(r.best.constraint_violation)}}}};
  // Invalid UTF-8 in a solver's message is replaced rather than thrown on.
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

SolveResult decode(std::string_view payload) {
  const json j = json::parse(payload);
  SolveResult r;
  r.status = static_cast<SolveStatus>(j.at("status").get<int>());
  r.message = j.at("message").get<std::string>();
  r.solver_status = j.at("solver_status").get<std::string>();
  r.iterations = j.at("iterations").get<int>();
  r.wall_time = numberOf(j.at("wall_time"));
  r.x = vectorOf(j.at("x"));
  r.objective = numberOf(j.at("objective"));
  r.constraint_violation = numberOf(j.at("constraint_violation"));
  r.constraint_values = vectorOf(j.at("constraint_values"));
  r.lambda = vectorOf(j.at("lambda"));
  r.z_lower = vectorOf(j.at("z_lower"));
  r.z_upper = vectorOf(j.at("z_upper"));
  r.best.x = vectorOf(j.at("best").at("x"));
  r.best.objective = numberOf(j.at("best").at("objective"));
  r.best.constraint_violation = numberOf(j.at("best").at("constraint_violation"));
  return r;
}

SolveResult failed(int start, const std::string& why) {
  SolveResult r;
  r.status = SolveStatus::InternalError;
  r.message = "start " + std::to_string(start) + ": " + why;
  return r;
}

}  // namespace

std::string encodeSolveResult(const SolveResult& result) { return encode(result); }
SolveResult decodeSolveResult(std::string_view payload) { return decode(payload); }

std::vector<SolveResult> solveInChildProcesses(int starts, int processes,
                                               const std::function<SolveResult(int)>& solve) {
  std::vector<SolveResult> results(starts);
  std::vector<bool> received(starts, false);
  io::ProcessPoolJobs jobs;
  jobs.count = starts;
  jobs.max_parallel = std::max(1, processes);
  jobs.run = [&](int start, const io::SendMessage& send, const io::StopToken&) {
    SolveResult r;
    try {
      r = solve(start);
    } catch (const std::exception& e) {
      r = failed(start, e.what());
    } catch (...) {
      r = failed(start, "unknown exception");
    }
    send(encode(r));  // false: the parent is gone
    return 0;
  };
  jobs.receive = [&](int start, std::string_view payload) {
    results[start] = decode(payload);
    received[start] = true;
  };
  const std::vector<std::string> failures = io::runInWorkerProcesses(jobs);
  for (int start = 0; start < starts; ++start) {
    if (!failures[start].empty())
      results[start] = failed(start, failures[start]);
    else if (!received[start])
      results[start] = failed(start, "its process sent no result");
  }
  return results;
}

}  // namespace jumpopt::trajopt::detail
