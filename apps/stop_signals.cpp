#include "stop_signals.hpp"

#include <unistd.h>

#include <csignal>

namespace sempp::cli {

namespace {

std::atomic<int> g_stop{0}, g_received{0};
bool g_quit_on_second = true;
static_assert(std::atomic<int>::is_always_lock_free, "the handler may only touch lock-free atomics");

extern "C" void on_stop_signal(int signal) {
  g_received.fetch_add(1);
  if (g_stop.exchange(signal) != 0 && g_quit_on_second) ::_exit(stopped_exit_code(signal));
}

}  // namespace

std::atomic<int>& stop_on_signals(bool quit_on_second) {
  g_quit_on_second = quit_on_second;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a waitpid in progress returns EINTR and sees the flag
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  return g_stop;
}

int stop_signals_received() { return g_received.load(); }

}  // namespace sempp::cli
