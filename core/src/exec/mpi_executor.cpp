// MPI trial executor, worker loop and session (see mpi_executor.hpp for the design).
#ifdef SIMTUNE_HAVE_MPI

#include "exec/mpi_executor.hpp"

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <boost/mpi/communicator.hpp>
#include <boost/mpi/exception.hpp>
#include <boost/mpi/request.hpp>
#include <boost/mpi/status.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <functional>
#include <future>
#include <iostream>
#include <mutex>
#include <optional>
#include <span>
#include <thread>

#include "exec/executor.hpp"
#include "params/params_json.hpp"
#include "simtune/log.hpp"
#include "spec/spec.hpp"
#include "trial/set_json.hpp"

namespace simtune::mpi {

namespace {

using Clock = std::chrono::steady_clock;
using Bytes = std::vector<std::uint8_t>;

// Message tags. Every message is one CBOR-encoded JSON object (never empty), so doubles cross
// exactly and a worker's result equals what the same trial gives in-process.
enum Tag : int {
  kHello = 1,      // worker -> 0: {ok, error, fingerprint} once the spec or suite is loaded
  kTask = 2,       // 0 -> worker: {ticket, task: task_to_json}
  kResult = 3,     // worker -> 0: {ticket, result}
  kHeartbeat = 4,  // worker -> 0: {ticket}, every heartbeat_interval while a trial runs
  kShutdown = 5,   // 0 -> worker: {}
  kBye = 6,        // worker -> 0: {} just before MPI_Finalize
};

constexpr int kRoot = 0;
constexpr int kExitFailed = 1;

// The session of this process, for executor_factory(). MPI is process-wide state by nature; this
// pointer mirrors it and is set and cleared only by Session's constructor and destructor.
Session* current_session = nullptr;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string describe(const InputError& e) {
  std::string out;
  for (const auto& d : e.diagnostics()) out += (out.empty() ? "" : "; ") + d.str();
  return out.empty() ? std::string(e.what()) : out;
}

// What the factories evaluate: plant, objective and episode settings per factory. Rank 0 and the
// workers compute it the same way, so a worker that read a different file is not used.
std::string fingerprint(const std::vector<const TrialFactory*>& factories) {
  std::string text;
  char buf[160];
  for (const TrialFactory* f : factories) {
    const Spec& s = f->spec();
    text += s.plant.plugin + '|' + to_json(s.plant.params).dump() + '|' + s.objective.plugin + '|' +
            to_json(s.objective.params).dump() + '|';
    const EpisodeOptions o = f->episode_options();
    std::snprintf(buf, sizeof buf, "%lld,%.17g,%.17g,%.17g|",
                  static_cast<long long>(o.record_every), o.max_saturation_time,
                  o.divergence_margin, o.trial_timeout);
    text += buf;
    for (const auto& c : f->plant_info().channels) text += c.name + ',';
    std::snprintf(buf, sizeof buf, "|%.17g,%.17g;", f->plant_info().control_period,
                  f->plant_info().duration);
    text += buf;
  }
  return fnv1a_hex(text) + "/" + std::to_string(factories.size());
}

// ---------------------------------------------------------------------------------------------
// Point-to-point messages over Boost.MPI, as raw bytes.
struct Message {
  int source = 0;
  int tag = 0;
  std::size_t bytes = 0;
  nlohmann::json body;
};

void send_now(const boost::mpi::communicator& world, int dest, int tag, const nlohmann::json& j) {
  const Bytes bytes = nlohmann::json::to_cbor(j);
  world.send(dest, tag, reinterpret_cast<const char*>(bytes.data()),
             static_cast<int>(bytes.size()));
}

// Receives one waiting message from `source` (any when MPI_ANY_SOURCE), if there is one.
std::optional<Message> poll(const boost::mpi::communicator& world, int source) {
  const auto status = world.iprobe(source, boost::mpi::any_tag);
  if (!status) return std::nullopt;
  // MPI_Get_count directly: Boost's status::count<T>() trips GCC's -Wmaybe-uninitialized.
  const MPI_Status& raw = *status;
  int n = 0;
  if (MPI_Get_count(&raw, MPI_CHAR, &n) != MPI_SUCCESS || n == MPI_UNDEFINED) n = 1;
  n = std::max(1, n);
  Bytes bytes(static_cast<std::size_t>(n));
  const boost::mpi::status got =
      world.recv(status->source(), status->tag(), reinterpret_cast<char*>(bytes.data()), n);
  Message m;
  m.source = got.source();
  m.tag = got.tag();
  m.bytes = bytes.size();
  try {
    m.body = nlohmann::json::from_cbor(bytes);
  } catch (const nlohmann::json::exception& e) {
    SIMTUNE_LOG_WARN("MPI: unreadable message (tag {}) from rank {}: {}", m.tag, m.source,
                     e.what());
    m.body = nlohmann::json::object();
  }
  return m;
}

// Polling with a short, growing sleep instead of a blocking receive: Open MPI's blocking calls
// spin on a core, which a worker waiting for its next trial would take from the trials.
class Backoff {
 public:
  void idle() {
    std::this_thread::sleep_for(std::chrono::microseconds(wait_us_));
    wait_us_ = std::min<long>(wait_us_ * 2, 2000);
  }
  void busy() { wait_us_ = 20; }

 private:
  long wait_us_ = 20;
};

std::optional<double> env_seconds(const char* name, std::vector<Diagnostic>& problems) {
  const char* text = std::getenv(name);
  if (!text || !*text) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno != 0 || !std::isfinite(v) || v <= 0) {
    problems.push_back(
        {{"environment", 0, 0},
         name,
         std::string("expected a positive number of seconds, found '") + text + "'"});
    return std::nullopt;
  }
  return v;
}

}  // namespace

bool launched_by_mpirun() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  return size != nullptr && *size != '\0';
}

Settings Settings::from_environment() {
  Settings s;
  std::vector<Diagnostic> problems;
  if (auto v = env_seconds("SIMTUNE_MPI_TRIAL_BUDGET", problems)) s.trial_budget = *v;
  if (auto v = env_seconds("SIMTUNE_MPI_HEARTBEAT_TIMEOUT", problems)) s.heartbeat_timeout = *v;
  if (auto v = env_seconds("SIMTUNE_MPI_STARTUP_TIMEOUT", problems)) s.startup_timeout = *v;
  // A few heartbeats fit in the silence that counts as death, whatever it is set to.
  s.heartbeat_interval = std::min(1.0, s.heartbeat_timeout / 4.0);
  if (const char* root = std::getenv("SIMTUNE_MPI_ROOT_TRIALS"); root && *root) {
    const std::string v = root;
    if (v == "0")
      s.root_runs_trials = false;
    else if (v == "1")
      s.root_runs_trials = true;
    else
      problems.push_back({{"environment", 0, 0},
                          "SIMTUNE_MPI_ROOT_TRIALS",
                          "expected 0 (rank 0 only dispatches) or 1 (it evaluates trials too), "
                          "found '" +
                              v + "'"});
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  return s;
}

// ---------------------------------------------------------------------------------------------
// Rank 0's view of one worker rank.
struct Worker {
  enum class Status {
    kStarting,  // no hello yet
    kReady,     // idle, can take a trial
    kBusy,      // a trial in flight
    kUnusable,  // alive but cannot serve (load failed, different files); still shut down cleanly
    kLost,      // died or kept a trial past its budget; never contacted again
    kStopped,   // said bye
  };
  int rank = 0;
  Status status = Status::kStarting;
  std::string fingerprint;
  std::string note;  // why unusable or lost
  Clock::time_point last_heard;
  Clock::time_point busy_since;
  std::uint64_t ticket = 0;
  std::size_t slot = 0;     // index of the trial in flight in its batch
  std::uint64_t batch = 0;  // serial of that batch
  Bytes outbox;             // bytes of the last task, alive until its send completes
  std::optional<boost::mpi::request> sending;
  std::size_t trials = 0;
};

// One evaluate() call: the tasks, the queue of those not yet handed out, and completion.
struct Batch {
  std::span<TrialTask> tasks;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::size_t> pending;
  std::size_t done = 0;  // guarded by mutex
  bool stop = false;     // guarded by mutex

  std::optional<std::size_t> take() {
    std::lock_guard lock(mutex);
    if (pending.empty()) return std::nullopt;
    const std::size_t i = pending.front();
    pending.pop_front();
    return i;
  }
  void give_back(std::size_t i) {
    {
      std::lock_guard lock(mutex);
      pending.push_front(i);
    }
    changed.notify_all();
  }
  void finish(std::size_t i, TrialResult result) {
    {
      std::lock_guard lock(mutex);
      tasks[i].result = std::move(result);
      ++done;
    }
    changed.notify_all();
  }
  bool complete() {
    std::lock_guard lock(mutex);
    return done == tasks.size();
  }
};

struct Session::State {
  bool active = false;
  int rank = 0;
  int size = 1;
  std::unique_ptr<boost::mpi::communicator> world;
  Clock::time_point started = Clock::now();
  Settings settings;
  std::vector<Worker> workers;  // ranks 1..size-1
  std::uint64_t next_ticket = 1;
  std::atomic<std::size_t> root_trials{0};
  Batch* batch = nullptr;  // the evaluate() in progress, if any
  std::uint64_t batch_serial = 0;
  bool served = false;      // a worker that ran serve()
  bool dispatched = false;  // rank 0 made an executor
  // Traffic, for the closing line (docs/scaling.md quotes it).
  std::size_t tasks_sent = 0, task_bytes = 0, results_received = 0, result_bytes = 0;

  Worker& worker(int r) { return workers.at(static_cast<std::size_t>(r - 1)); }

  void lose(Worker& w, FailureReason why, const std::string& message) {
    w.status = Worker::Status::kLost;
    w.note = message;
    SIMTUNE_LOG_WARN("MPI: {}", message);
    if (batch && w.batch == batch_serial) batch->finish(w.slot, TrialResult::failed(why, message));
  }

  // Handles one message on rank 0.
  void handle(const Message& m) {
    if (m.source < 1 || m.source >= size) return;
    Worker& w = worker(m.source);
    w.last_heard = Clock::now();
    switch (m.tag) {
      case kHello:
        if (w.status != Worker::Status::kStarting) break;
        if (m.body.value("ok", false)) {
          w.status = Worker::Status::kReady;
          w.fingerprint = m.body.value("fingerprint", "");
        } else if (m.body.value("idle", false)) {
          w.status = Worker::Status::kUnusable;  // a subcommand without trials
          w.note = "no trials to serve";
        } else {
          w.status = Worker::Status::kUnusable;
          w.note = "MPI rank " + std::to_string(w.rank) + " cannot serve trials: " +
                   m.body.value("error", std::string("(no reason given)"));
          SIMTUNE_LOG_WARN("{}", w.note);
        }
        break;
      case kResult:
        if (w.status != Worker::Status::kBusy ||
            m.body.value("ticket", std::uint64_t{0}) != w.ticket)
          break;  // a late answer from a rank already given up on
        if (w.sending) w.sending->wait();
        w.sending.reset();
        w.status = Worker::Status::kReady;
        // The answer to a batch that ended early (an exception on rank 0): the rank is free.
        if (!batch || w.batch != batch_serial) break;
        ++w.trials;
        ++results_received;
        result_bytes += m.bytes;
        try {
          batch->finish(w.slot, result_from_json(m.body.at("result")));
        } catch (const std::exception& e) {
          batch->finish(w.slot, TrialResult::failed(FailureReason::kPlantError,
                                                    "MPI rank " + std::to_string(w.rank) +
                                                        " sent an unreadable result: " + e.what()));
        }
        break;
      case kBye:
        w.status = Worker::Status::kStopped;
        break;
      default:
        break;  // heartbeats only refresh last_heard
    }
  }

  // Receives everything waiting; true if anything came.
  bool pump() {
    bool any = false;
    while (auto m = poll(*world, MPI_ANY_SOURCE)) {
      handle(*m);
      any = true;
    }
    return any;
  }

  void shut_down_workers();
};

namespace {

// ---------------------------------------------------------------------------------------------
class MpiExecutor final : public TrialExecutor {
 public:
  MpiExecutor(Session::State& state, std::vector<const TrialFactory*> factories)
      : state_(state), factories_(std::move(factories)), fingerprint_(fingerprint(factories_)) {
    settings_ = Settings::from_environment();
    state_.settings = settings_;
    state_.dispatched = true;
    budget_ = settings_.trial_budget;
    if (budget_ <= 0) {
      const double timeout =
          factories_.empty() ? 0.0 : factories_.front()->spec().episode.trial_timeout;
      budget_ = timeout > 0 ? 2 * timeout + 30 : 900;
    }
  }

  [[nodiscard]] std::size_t width() const override {
    std::size_t n = settings_.root_runs_trials ? 1 : 0;
    for (const Worker& w : state_.workers)
      if (w.status == Worker::Status::kStarting || w.status == Worker::Status::kReady ||
          w.status == Worker::Status::kBusy)
        ++n;
    return std::max<std::size_t>(1, n);
  }

  void evaluate(std::span<TrialTask> tasks) override {
    if (tasks.empty()) return;
    Batch batch;
    batch.tasks = tasks;
    for (std::size_t i = 0; i < tasks.size(); ++i) batch.pending.push_back(i);
    state_.batch = &batch;
    ++state_.batch_serial;
    std::thread local;
    if (settings_.root_runs_trials) local = std::thread([&] { run_local(batch); });
    // Whatever happens below, the local thread stops and is joined before `batch` goes away.
    struct Join {
      Batch& b;
      std::thread& t;
      Session::State& s;
      ~Join() {
        {
          std::lock_guard lock(b.mutex);
          b.stop = true;
        }
        b.changed.notify_all();
        if (t.joinable()) t.join();
        s.batch = nullptr;
      }
    } join{batch, local, state_};

    Backoff backoff;
    while (!batch.complete()) {
      bool progressed = false;
      try {
        progressed = state_.pump();
        progressed = dispatch(batch) || progressed;
      } catch (const boost::mpi::exception& e) {
        throw RuntimeFailure(std::string("MPI error while waiting for trial results: ") + e.what() +
                             " (finished trials are in the journal; --resume goes on)");
      }
      check_deadlines();
      if (!local.joinable() && !any_worker_usable()) {
        // No evaluator left but this thread: run what is left here.
        while (auto i = batch.take()) {
          batch.finish(*i, evaluate_task(factories_, tasks[*i]));
          ++state_.root_trials;
        }
      }
      if (progressed)
        backoff.busy();
      else
        backoff.idle();
    }
  }

 private:
  void run_local(Batch& batch) {
    for (;;) {
      std::size_t i = 0;
      {
        std::unique_lock lock(batch.mutex);
        batch.changed.wait(lock, [&] {
          return batch.stop || !batch.pending.empty() || batch.done == batch.tasks.size();
        });
        if (batch.stop || batch.pending.empty()) return;
        i = batch.pending.front();
        batch.pending.pop_front();
      }
      TrialResult r = evaluate_task(factories_, batch.tasks[i]);
      ++state_.root_trials;
      batch.finish(i, std::move(r));
    }
  }

  [[nodiscard]] bool any_worker_usable() const {
    for (const Worker& w : state_.workers)
      if (w.status == Worker::Status::kStarting || w.status == Worker::Status::kReady ||
          w.status == Worker::Status::kBusy)
        return true;
    return false;
  }

  // Hands pending trials to idle workers; true if any was sent.
  bool dispatch(Batch& batch) {
    bool sent = false;
    for (Worker& w : state_.workers) {
      if (w.status != Worker::Status::kReady) continue;
      if (w.fingerprint != fingerprint_) {
        w.status = Worker::Status::kUnusable;
        w.note = "MPI rank " + std::to_string(w.rank) +
                 " loaded different cases or settings than rank 0 (fingerprint " + w.fingerprint +
                 " vs " + fingerprint_ + "): do all ranks see the same files?";
        SIMTUNE_LOG_WARN("{}", w.note);
        continue;
      }
      const auto i = batch.take();
      if (!i) break;
      const TrialTask& t = batch.tasks[*i];
      const std::uint64_t ticket = state_.next_ticket++;
      const nlohmann::json task = {
          {"ticket", ticket}, {"task", task_to_json(t, factories_.at(t.factory)->plant_info())}};
      try {
        if (w.sending) w.sending->wait();
        w.outbox = nlohmann::json::to_cbor(task);
        w.sending =
            state_.world->isend(w.rank, kTask, reinterpret_cast<const char*>(w.outbox.data()),
                                static_cast<int>(w.outbox.size()));
      } catch (const boost::mpi::exception& e) {
        // Never reached the worker, so the trial did not run: it goes back to the queue.
        w.status = Worker::Status::kLost;
        w.note = "MPI rank " + std::to_string(w.rank) + " could not be sent a trial: " + e.what();
        SIMTUNE_LOG_WARN("{}", w.note);
        batch.give_back(*i);
        continue;
      }
      ++state_.tasks_sent;
      state_.task_bytes += w.outbox.size();
      w.status = Worker::Status::kBusy;
      w.ticket = ticket;
      w.slot = *i;
      w.batch = state_.batch_serial;
      w.busy_since = w.last_heard = Clock::now();
      sent = true;
    }
    return sent;
  }

  void check_deadlines() {
    const auto now = Clock::now();
    for (Worker& w : state_.workers) {
      const std::string who = "MPI rank " + std::to_string(w.rank);
      if (w.status == Worker::Status::kBusy) {
        if (seconds(now - w.busy_since) > budget_) {
          state_.lose(w, FailureReason::kTimeout,
                      who + " returned no result within the trial budget of " + fmt(budget_) +
                          " s (SIMTUNE_MPI_TRIAL_BUDGET); the rank is no longer used");
        } else if (seconds(now - w.last_heard) > settings_.heartbeat_timeout) {
          state_.lose(w, FailureReason::kPlantError,
                      who + " went silent during the trial (no heartbeat for " +
                          fmt(settings_.heartbeat_timeout) +
                          " s, SIMTUNE_MPI_HEARTBEAT_TIMEOUT): the process died or is stuck "
                          "outside simtune; the rank is no longer used");
        }
      } else if (w.status == Worker::Status::kStarting &&
                 seconds(now - state_.started) > settings_.startup_timeout) {
        w.status = Worker::Status::kLost;
        w.note = who + " did not report ready within " + fmt(settings_.startup_timeout) +
                 " s (SIMTUNE_MPI_STARTUP_TIMEOUT)";
        SIMTUNE_LOG_WARN("{}", w.note);
      }
    }
  }

  Session::State& state_;
  std::vector<const TrialFactory*> factories_;
  std::string fingerprint_;
  Settings settings_;
  double budget_ = 900;
};

// ---------------------------------------------------------------------------------------------
// Worker side: the loop that serves trials.
// A task as received from rank 0: rebuilt against this rank's registry, then evaluated.
TrialResult evaluate_wire_task(const WorkerLoad& loaded, int rank, const nlohmann::json& message) {
  const std::string who = "MPI rank " + std::to_string(rank);
  try {
    const nlohmann::json& wire = message.at("task");
    const auto index = wire.at("factory").get<std::size_t>();
    if (index >= loaded.factories->size())
      return TrialResult::failed(FailureReason::kPlantError,
                                 who + " has " + std::to_string(loaded.factories->size()) +
                                     " trial factories, asked for #" + std::to_string(index));
    const TrialFactory& factory = (*loaded.factories)[index];
    const TrialTask task = task_from_json(wire, *loaded.registry, factory.plant_info());
    return evaluate_task(loaded.factories->pointers(), task);
  } catch (const InputError& e) {
    return TrialResult::failed(FailureReason::kControllerError,
                               who + " could not rebuild the controller set: " + describe(e));
  } catch (const std::exception& e) {
    return TrialResult::failed(FailureReason::kPlantError, who + ": trial threw: " + e.what());
  }
}

// With an empty `load` the worker only takes part in the shutdown (a subcommand without trials).
int serve(Session::State& state, const WorkerLoader& load) {
  state.served = true;
  const boost::mpi::communicator& world = *state.world;
  Settings settings;
  try {
    settings = Settings::from_environment();
  } catch (const InputError&) {
    // Rank 0 reads the same variables and reports the error; the defaults do here.
  }
  WorkerLoad loaded;
  nlohmann::json hello;
  try {
    if (load) {
      loaded = load();
      if (!loaded.factories) throw RuntimeFailure("the worker's loader built no trial factories");
      hello = {{"ok", true}, {"fingerprint", fingerprint(loaded.factories->pointers())}};
    } else {
      hello = {{"ok", false}, {"idle", true}};
    }
  } catch (const InputError& e) {
    hello = {{"ok", false}, {"error", describe(e)}};
  } catch (const std::exception& e) {
    hello = {{"ok", false}, {"error", e.what()}};
  }
  send_now(world, kRoot, kHello, hello);
  const bool usable = hello["ok"].get<bool>();

  Backoff backoff;
  for (;;) {
    auto m = poll(world, kRoot);
    if (!m) {
      backoff.idle();
      continue;
    }
    backoff.busy();
    if (m->tag == kShutdown) {
      send_now(world, kRoot, kBye, nlohmann::json::object());
      return 0;  // rank 0 reports what went wrong; a non-zero code here would end its job early
    }
    if (m->tag != kTask) continue;
    const std::uint64_t ticket = m->body.value("ticket", std::uint64_t{0});
    TrialResult result;
    if (!usable) {
      result = TrialResult::failed(FailureReason::kPlantError,
                                   "MPI rank " + std::to_string(state.rank) +
                                       " could not load: " + hello.value("error", ""));
    } else {
      // The trial runs on its own thread so that this one can send heartbeats; only this thread
      // calls MPI (MPI_THREAD_FUNNELED).
      auto future = std::async(std::launch::async,
                               [&] { return evaluate_wire_task(loaded, state.rank, m->body); });
      const auto interval = std::chrono::duration<double>(settings.heartbeat_interval);
      while (future.wait_for(interval) != std::future_status::ready)
        send_now(world, kRoot, kHeartbeat, {{"ticket", ticket}});
      result = future.get();
    }
    send_now(world, kRoot, kResult, {{"ticket", ticket}, {"result", result_to_json(result)}});
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
void Session::State::shut_down_workers() {
  const auto now = Clock::now();
  std::vector<std::optional<boost::mpi::request>> sends(workers.size());
  std::vector<Bytes> bytes(workers.size());
  std::vector<Clock::time_point> deadline(workers.size(), now + std::chrono::seconds(30));
  for (std::size_t i = 0; i < workers.size(); ++i) {
    Worker& w = workers[i];
    if (w.status == Worker::Status::kLost || w.status == Worker::Status::kStopped) continue;
    // A busy worker (rank 0 is leaving early) finishes its trial first; a starting one its load.
    if (w.status == Worker::Status::kStarting)
      deadline[i] = started + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(settings.startup_timeout));
    deadline[i] = std::max(deadline[i], now + std::chrono::seconds(30));
    try {
      bytes[i] = nlohmann::json::to_cbor(nlohmann::json::object());
      sends[i] = world->isend(w.rank, kShutdown, reinterpret_cast<const char*>(bytes[i].data()),
                              static_cast<int>(bytes[i].size()));
    } catch (const boost::mpi::exception& e) {
      w.status = Worker::Status::kLost;
      w.note = "MPI rank " + std::to_string(w.rank) + " could not be told to stop: " + e.what();
    }
  }
  Backoff backoff;
  for (;;) {
    bool waiting = false;
    try {
      if (pump()) backoff.busy();
    } catch (const boost::mpi::exception& e) {
      SIMTUNE_LOG_WARN("MPI: error while shutting down: {}", e.what());
      break;
    }
    const auto t = Clock::now();
    for (std::size_t i = 0; i < workers.size(); ++i) {
      Worker& w = workers[i];
      if (w.status == Worker::Status::kLost || w.status == Worker::Status::kStopped) continue;
      if (t > deadline[i]) {
        w.status = Worker::Status::kLost;
        w.note = "MPI rank " + std::to_string(w.rank) + " did not acknowledge the shutdown";
        continue;
      }
      waiting = true;
    }
    if (!waiting) break;
    backoff.idle();
  }
  for (std::size_t i = 0; i < workers.size(); ++i)
    if (sends[i] && workers[i].status == Worker::Status::kStopped) sends[i]->wait();
}

Session::Session() : state_(std::make_unique<State>()) {
  current_session = this;
  if (!launched_by_mpirun()) return;
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    std::cerr << "simtune: MPI_Init_thread failed\n";
    std::exit(kExitFailed);
  }
  // Errors come back as boost::mpi::exception instead of ending the job, so that rank 0 can give
  // up on one worker and carry on.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  state_->active = true;
  state_->world = std::make_unique<boost::mpi::communicator>();
  state_->rank = state_->world->rank();
  state_->size = state_->world->size();
  for (int r = 1; r < state_->size; ++r) {
    Worker w;
    w.rank = r;
    w.last_heard = state_->started;
    state_->workers.push_back(std::move(w));
  }
  if (state_->rank == kRoot) {
    try {
      state_->settings = Settings::from_environment();
    } catch (const InputError&) {
      // Reported by the executor, where the command turns it into exit code 2.
    }
  }
}

Session::~Session() {
  if (current_session == this) current_session = nullptr;
  State& s = *state_;
  if (!s.active) return;
  if (s.rank != kRoot && !s.served) mpi::serve(s, nullptr);
  if (s.rank == kRoot) {
    s.shut_down_workers();
    std::string counts = "rank 0: " + std::to_string(s.root_trials);
    bool lost = false;
    for (const Worker& w : s.workers) {
      counts += ", rank " + std::to_string(w.rank) + ": " + std::to_string(w.trials);
      if (w.status == Worker::Status::kUnusable && w.note != "no trials to serve")
        counts += " (unusable: " + w.note + ")";
      if (w.status == Worker::Status::kLost) {
        counts += " (lost: " + w.note + ")";
        lost = true;
      }
    }
    if (s.dispatched || lost) {
      std::cerr << "simtune: MPI: " << s.size << " ranks; trials evaluated by " << counts << '\n';
      auto mean = [](std::size_t total, std::size_t n) { return n ? total / n : 0; };
      std::cerr << "simtune: MPI: " << s.tasks_sent << " tasks sent (mean "
                << mean(s.task_bytes, s.tasks_sent) << " B), " << s.results_received
                << " results received (mean " << mean(s.result_bytes, s.results_received)
                << " B)\n";
    }
    if (lost) {
      std::cerr << "simtune: MPI: ending the job with MPI_Abort: MPI_Finalize would wait for the "
                   "lost rank(s) forever. The results above are complete and saved.\n";
      std::cout.flush();
      std::cerr.flush();
      MPI_Abort(MPI_COMM_WORLD, kExitFailed);
    }
  }
  s.world.reset();
  MPI_Finalize();
}

bool Session::active() const { return state_->active; }
int Session::rank() const { return state_->rank; }
int Session::size() const { return state_->size; }

int Session::serve(const WorkerLoader& load) { return mpi::serve(*state_, load); }

ExecutorFactory Session::executor_factory() {
  if (!state_->active || state_->rank != kRoot || state_->size < 2) return {};
  State* state = state_.get();
  return [state](std::vector<const TrialFactory*> factories,
                 std::size_t /*jobs: one trial per rank*/) -> std::unique_ptr<TrialExecutor> {
    return std::make_unique<MpiExecutor>(*state, std::move(factories));
  };
}

ExecutorFactory executor_factory() {
  return current_session ? current_session->executor_factory() : ExecutorFactory{};
}

}  // namespace simtune::mpi

#endif  // SIMTUNE_HAVE_MPI
