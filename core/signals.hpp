// core/signals.hpp -- graceful stop on SIGINT / SIGTERM.
//
// install_stop_handler() makes SIGINT and SIGTERM set a flag instead of killing the process;
// long runs poll stop_requested() between steps, write a checkpoint and exit cleanly.
// A second signal while the flag is set kills the process as usual.
#pragma once

namespace core {

void install_stop_handler();
bool stop_requested();
//! Test hook: sets or clears the flag as if a signal had arrived.
void request_stop(bool value = true);

}  // namespace core
