#include "start_processes.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>
#include <string_view>

#include "jumpopt/io/child_process.hpp"

namespace jumpopt::trajopt::detail {
namespace {

/// A flat byte encoding of a SolveResult (same binary on both ends of the pipe).
class Writer {
 public:
  template <class T>
  void scalar(const T& value) {
    const char* p = reinterpret_cast<const char*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void text(const std::string& s) {
    scalar(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  void vector(const Eigen::VectorXd& v) {
    scalar(static_cast<Eigen::Index>(v.size()));
    const char* p = reinterpret_cast<const char*>(v.data());
    bytes_.insert(bytes_.end(), p, p + sizeof(double) * v.size());
  }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  T scalar() {
    T value;
    take(&value, sizeof(T));
    return value;
  }
  std::string text() {
    std::string s(scalar<std::size_t>(), '\0');
    take(s.data(), s.size());
    return s;
  }
  Eigen::VectorXd vector() {
    Eigen::VectorXd v(scalar<Eigen::Index>());
    take(v.data(), sizeof(double) * v.size());
    return v;
  }

 private:
  void take(void* out, std::size_t size) {
    if (offset_ + size > bytes_.size()) throw std::runtime_error("truncated result from a start's process");
    if (size == 0) return;  // an empty vector's data() may be null, which memcpy must not get
    std::memcpy(out, bytes_.data() + offset_, size);
    offset_ += size;
  }
  const std::string& bytes_;
  std::size_t offset_ = 0;
};

std::vector<char> encode(const SolveResult& r) {
  Writer w;
  w.scalar(r.status);
  w.text(r.message);
  w.text(r.solver_status);
  w.scalar(r.iterations);
  w.scalar(r.wall_time);
  w.vector(r.x);
  w.scalar(r.objective);
  w.scalar(r.constraint_violation);
  for (const Eigen::VectorXd* v : {&r.constraint_values, &r.lambda, &r.z_lower, &r.z_upper, &r.best.x}) w.vector(*v);
  w.scalar(r.best.objective);
  w.scalar(r.best.constraint_violation);
  return w.bytes();
}

SolveResult decode(const std::string& bytes) {
  Reader in(bytes);
  SolveResult r;
  r.status = in.scalar<SolveStatus>();
  r.message = in.text();
  r.solver_status = in.text();
  r.iterations = in.scalar<int>();
  r.wall_time = in.scalar<double>();
  r.x = in.vector();
  r.objective = in.scalar<double>();
  r.constraint_violation = in.scalar<double>();
  for (Eigen::VectorXd* v : {&r.constraint_values, &r.lambda, &r.z_lower, &r.z_upper, &r.best.x}) *v = in.vector();
  r.best.objective = in.scalar<double>();
  r.best.constraint_violation = in.scalar<double>();
  return r;
}

SolveResult failed(int start, const std::string& why) {
  SolveResult r;
  r.status = SolveStatus::InternalError;
  r.message = "start " + std::to_string(start) + ": " + why;
  return r;
}

struct Child {
  int start;
  pid_t pid;
  int fd;
};

/// In the child: solve and send the result (a failed one if the solve throws).
int runChild(int start, int fd, const std::function<SolveResult(int)>& solve) {
  SolveResult r;
  try {
    r = solve(start);
  } catch (const std::exception& e) {
    r = failed(start, e.what());
  } catch (...) {
    r = failed(start, "unknown exception");
  }
  const std::vector<char> bytes = encode(r);
  io::writeAll(fd, std::string_view(bytes.data(), bytes.size()));  // false: the parent is gone
  return 0;
}

SolveResult collect(const Child& child) {
  const std::string bytes = io::readAll(child.fd);
  ::close(child.fd);
  const int status = io::waitForExit(child.pid);
  if (WIFSIGNALED(status)) return failed(child.start, "its process " + io::describeExit(status));
  try {
    return decode(bytes);
  } catch (const std::exception& e) {
    return failed(child.start, e.what());
  }
}

}  // namespace

std::vector<SolveResult> solveInChildProcesses(int starts, int processes,
                                               const std::function<SolveResult(int)>& solve) {
  std::vector<SolveResult> results(starts);
  for (int first = 0; first < starts; first += processes) {
    std::vector<Child> batch;
    for (int start = first; start < std::min(starts, first + processes); ++start) {
      try {
        const io::ChildPipe child = io::forkWithPipe([&](int fd) { return runChild(start, fd, solve); });
        batch.push_back({start, child.pid, child.fd});
      } catch (const std::runtime_error& e) {  // pipe or fork failed
        results[start] = failed(start, e.what());
      }
    }
    // Read in order: a child blocked on a full pipe goes on once its turn comes.
    for (const Child& child : batch) results[child.start] = collect(child);
  }
  return results;
}

}  // namespace jumpopt::trajopt::detail
