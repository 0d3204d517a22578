// SPDX-License-Identifier: BSD-3-Clause
#include "interruption.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>

namespace kfb::cli::interruption {
namespace {

using namespace std::chrono_literals;

// Trivially destructible, so the detached watchdog may read them while the process exits.
std::atomic<int> signal_number{0};
std::atomic<bool> exiting{false};
std::atomic<int> graces{0};

std::mutex& reportMutex() {
  static auto* mutex = new std::mutex;  // never destroyed: the watchdog may outlive main
  return *mutex;
}
std::function<std::string()>& report() {
  static auto* saved = new std::function<std::string()>;
  return *saved;
}
std::string& lastReport() {  // what the last batch had saved when it ended
  static auto* text = new std::string;
  return *text;
}

std::string savedText() {
  std::lock_guard<std::mutex> lock(reportMutex());
  return report() ? report()() : lastReport();
}

void printExitLine(const std::string& what) {
  std::fprintf(stderr, "%skfb: interrupted by %s: %s; rerun the same command to resume\n",
               ::isatty(STDERR_FILENO) ? "\n" : "",
               signal_number.load() == SIGINT ? "SIGINT" : "SIGTERM", what.c_str());
  std::fflush(stderr);
}

extern "C" void onSignal(int sig) {
  if (signal_number.exchange(sig) != 0) {  // the second signal: no more waiting
    static const char line[] = "\nkfb: second signal: exiting at once\n";
    const ssize_t ignored = ::write(STDERR_FILENO, line, sizeof line - 1);
    (void)ignored;
    ::_exit(128 + sig);
  }
}

// After a signal: at once if no checkpointed batch runs, else when it has stopped or after a
// second, whichever comes first — the main thread usually gets there first (exitInterrupted).
void watch() {
  while (signal_number.load() == 0) std::this_thread::sleep_for(20ms);
  const auto deadline = std::chrono::steady_clock::now() + 1s;
  while (graces.load() > 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  std::this_thread::sleep_for(50ms);  // let a main thread that is unwinding report instead
  if (exiting.exchange(true)) return;
  const bool abandoned = graces.load() > 0;
  const std::string saved = savedText();
  printExitLine(saved.empty() ? "what was finished is in the caches"
                              : saved + (abandoned ? " (the running solves were abandoned)" : ""));
  std::_Exit(exitCode());
}

}  // namespace

void install() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction action = {};
    action.sa_handler = onSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    std::thread(watch).detach();
  });
}

bool requested() { return signal_number.load() != 0; }

int exitCode() {
  const int sig = signal_number.load();
  return sig == 0 ? 0 : 128 + sig;
}

Grace::Grace(std::function<std::string()> saved) {
  std::lock_guard<std::mutex> lock(reportMutex());
  report() = std::move(saved);
  ++graces;
}

Grace::~Grace() {
  std::lock_guard<std::mutex> lock(reportMutex());
  lastReport() = report()();
  report() = nullptr;
  --graces;
}

int exitInterrupted(const std::string& what) {
  if (exiting.exchange(true))
    for (;;) std::this_thread::sleep_for(1s);  // the watchdog is printing and exiting
  const std::string saved = savedText();
  printExitLine(saved.empty() ? what : saved);
  return exitCode();
}

}  // namespace kfb::cli::interruption
