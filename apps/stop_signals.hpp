#pragma once
// SIGINT and SIGTERM as a stop request (io::RunOptions::stop): the library polls the flag, only
// the command line installs handlers.
#include <atomic>

namespace sempp::cli {

// Installs the handlers and returns the flag they set to the signal's number. With
// quit_on_second, a second signal ends the process at once (exit 128 + signal, no checkpoint).
std::atomic<int>& stop_on_signals(bool quit_on_second);

// Signals received since the handlers were installed.
int stop_signals_received();

// The exit status of a run stopped by `signal` (130 for SIGINT, 143 for SIGTERM).
inline int stopped_exit_code(int signal) { return 128 + signal; }

}  // namespace sempp::cli
