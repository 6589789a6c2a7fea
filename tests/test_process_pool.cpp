// The one pool of worker processes (io/process_pool.hpp) that the multistart and the sweep run
// in: its wire format, every message of every job in order, failures named per job, and a stop
// passed on to the workers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "jumpopt/io/process_pool.hpp"

namespace jumpopt {
namespace {

TEST(ProcessPool, FramesAreTakenWholeAndOnlyWhole) {
  std::string buffer = io::frameMessage("abc") + io::frameMessage("") + io::frameMessage("x\ny");
  const std::string tail = io::frameMessage("partial");
  buffer += tail.substr(0, tail.size() - 2);  // a frame cut short, as a pipe can deliver it
  EXPECT_EQ(io::takeFrames(buffer), (std::vector<std::string>{"abc", "", "x\ny"}));
  EXPECT_EQ(buffer, tail.substr(0, tail.size() - 2));
  buffer += tail.substr(tail.size() - 2);
  EXPECT_EQ(io::takeFrames(buffer), std::vector<std::string>{"partial"});
  EXPECT_TRUE(buffer.empty());
  std::string bad = "12x\nabc";
  EXPECT_THROW(io::takeFrames(bad), std::runtime_error);
}

TEST(ProcessPool, EveryJobsMessagesArriveInOrderAndFailuresAreNamedPerJob) {
  std::map<int, std::vector<std::string>> received;
  io::ProcessPoolJobs jobs;
  jobs.count = 4;
  jobs.max_parallel = 2;
  jobs.run = [](int job, const io::SendMessage& send, const io::StopToken&) {
    if (job == 2) std::abort();
    for (int k = 0; k < 3; ++k)
      send("job " + std::to_string(job) + " message " + std::to_string(k));
    return job == 3 ? 7 : 0;
  };
  jobs.receive = [&](int job, std::string_view payload) { received[job].emplace_back(payload); };
  const std::vector<std::string> failures = io::runInWorkerProcesses(jobs);
  ASSERT_EQ(failures.size(), 4u);
  EXPECT_TRUE(failures[0].empty()) << failures[0];
  EXPECT_NE(failures[2].find("killed by signal 6"), std::string::npos) << failures[2];
  EXPECT_NE(failures[3].find("exited with code 7"), std::string::npos) << failures[3];
  for (int job : {0, 1, 3})
    EXPECT_EQ(received[job],
              (std::vector<std::string>{"job " + std::to_string(job) + " message 0",
                                        "job " + std::to_string(job) + " message 1",
                                        "job " + std::to_string(job) + " message 2"}))
        << job;
  EXPECT_EQ(received.count(2), 0u);
}

TEST(ProcessPool, AStopReachesTheRunningWorkersAndStartsNoOtherJob) {
  // One worker at a time: the parent asks to stop on job 0's first message; job 0 sees the stop
  // (SIGTERM, its token) and ends after the piece it is on; jobs 1 and 2 never start.
  std::atomic<bool> stop{false};
  std::vector<int> jobs_heard;
  io::ProcessPoolJobs jobs;
  jobs.count = 3;
  jobs.max_parallel = 1;
  jobs.run = [](int job, const io::SendMessage& send, const io::StopToken& worker_stop) {
    for (int piece = 0; piece < 200 && !worker_stop.requested(); ++piece) {
      send(std::to_string(job));
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return worker_stop.requested() ? 0 : 9;  // 9: the stop never arrived (2 s)
  };
  jobs.receive = [&](int job, std::string_view) {
    jobs_heard.push_back(job);
    stop.store(true);
  };
  const std::vector<std::string> failures = io::runInWorkerProcesses(jobs, io::StopToken(&stop));
  EXPECT_TRUE(failures[0].empty()) << failures[0];
  ASSERT_FALSE(jobs_heard.empty());
  for (int job : jobs_heard) EXPECT_EQ(job, 0);
  EXPECT_TRUE(failures[1].empty() && failures[2].empty());  // never started: no failure either
}

}  // namespace
}  // namespace jumpopt
