// core/src/signals.cpp -- SIGINT/SIGTERM set a flag polled by long runs.
#include "core/signals.hpp"

#include <csignal>

namespace core {
namespace {
volatile std::sig_atomic_t g_stop = 0;

extern "C" void on_stop_signal(int sig) {
  if (g_stop) {  // second signal: default action
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_stop = 1;
}
}  // namespace

void install_stop_handler() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}
bool stop_requested() { return g_stop != 0; }
void request_stop(bool value) { g_stop = value ? 1 : 0; }

}  // namespace core
