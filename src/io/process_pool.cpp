#include "jumpopt/io/process_pool.hpp"

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>

#include "jumpopt/io/child_process.hpp"

namespace jumpopt::io {

namespace {

/// Set in a worker by the SIGTERM the parent sends to pass on a stop.
std::atomic<bool> g_worker_stop{false};

extern "C" void onWorkerStop(int) { g_worker_stop.store(true); }

struct Worker {
  int job = -1;
  pid_t pid = -1;
  int fd = -1;
  std::string buffer;
  bool open = false;
};

int runWorker(const ProcessPoolJobs& jobs, int job, int fd) {
  // The parent's own stop handler (if any) is replaced: in the worker a SIGTERM means "stop
  // after the current piece", which the job sees through its token.
  g_worker_stop.store(false);
  std::signal(SIGTERM, onWorkerStop);
  std::signal(SIGINT, SIG_IGN);  // a terminal's Ctrl-C reaches the parent, which passes it on
  const SendMessage send = [fd](std::string_view payload) {
    return writeAll(fd, frameMessage(payload));
  };
  return jobs.run(job, send, StopToken(&g_worker_stop));
}

/// Starts the worker of `job`; on a failed fork the error is recorded instead.
void start(const ProcessPoolJobs& jobs, int job, std::vector<Worker>& running,
           std::vector<std::string>& failures) {
  try {
    const ChildPipe child = forkWithPipe([&](int fd) { return runWorker(jobs, job, fd); });
    running.push_back({job, child.pid, child.fd, std::string(), true});
  } catch (const std::runtime_error& e) {
    failures[job] = std::string("cannot start a worker process: ") + e.what();
  }
}

/// Reads what is there from a worker; false when its pipe has closed.
bool drain(const ProcessPoolJobs& jobs, Worker& w) {
  char chunk[1 << 16];
  const ssize_t n = ::read(w.fd, chunk, sizeof chunk);
  if (n < 0 && errno == EINTR) return true;
  if (n <= 0) return false;
  w.buffer.append(chunk, static_cast<std::size_t>(n));
  for (const std::string& payload : takeFrames(w.buffer)) jobs.receive(w.job, payload);
  return true;
}

void finish(Worker& w, std::vector<std::string>& failures) {
  ::close(w.fd);
  w.open = false;
  const int status = waitForExit(w.pid);
  if (!exitedCleanly(status))
    failures[w.job] = "its worker process " + describeExit(status);
  else if (!w.buffer.empty())
    failures[w.job] = "its worker process sent a truncated message";
}

}  // namespace

bool StopToken::requested() const { return flag_ != nullptr && flag_->load(); }

std::string frameMessage(std::string_view payload) {
  std::string frame = std::to_string(payload.size()) + "\n";
  frame.append(payload);
  return frame;
}

std::vector<std::string> takeFrames(std::string& buffer) {
  std::vector<std::string> out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t newline = buffer.find('\n', at);
    if (newline == std::string::npos) break;
    const std::string digits = buffer.substr(at, newline - at);
    if (digits.empty() || digits.size() > 18 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      throw std::runtime_error("a worker process sent a malformed frame");
    const std::size_t length = std::stoull(digits);
    if (buffer.size() < newline + 1 + length) break;
    out.push_back(buffer.substr(newline + 1, length));
    at = newline + 1 + length;
  }
  buffer.erase(0, at);
  return out;
}

std::vector<std::string> runInWorkerProcesses(const ProcessPoolJobs& jobs, const StopToken& stop) {
  if (jobs.count < 0 || jobs.max_parallel < 1 || !jobs.run || !jobs.receive)
    throw std::invalid_argument("runInWorkerProcesses: bad jobs");
  std::vector<std::string> failures(jobs.count);
  std::vector<Worker> running;
  int next = 0;
  bool passed_on = false;
  for (;;) {
    if (stop.requested() && !passed_on) {
      for (const Worker& w : running) ::kill(w.pid, SIGTERM);
      passed_on = true;
    }
    while (!passed_on && next < jobs.count && static_cast<int>(running.size()) < jobs.max_parallel)
      start(jobs, next++, running, failures);
    if (running.empty()) break;
    std::vector<pollfd> polls;
    for (const Worker& w : running) polls.push_back({w.fd, POLLIN, 0});
    if (::poll(polls.data(), polls.size(), 200) < 0) {
      if (errno == EINTR) continue;  // a signal: check the stop, poll again
      // Anything else would fail again at once: stop the workers rather than spin.
      const std::string why =
          std::string("polling the worker processes failed: ") + std::strerror(errno);
      for (Worker& w : running) {
        ::kill(w.pid, SIGKILL);
        finish(w, failures);
        failures[w.job] = why;
      }
      break;
    }
    for (std::size_t i = 0; i < polls.size(); ++i) {
      if ((polls[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      Worker& w = running[i];
      try {
        if (!drain(jobs, w)) finish(w, failures);
      } catch (const std::exception& e) {  // a malformed frame, or a message `receive` refused
        ::kill(w.pid, SIGKILL);
        finish(w, failures);
        failures[w.job] = std::string("its worker process sent what cannot be read: ") + e.what();
      }
    }
    running.erase(std::remove_if(running.begin(), running.end(),
                                 [](const Worker& w) { return !w.open; }),
                  running.end());
  }
  return failures;
}

}  // namespace jumpopt::io
