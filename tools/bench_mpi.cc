#include "bench_mpi.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>

#include "carrt/engine/errors.hpp"
#include "carrt/engine/settings.hpp"

#ifdef CARRT_HAVE_MPI
#define OMPI_SKIP_MPICXX 1
#include <mpi.h>
#include <signal.h>
#include <tbb/concurrent_queue.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <list>
#include <map>
#include <optional>
#include <thread>
#endif

namespace carrt::bench {

void add_mpi_cli_options(CLI::App& sub, MpiOptions& o) {
  sub.add_flag(
      "--mpi", o.mpi,
      "Spread the jobs over the ranks of mpirun / srun; rank 0 journals and writes the outputs "
      "(docs/cluster.md)");
  sub.add_option("--mpi-master-jobs", o.master_jobs,
                 "With --mpi: job slots of rank 0 (default: --jobs; 0: it only hands out jobs)");
  sub.add_option("--mpi-timeout", o.timeout_s,
                 "With --mpi: seconds a rank may hold a job before the sweep aborts as 'rank lost' "
                 "(default: 2 x the largest deadline + 60; 0: never)");
  // Fault injection for the tests; not part of the interface.
  sub.add_option("--mpi-test-fail", o.test_fail)->check(CLI::IsMember({"exit", "hang"}))->group("");
}

int launcher_world_size() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"}) {
    const char* v = std::getenv(var);
    if (v == nullptr || *v == '\0') continue;
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    if (end != nullptr && *end == '\0' && n > 1) return static_cast<int>(n);
  }
  return 1;
}

namespace {

int run_checked(const CliOptions& o, const MpiOptions& m) {
  if (m.master_jobs < -1) throw InputError("--mpi-master-jobs: must be >= 0");
  if (!(m.timeout_s >= 0) && m.timeout_s != -1)  // NaN too
    throw InputError("--mpi-timeout: must be >= 0 seconds");
  if (!m.mpi) {
    const int n = launcher_world_size();
    if (n > 1)
      throw InputError(
          "bench: started as one of " + std::to_string(n) +
          " MPI processes without --mpi; each would run the whole sweep into the same --out. Add "
          "--mpi (docs/cluster.md)");
    if (m.master_jobs != -1 || m.timeout_s != -1 || !m.test_fail.empty())
      throw InputError("bench: --mpi-master-jobs and --mpi-timeout need --mpi");
  }
  // oneTBB arenas of ~10^5 slots crash on teardown (carrt::kMaxThreads).
  if (o.run.jobs > kMaxThreads) throw InputError(std::string("--jobs: ") + kMaxThreadsRule);
  if (o.threads_per_job > kMaxThreads)
    throw InputError(std::string("--threads-per-job: ") + kMaxThreadsRule);
  if (m.master_jobs > static_cast<int>(kMaxThreads))
    throw InputError("--mpi-master-jobs: must be <= 1024");
  return -1;
}

}  // namespace

#ifndef CARRT_HAVE_MPI

bool mpi_built() { return false; }

int run_bench_cli(const CliOptions& o, const MpiOptions& m, const std::vector<Backend>& backends) {
  run_checked(o, m);
  if (m.mpi)
    throw InputError(
        "--mpi: this carrt was built without MPI (install openmpi-bin and libopenmpi-dev, e.g. "
        "with "
        "tools/install-deps.sh, then configure the build again)");
  return run_cli(o, backends);
}

#else  // CARRT_HAVE_MPI

bool mpi_built() { return true; }

namespace {

namespace chr = std::chrono;
using nlohmann::json;
using Clock = chr::steady_clock;

// Message tags. Worker -> master: hello (its slot count, or why it cannot run),
// result (a JobOutput), fail (a job threw). Master -> worker: suite (empty: quit),
// job (a key), none (retire one slot: no more jobs).
constexpr int kTagSuite = 1, kTagHello = 2, kTagResult = 3, kTagFail = 4, kTagJob = 5, kTagNone = 6;
constexpr int kExitRankLost = 4;

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char buf[MPI_MAX_ERROR_STRING] = {};
  int len = 0;
  MPI_Error_string(rc, buf, &len);
  throw std::runtime_error(std::string("MPI: ") + what +
                           " failed: " + std::string(buf, static_cast<std::size_t>(len)));
}

/// Sleeps between polls when nothing happened: 50 us doubling to 1 ms. Open MPI's
/// blocking calls spin on a core, which would take it from the jobs.
class Backoff {
 public:
  void idle() {
    std::this_thread::sleep_for(delay_);
    delay_ = std::min(delay_ * 2, chr::microseconds(1000));
  }
  void reset() { delay_ = chr::microseconds(50); }

 private:
  chr::microseconds delay_{50};
};

/// MPI_Init_thread / MPI_Finalize and a private communicator whose errors return
/// (checked by check()) instead of aborting inside the library.
class Session {
 public:
  Session() {
    int provided = 0;
    // Only the main thread calls MPI; the jobs run on oneTBB worker threads.
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    if (provided < MPI_THREAD_FUNNELED) {
      MPI_Finalize();
      throw std::runtime_error("MPI: the library does not support MPI_THREAD_FUNNELED");
    }
    check(MPI_Comm_dup(MPI_COMM_WORLD, &comm_), "MPI_Comm_dup");
    check(MPI_Comm_set_errhandler(comm_, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
    check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
    check(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
    // Started by a launcher (mpirun, orted, slurmstepd), the ranks are its children.
    if (std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
        std::getenv("SLURM_STEP_ID") != nullptr)
      parent_ = ::getppid();
  }
  ~Session() {
    // MPI_Finalize synchronises the ranks while spinning on a core; wait for the
    // others here with test-and-sleep instead (rank 0 may still write outputs).
    MPI_Request req;
    Backoff backoff;
    try {
      while (!progress_sends()) backoff.idle();
    } catch (const std::exception&) {
      sends_.clear();
    }
    if (MPI_Ibarrier(comm_, &req) == MPI_SUCCESS) {
      int done = 0;
      while (MPI_Test(&req, &done, MPI_STATUS_IGNORE) == MPI_SUCCESS && !done) {
        exit_if_orphaned();
        backoff.idle();
      }
    }
    MPI_Comm_free(&comm_);
    MPI_Finalize();
  }
  Session(Session&) = delete;
  Session& operator=(Session&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  /// Sends without waiting for the receiver: a large message (a result) goes by
  /// rendezvous, and a blocking MPI_Send would spin until rank 0 next polls.
  void send(int dest, int tag, std::string text) {
    sends_.push_back({std::move(text), MPI_REQUEST_NULL});
    PendingSend& p = sends_.back();
    check(MPI_Isend(p.text.data(), static_cast<int>(p.text.size()), MPI_CHAR, dest, tag, comm_,
                    &p.request),
          "MPI_Isend");
    progress_sends();
  }

  /// Drops the sends that completed; true when none is pending.
  bool progress_sends() {
    for (auto it = sends_.begin(); it != sends_.end();) {
      int done = 0;
      check(MPI_Test(&it->request, &done, MPI_STATUS_IGNORE), "MPI_Test");
      it = done ? sends_.erase(it) : std::next(it);
    }
    return sends_.empty();
  }

  struct Message {
    int source = 0, tag = 0;
    std::string text;
  };
  /// The next message from `source` if one has arrived (never blocks).
  std::optional<Message> poll(int source = MPI_ANY_SOURCE) {
    progress_sends();
    int flag = 0;
    MPI_Status st;
    check(MPI_Iprobe(source, MPI_ANY_TAG, comm_, &flag, &st), "MPI_Iprobe");
    if (!flag) return std::nullopt;
    int count = 0;
    check(MPI_Get_count(&st, MPI_CHAR, &count), "MPI_Get_count");
    Message m{st.MPI_SOURCE, st.MPI_TAG, std::string(static_cast<std::size_t>(count), '\0')};
    check(MPI_Recv(m.text.data(), count, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, comm_,
                   MPI_STATUS_IGNORE),
          "MPI_Recv");
    return m;
  }

  /// Exits when the launcher that started this rank is gone (mpirun killed with
  /// SIGKILL cannot stop its ranks, which would otherwise go on writing the
  /// journal next to a --resume).
  void exit_if_orphaned() const {
    if (parent_ == 0 || ::getppid() == parent_) return;
    std::fprintf(stderr,
                 "carrt bench: rank %d: the MPI launcher is gone; stopping. The journal keeps "
                 "every finished job: "
                 "rerun the same command with --resume\n",
                 rank_);
    std::fflush(stderr);
    std::_Exit(1);
  }

  [[noreturn]] void abort(int code) const {
    MPI_Abort(comm_, code);
    std::_Exit(code);
  }

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
  pid_t parent_ = 0;  // 0: not started by a launcher
  struct PendingSend {
    std::string text;  // the buffer must live until the send completes
    MPI_Request request;
  };
  std::list<PendingSend> sends_;
};

/// `threads` jobs at a time on oneTBB worker threads of one arena, and as many
/// queued behind them (the look-ahead: a thread that finishes starts its next job
/// without waiting for a round trip to rank 0); the caller's (MPI) thread only
/// starts jobs and collects what finished.
class LocalSlots {
 public:
  struct Finished {
    JobKey key;
    std::optional<JobOutput> out;
    std::string error;  // when the job threw
  };

  LocalSlots(unsigned threads, std::function<JobOutput(const JobKey&)> run)
      : threads_(threads),
        // The calling thread stays outside the arena (it talks MPI), so every slot
        // needs a worker thread of its own: no slot reserved for it, and a thread
        // pool that large even when mpirun bound the rank to fewer cores.
        control_(tbb::global_control::max_allowed_parallelism,
                 std::max<std::size_t>(threads, 1) + 1),
        arena_(static_cast<int>(std::max(threads, 1u)), 0),
        run_(std::move(run)) {}
  ~LocalSlots() {
    // Enqueued jobs refer to this object: wait for them (outputs are dropped here
    // only on an error path).
    while (running_ > 0) {
      if (!poll()) std::this_thread::sleep_for(chr::milliseconds(1));
    }
  }
  LocalSlots(const LocalSlots&) = delete;
  LocalSlots& operator=(const LocalSlots&) = delete;

  unsigned threads() const { return threads_; }
  /// Jobs that may still be started: threads plus look-ahead, minus those held.
  unsigned free() const { return 2 * threads_ - running_; }
  /// Jobs started and not yet collected (running or queued).
  unsigned running() const { return running_; }

  void start(const JobKey& key) {
    ++running_;
    arena_.enqueue([this, key] {
      Finished f{key, std::nullopt, {}};
      try {
        f.out = run_(key);
      } catch (const std::exception& e) {
        f.error = e.what();
        if (f.error.empty()) f.error = "unknown error";
      }
      done_.push(std::move(f));
    });
  }

  std::optional<Finished> poll() {
    Finished f;
    if (!done_.try_pop(f)) return std::nullopt;
    --running_;
    return f;
  }

 private:
  unsigned threads_;
  unsigned running_ = 0;  // touched by the calling thread only
  tbb::global_control control_;
  tbb::task_arena arena_;
  std::function<JobOutput(const JobKey&)> run_;
  tbb::concurrent_queue<Finished> done_;
};

json key_json(const JobKey& k) {
  return {{"scenario", k.scenario}, {"planner", k.planner}, {"seed", k.seed}};
}
JobKey key_from(const json& j) {
  return {j.at("scenario").get<std::string>(), j.at("planner").get<std::string>(),
          j.at("seed").get<std::uint64_t>()};
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

unsigned slots_of(unsigned jobs) {
  return jobs > 0 ? jobs : static_cast<unsigned>(tbb::info::default_concurrency());
}

// Master: what it knows about each worker rank.
struct Peer {
  bool hello = false;                          // sent its thread count (or failed to start)
  unsigned threads = 0;                        // jobs it runs at a time
  unsigned tokens = 0, free = 0, retired = 0;  // jobs it may hold (threads + look-ahead)
  std::map<JobKey, Clock::time_point> held;    // jobs handed out, not yet answered
};

class Master {
 public:
  explicit Master(Session& s) : s_(s), peers_(static_cast<std::size_t>(s.size())) {}
  void set_timeout(double seconds) { timeout_s_ = seconds; }

  /// The JobLoop of run_suite: dispatches `todo` to the local and the remote
  /// slots until at most n_run are recorded, every rank retired every slot and
  /// nothing runs. A failed job stops the handing out; the jobs still running
  /// finish and are recorded, then the first failure is thrown.
  std::size_t run(const std::vector<JobKey>& todo, std::size_t n_run, unsigned local_slots,
                  const std::function<JobOutput(const JobKey&)>& run_job,
                  const std::function<void(const JobOutput&)>& record) {
    LocalSlots local(local_slots, run_job);
    std::size_t next = 0, recorded = 0;
    try {
      loop(todo, n_run, local, record, next, recorded);
    } catch (const std::exception& e) {
      // A broken message or a failed MPI call: the protocol cannot be trusted to
      // retire the ranks, so stop all of them (the journal keeps whole lines).
      std::fprintf(
          stderr,
          "carrt bench: internal error on rank 0: %s; aborting the sweep (rerun with --resume)\n",
          e.what());
      std::fflush(stderr);
      s_.abort(1);
    }
    if (!error_.empty()) {
      if (error_is_input_) throw InputError(error_);
      throw std::runtime_error(error_);
    }
    return recorded;
  }

  /// Retires every worker without handing out jobs (after an error before the
  /// loop), so that they finish instead of waiting.
  void dismiss(bool suite_sent) {
    if (!suite_sent) {
      for (int r = 1; r < s_.size(); ++r) s_.send(r, kTagSuite, "");
      return;
    }
    error_ = error_.empty() ? "dismissed" : error_;
    auto ignore = [](const JobOutput&) {};
    std::size_t n = 0;
    Backoff backoff;
    for (;;) {
      while (auto msg = s_.poll()) handle(*msg, ignore, n);
      bool all = true;
      for (int r = 1; r < s_.size(); ++r) {
        Peer& p = peers_[static_cast<std::size_t>(r)];
        for (; p.free > 0; --p.free, ++p.retired) s_.send(r, kTagNone, "");
        all = all && p.hello && p.retired == p.tokens;
      }
      if (all) return;
      s_.exit_if_orphaned();
      backoff.idle();
    }
  }

 private:
  void loop(const std::vector<JobKey>& todo, std::size_t n_run, LocalSlots& local,
            const std::function<void(const JobOutput&)>& record, std::size_t& next,
            std::size_t& recorded) {
    const auto t0 = Clock::now();
    Backoff backoff;
    auto next_job = [&]() -> std::optional<JobKey> {
      if (!next_job_possible(next, todo.size(), n_run)) return std::nullopt;
      return todo[next++];
    };
    for (;;) {
      bool busy = false;
      while (auto f = local.poll()) {
        busy = true;
        if (f->out) {
          record(*f->out);
          ++recorded;
        } else {
          fail("job " + f->key.str() + " on rank 0: " + f->error, false);
        }
      }
      while (auto msg = s_.poll()) {
        busy = true;
        handle(*msg, record, recorded);
      }
      // Look-ahead jobs only while more jobs remain than threads run them; in the
      // tail a job goes only where a thread is idle, so no job waits behind
      // another while a thread elsewhere has nothing to do.
      unsigned threads = local.threads();
      for (const auto& p : peers_) threads += p.threads;
      auto plenty = [&] { return std::min(todo.size(), n_run) - next > threads; };
      while (local.free() > 0 && (plenty() || local.running() < local.threads())) {
        auto k = next_job();
        if (!k) break;
        local.start(*k);
      }
      for (int r = 1; r < s_.size(); ++r) {
        Peer& p = peers_[static_cast<std::size_t>(r)];
        while (p.free > 0) {
          if (!next_job_possible(next, todo.size(), n_run)) {
            --p.free;
            s_.send(r, kTagNone, "");
            ++p.retired;
          } else if (plenty() || p.held.size() < p.threads) {
            --p.free;
            const JobKey k = *next_job();
            s_.send(r, kTagJob, key_json(k).dump());
            p.held[k] = Clock::now();
          } else {
            break;
          }
        }
      }
      bool all_retired = true;
      for (int r = 1; r < s_.size(); ++r) {
        const Peer& p = peers_[static_cast<std::size_t>(r)];
        all_retired = all_retired && p.hello && p.retired == p.tokens;
      }
      if (all_retired && local.running() == 0 && !next_job_possible(next, todo.size(), n_run))
        break;
      watch(t0);
      s_.exit_if_orphaned();
      if (busy)
        backoff.reset();
      else
        backoff.idle();
    }
  }

  bool next_job_possible(std::size_t next, std::size_t n_todo, std::size_t n_run) const {
    return error_.empty() && next < n_todo && next < n_run;
  }

  void fail(const std::string& what, bool input_error) {
    if (!error_.empty()) return;  // the first failure is the one reported
    error_ = what;
    error_is_input_ = input_error;
    std::fprintf(stderr, "carrt bench: %s; finishing the running jobs, handing out no more\n",
                 what.c_str());
  }

  template <class Record>
  void handle(const Session::Message& m, const Record& record, std::size_t& recorded) {
    Peer& p = peers_[static_cast<std::size_t>(m.source)];
    const std::string who = "rank " + std::to_string(m.source);
    if (m.tag == kTagHello) {
      const json j = json::parse(m.text);
      p.hello = true;
      if (j.contains("error")) {
        fail(who + " cannot run jobs: " + j["error"].get<std::string>(),
             j.value("input_error", false));
        return;
      }
      p.threads = j.at("threads").get<unsigned>();
      p.tokens = p.free = j.at("tokens").get<unsigned>();
      return;
    }
    if (m.tag == kTagResult || m.tag == kTagFail) {
      const json j = json::parse(m.text);
      const JobKey key = key_from(m.tag == kTagResult ? j.at("key") : j.at("job"));
      if (!p.held.erase(key))
        throw std::runtime_error(who + " answered job " + key.str() + ", which it was not given");
      ++p.free;
      if (m.tag == kTagFail) {
        fail("job " + key.str() + " on " + who + ": " + j.at("error").get<std::string>(), false);
        return;
      }
      record(JobOutput::from_json(j));
      ++recorded;
      return;
    }
    throw std::runtime_error(who + " sent a message with unknown tag " + std::to_string(m.tag));
  }

  // A rank that holds a job far beyond its budget, or never says hello, is lost:
  // abort the whole sweep (the journal keeps what finished) instead of waiting.
  void watch(Clock::time_point t0) {
    if (timeout_s_ <= 0) return;
    const auto now = Clock::now();
    const auto limit = chr::duration<double>(timeout_s_);
    for (int r = 1; r < s_.size(); ++r) {
      const Peer& p = peers_[static_cast<std::size_t>(r)];
      std::string what;
      if (!p.hello && now - t0 > limit) what = "did not start within " + seconds(timeout_s_);
      for (const auto& [key, since] : p.held)
        if (what.empty() && now - since > limit)
          what = "holds job " + key.str() + " for more than " + seconds(timeout_s_);
      if (what.empty()) continue;
      std::fprintf(stderr,
                   "carrt bench: rank %d %s (--mpi-timeout): the rank is lost or stuck; aborting "
                   "the sweep. The "
                   "journal keeps every finished job: rerun the same command with --resume\n",
                   r, what.c_str());
      std::fflush(stderr);
      s_.abort(kExitRankLost);
    }
  }

  Session& s_;
  std::vector<Peer> peers_;
  double timeout_s_ = 0;
  std::string error_;
  bool error_is_input_ = false;
};

void worker(Session& s, const CliOptions& o, const MpiOptions& m,
            const std::vector<Backend>& backends) {
  Backoff backoff;
  Session::Message msg;
  for (;;) {
    if (auto got = s.poll(0)) {
      msg = *got;
      break;
    }
    s.exit_if_orphaned();
    backoff.idle();
  }
  if (msg.tag != kTagSuite)
    throw std::runtime_error("rank 0 sent an unexpected message before the suite");
  if (msg.text.empty()) return;  // the master failed before the sweep
  std::optional<Suite> suite;
  std::optional<PreparedSuite> prepared;
  try {
    suite = parse_suite(json::parse(msg.text), {});
    prepared = prepare_suite(*suite, backends);
  } catch (const std::exception& e) {
    // The master reports it (and exits with its code); this rank finishes cleanly.
    s.send(
        0, kTagHello,
        json{{"error", e.what()}, {"input_error", dynamic_cast<const InputError*>(&e) != nullptr}}
            .dump());
    return;
  }
  const unsigned threads = slots_of(o.run.jobs);
  LocalSlots local(threads, [&](const JobKey& key) { return prepared->run(*suite, key); });
  const unsigned tokens = local.free();
  s.send(0, kTagHello, json{{"threads", threads}, {"tokens", tokens}}.dump());
  unsigned retired = 0, answered = 0;
  backoff.reset();
  while (retired < tokens || local.running() > 0) {
    bool busy = false;
    while (auto f = local.poll()) {
      busy = true;
      ++answered;
      if (f->out)
        s.send(0, kTagResult, f->out->to_json().dump());
      else
        s.send(0, kTagFail, json{{"job", key_json(f->key)}, {"error", f->error}}.dump());
    }
    while (auto got = s.poll(0)) {
      busy = true;
      if (got->tag == kTagNone) {
        ++retired;
      } else if (got->tag == kTagJob) {
        if (answered > 0 && s.rank() == 1 && !m.test_fail.empty()) {
          // Once its first result is out: dies holding jobs, without MPI_Finalize.
          if (m.test_fail == "exit") ::_exit(9);
          for (;;) ::pause();  // "hang": never answers again
        }
        local.start(key_from(json::parse(got->text)));
      } else {
        throw std::runtime_error("rank 0 sent a message with unknown tag " +
                                 std::to_string(got->tag));
      }
    }
    s.exit_if_orphaned();
    if (busy)
      backoff.reset();
    else
      backoff.idle();
  }
}

// mpirun (and srun, scancel, pre-emption) stop the ranks with SIGTERM, e.g. when
// another rank died. Say so on rank 0 before going; the journal holds whole lines.
extern "C" void on_sigterm(int) {
  static const char msg[] =
      "\ncarrt bench: terminated by SIGTERM (an MPI rank died, or the job was cancelled or "
      "pre-empted). The "
      "journal keeps every finished job: rerun the same command with --resume\n";
  const ssize_t n = ::write(2, msg, sizeof msg - 1);
  (void)n;
  ::_exit(128 + SIGTERM);
}

class SigtermMessage {
 public:
  SigtermMessage() {
    struct sigaction sa {};
    sa.sa_handler = &on_sigterm;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGTERM, &sa, &old_);
  }
  ~SigtermMessage() { sigaction(SIGTERM, &old_, nullptr); }
  SigtermMessage(const SigtermMessage&) = delete;
  SigtermMessage& operator=(const SigtermMessage&) = delete;

 private:
  struct sigaction old_ {};
};

int master(Session& s, const CliOptions& o, const MpiOptions& m,
           const std::vector<Backend>& backends) {
  SigtermMessage sigterm;
  Master mst(s);
  std::optional<Suite> suite;
  unsigned local_slots = 0;
  try {
    suite = suite_from_cli(o, backends);
    local_slots = m.master_jobs >= 0 ? static_cast<unsigned>(m.master_jobs) : slots_of(o.run.jobs);
    if (local_slots == 0 && s.size() == 1)
      throw InputError("--mpi-master-jobs 0: with one rank nobody would run the jobs");
  } catch (...) {
    mst.dismiss(false);
    throw;
  }
  mst.set_timeout(m.timeout_s >= 0 ? m.timeout_s : 2 * suite->deadlines.back() + 60);
  for (int r = 1; r < s.size(); ++r) s.send(r, kTagSuite, suite->to_json().dump());
  RunOptions ro = o.run;
  ro.progress = !o.no_progress;
  bool looped = false;
  ro.loop = [&](const std::vector<JobKey>& todo, std::size_t n_run,
                const std::function<JobOutput(const JobKey&)>& run,
                const std::function<void(const JobOutput&)>& record) {
    looped = true;
    return mst.run(todo, n_run, local_slots, run, record);
  };
  RunReport r;
  try {
    r = run_suite(*suite, ro, backends);
  } catch (...) {
    // Failed before the loop (journal, c_ref): the workers still wait for jobs.
    // Inside it, Master::run retired them before throwing.
    if (!looped) mst.dismiss(true);
    throw;
  }
  return report_end(r, ro.out_dir, " on " + std::to_string(s.size()) + " MPI ranks");
}

}  // namespace

int run_bench_cli(const CliOptions& o, const MpiOptions& m, const std::vector<Backend>& backends) {
  run_checked(o, m);
  if (!m.mpi) return run_cli(o, backends);
  Session s;
  if (s.rank() != 0) {
    try {
      worker(s, o, m, backends);
    } catch (const std::exception& e) {
      // Rank 0 would wait for this rank's jobs: stop everyone, saying why.
      std::fprintf(stderr, "carrt bench: rank %d: %s; aborting the sweep (rerun with --resume)\n",
                   s.rank(), e.what());
      std::fflush(stderr);
      s.abort(1);
    }
    return 0;
  }
  return master(s, o, m, backends);
}

#endif  // CARRT_HAVE_MPI

}  // namespace carrt::bench
