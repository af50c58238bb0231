#pragma once
// SIGINT and SIGTERM for a command that stops in order (serve, runner): blocked from the
// constructor on in the calling thread and in every thread it starts later (construct it before
// any), and taken by one waiter thread that runs the handler in plain thread context, so the
// handler may lock mutexes and call into the backends.
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <cstdlib>
#include <functional>
#include <thread>

namespace prefpush::cli {

class StopSignals {
 public:
  StopSignals() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  // Starts the waiter; `handler` gets the signal number, once at most.
  void on_signal(std::function<void(int)> handler) { start(false, std::move(handler)); }
  // The same, and a second signal ends the process at once (exit code 128 + the signal): for a
  // command whose handler lets work in progress finish, which may take long.
  static constexpr struct SecondSignalExits {
  } second_signal_exits{};
  void on_signal(SecondSignalExits, std::function<void(int)> handler) {
    start(true, std::move(handler));
  }
  // Ends the waiter: one that got no signal (the command ended by itself) is woken without
  // running the handler; one whose handler runs is waited for. Call it before what the handler
  // uses goes away.
  void close() {
    if (!waiter_.joinable()) return;
    closing_ = true;
    pthread_kill(waiter_.native_handle(), SIGTERM);
    waiter_.join();
  }
  ~StopSignals() { close(); }

 private:
  void start(bool second_exits, std::function<void(int)> handler) {
    waiter_ = std::thread([this, second_exits, handler = std::move(handler)] {
      int sig = 0;
      sigwait(&set_, &sig);
      if (closing_) return;
      handler(sig);
      if (!second_exits) return;
      sigwait(&set_, &sig);
      if (!closing_) std::_Exit(128 + sig);
    });
  }

  sigset_t set_;
  std::atomic<bool> closing_{false};
  std::thread waiter_;
};

}  // namespace prefpush::cli
