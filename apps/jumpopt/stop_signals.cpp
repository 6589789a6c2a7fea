#include "stop_signals.hpp"

#include <atomic>
#include <csignal>

namespace jumpopt::cli {
namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void onStopSignal(int signal) {
  g_stop_signal = signal;
  g_stop.store(true);
  std::signal(signal, SIG_DFL);
}

}  // namespace

StopSignals::StopSignals() {
  g_stop.store(false);
  g_stop_signal = 0;
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
}

StopSignals::~StopSignals() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

io::StopToken StopSignals::token() { return io::StopToken(&g_stop); }

int StopSignals::signal() { return static_cast<int>(g_stop_signal); }

}  // namespace jumpopt::cli
