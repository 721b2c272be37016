#include "exec/isolated_executor.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "exec/parallel.hpp"
#include "simtune/error.hpp"
#include "trial/set_json.hpp"

namespace simtune {
namespace {

using Clock = std::chrono::steady_clock;

struct Child {
  std::size_t task = 0;
  pid_t pid = -1;
  int fd = -1;  // read end of the result pipe
  Clock::time_point started;
  std::string output;
};

void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;  // the parent is gone; nothing to report to
    }
    done += static_cast<std::size_t>(n);
  }
}

// In the child: one trial, its result to the pipe, and out without running any destructor or
// atexit handler of the parent's objects (the journal, buffered output).
[[noreturn]] void run_child(std::span<const TrialFactory* const> factories, const TrialTask& task,
                            int fd) {
  const TrialResult r = evaluate_task(factories, task);
  write_all(fd, result_to_json(r).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  ::close(fd);
  ::_exit(0);
}

// What the parent makes of a child that has ended. The reason list is fixed and has no "crashed":
// a crash is reported as plant_error (the plant is the component that runs the episode), with
// the signal in the message.
TrialResult collect(const Child& c, int status) {
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    const auto j = nlohmann::json::parse(c.output, nullptr, false);
    if (!j.is_discarded()) {
      try {
        return result_from_json(j);
      } catch (const std::exception&) {
      }
    }
    return TrialResult::failed(FailureReason::kPlantError,
                               "the trial's process ended without a readable result");
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return TrialResult::failed(FailureReason::kPlantError,
                               "the trial's process was killed by signal " + std::to_string(sig) +
                                   " (" + ::strsignal(sig) +
                                   "): a plugin crashed; --isolate kept the study running");
  }
  return TrialResult::failed(
      FailureReason::kPlantError,
      "the trial's process exited with status " +
          std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
          " (a plugin or a sanitizer ended it); --isolate kept the study running");
}

class IsolatedExecutor final : public TrialExecutor {
 public:
  IsolatedExecutor(std::vector<const TrialFactory*> factories, std::size_t jobs,
                   double trial_timeout)
      : factories_(std::move(factories)),
        jobs_(jobs == 0 ? default_jobs() : jobs),
        kill_after_(trial_timeout > 0 ? 1.5 * trial_timeout + 1.0 : 0.0) {}

  void evaluate(std::span<TrialTask> tasks) override {
    std::vector<Child> running;
    std::size_t next = 0;
    while (next < tasks.size() || !running.empty()) {
      while (next < tasks.size() && running.size() < jobs_)
        running.push_back(spawn(tasks, next++, running));
      std::vector<pollfd> fds;
      for (const auto& c : running) fds.push_back({c.fd, POLLIN, 0});
      ::poll(fds.data(), fds.size(), 20);
      for (std::size_t i = running.size(); i-- > 0;) {
        Child& c = running[i];
        bool ended = false;
        if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) {
          char buffer[65536];
          const ssize_t n = ::read(c.fd, buffer, sizeof buffer);
          if (n > 0)
            c.output.append(buffer, static_cast<std::size_t>(n));
          else if (n == 0 || errno != EINTR)
            ended = true;
        }
        const double age = std::chrono::duration<double>(Clock::now() - c.started).count();
        const bool overdue = !ended && kill_after_ > 0 && age > kill_after_;
        if (overdue) ::kill(c.pid, SIGKILL);
        if (!ended && !overdue) continue;
        ::close(c.fd);
        int status = 0;
        while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
        }
        tasks[c.task].result =
            overdue
                ? TrialResult::failed(
                      FailureReason::kTimeout,
                      "the trial's process was still running after " + std::to_string(kill_after_) +
                          " s (a plugin call that never returns); --isolate killed it")
                : collect(c, status);
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      }
    }
  }
  [[nodiscard]] std::size_t width() const override { return jobs_; }

 private:
  Child spawn(std::span<TrialTask> tasks, std::size_t index, const std::vector<Child>& running) {
    int pipe_fds[2];
    if (::pipe(pipe_fds) != 0)
      throw RuntimeFailure(std::string("--isolate: cannot create a pipe: ") + std::strerror(errno));
    std::fflush(nullptr);  // nothing the parent buffered is written twice
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(pipe_fds[0]);
      ::close(pipe_fds[1]);
      throw RuntimeFailure(std::string("--isolate: cannot fork: ") + std::strerror(errno));
    }
    if (pid == 0) {
      ::close(pipe_fds[0]);
      for (const auto& c : running) ::close(c.fd);
      run_child(factories_, tasks[index], pipe_fds[1]);
    }
    ::close(pipe_fds[1]);
    Child c;
    c.task = index;
    c.pid = pid;
    c.fd = pipe_fds[0];
    c.started = Clock::now();
    return c;
  }

  std::vector<const TrialFactory*> factories_;
  std::size_t jobs_;
  double kill_after_;
};

}  // namespace

std::unique_ptr<TrialExecutor> make_isolated_executor(std::vector<const TrialFactory*> factories,
                                                      std::size_t jobs, double trial_timeout) {
  return std::make_unique<IsolatedExecutor>(std::move(factories), jobs, trial_timeout);
}

}  // namespace simtune
