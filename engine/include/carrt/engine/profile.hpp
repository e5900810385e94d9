#pragma once
// Built-in profiling of a solve: exclusive wall time, calls and items per phase
// of Algorithm 2, optional periodic snapshots, and an optional Chrome
// trace-event recording (chrome://tracing, ui.perfetto.dev).
#include <array>
#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace carrt {

#ifdef CARRT_NO_PROFILING
inline constexpr bool kProfilingCompiledIn = false;
#else
inline constexpr bool kProfilingCompiledIn = true;
#endif

enum class Phase : std::uint8_t {
  Sample,          // Sample(X_free), items = attempts
  Nearest,         // Nearest_Neighbor(T, x_rand)
  Near,            // Near(T_e, x_new), items = vertices returned
  CeSample,        // CE_Extend: drawing samples from the Gaussians, items = samples
  CeEvaluate,      // CE_Extend: rollouts / polyline costs, items = rollout steps or segments
  CeSelect,        // CE_Extend: elite selection (one or two layers)
  CeUpdate,        // CE_Extend: refit of means and covariances (eqs. 3-4)
  CeExtend,        // CE_Extend itself (calls = CE extensions): set-up and the final rollout
  Fragment,        // Fragment(P*, rho), items = points
  ChooseParent,    // Choose_Parent bookkeeping (without its edge costs, collision checks, Near)
  EdgeCost,        // exact edge costs, items = edges
  CollisionCheck,  // CollisionFree, items = segments
  RewireT,         // rewiring in Plan_DoubleTrees (both trees)
  RewireTe,        // rewiring in Plan_SingleTree (T_e)
  UpdateTree,      // Update_Tree, items = vertices pulled into T
  Polish,          // the polish phase (PathRefiner), items = improvements published
  kCount
};

inline constexpr std::array<const char*, static_cast<std::size_t>(Phase::kCount)> kPhaseNames = {
    "sample",    "nearest",   "near",        "ce_sample",     "ce_evaluate", "ce_select",
    "ce_update", "ce_extend", "fragment",    "choose_parent", "edge_cost",   "collision_check",
    "rewire_T",  "rewire_Te", "update_tree", "polish"};

struct PhaseStats {
  double time_s = 0.0;  // exclusive: time inside nested phases is not counted here
  std::uint64_t calls = 0;
  std::uint64_t items = 0;
};

/// Per-phase totals of one solve. Exclusive times never overlap, so their sum
/// is at most the solve's wall time; the rest is loop overhead.
struct Profile {
  bool enabled = false;
  std::array<PhaseStats, static_cast<std::size_t>(Phase::kCount)> phases{};
  const PhaseStats& operator[](Phase p) const { return phases[static_cast<std::size_t>(p)]; }
  double total_time_s() const {
    double t = 0;
    for (const auto& p : phases) t += p.time_s;
    return t;
  }
  /// Parallel growth: time of speculative work computed and then thrown away
  /// (its sample's nearest vertex changed before its commit). Not in `phases`.
  double discarded_s = 0.0;
  /// Adds another worker's totals (parallel growth sums the workers' profiles).
  void add(const Profile& o) {
    for (std::size_t i = 0; i < phases.size(); ++i) {
      phases[i].time_s += o.phases[i].time_s;
      phases[i].calls += o.phases[i].calls;
      phases[i].items += o.phases[i].items;
    }
    discarded_s += o.discarded_s;
  }
  /// Moves work that was computed and thrown away out of `phases` into `discarded_s`.
  void discard(const Profile& spent) {
    for (std::size_t i = 0; i < phases.size(); ++i) {
      phases[i].time_s -= spent.phases[i].time_s;
      phases[i].calls -= spent.phases[i].calls;
      phases[i].items -= spent.phases[i].items;
    }
    discarded_s += spent.total_time_s();
  }
};

/// A snapshot taken every `profile_every` iterations (cumulative counters).
struct ProfileSample {
  std::uint64_t iterations = 0;
  double t = 0.0;
  std::uint64_t vertices_t = 0, vertices_te = 0;
  std::uint64_t long_extensions = 0, standard_extensions = 0;
  Profile profile;
};

/// One begin or end event of the trace, in microseconds since the solve started.
struct TraceEvent {
  Phase phase;
  char kind;  // 'B' or 'E'
  double ts_us;
};

/// Trace events by worker track (index 0 is the solving thread).
struct PhaseTrace {
  std::vector<std::vector<TraceEvent>> tracks;
  std::uint64_t recorded_iterations = 0;
  bool empty() const {
    for (const auto& t : tracks)
      if (!t.empty()) return false;
    return true;
  }
};

/// Exclusive phase timing with an explicit stack: entering a nested phase stops
/// the clock of the enclosing one, so one clock reading serves both. When
/// disabled, every call returns at its first branch. Threading: one thread calls
/// enter/leave; a worker writes only trace.tracks[its slot + 1]. Parallel growth
/// gives each worker thread a profiler of its own and sums them at the end.
class PhaseProfiler {
 public:
  using Clock = std::chrono::steady_clock;

  void start(bool enabled, Clock::time_point t0, std::size_t worker_tracks) {
    profile = Profile{};
    profile.enabled = enabled && kProfilingCompiledIn;
    t0_ = t0;
    depth_ = 0;
    trace.tracks.assign(worker_tracks + 1, {});
  }
  bool enabled() const { return kProfilingCompiledIn && profile.enabled; }
  bool tracing() const { return tracing_now_; }
  void set_tracing(bool on) {
    tracing_now_ = on && profile.enabled;
    if (tracing_now_) ++trace.recorded_iterations;
  }

  void enter(Phase p, std::uint64_t items, bool count_call = true) {
    if (!enabled()) return;
    const auto now = Clock::now();
    if (depth_ > 0) at(stack_[depth_ - 1]).time_s += seconds(now - mark_);
    stack_[depth_++] = p;
    at(p).calls += count_call ? 1 : 0;
    at(p).items += items;
    mark_ = now;
    if (tracing_now_) trace.tracks[0].push_back({p, 'B', micros(now)});
  }
  void leave() {
    if (!enabled()) return;
    const auto now = Clock::now();
    const Phase p = stack_[--depth_];
    at(p).time_s += seconds(now - mark_);
    mark_ = now;
    if (tracing_now_) trace.tracks[0].push_back({p, 'E', micros(now)});
  }
  void add_items(Phase p, std::uint64_t n) {
    if (enabled()) at(p).items += n;
  }
  /// A begin/end event on a worker's own track (only while tracing).
  void worker_event(std::size_t slot, Phase p, char kind) {
    if (tracing_now_ && slot + 1 < trace.tracks.size())
      trace.tracks[slot + 1].push_back({p, kind, micros(Clock::now())});
  }
  /// A begin/end event on this profiler's own track 0 (parallel growth: one
  /// profiler per worker thread, whose track 0 becomes that worker's track).
  void own_event(Phase p, char kind) {
    if (tracing_now_) trace.tracks[0].push_back({p, kind, micros(Clock::now())});
  }

  class [[nodiscard]] Scope {
   public:
    Scope(PhaseProfiler& prof, Phase p, std::uint64_t items, bool count_call = true)
        : prof_(prof.enabled() ? &prof : nullptr) {
      if (prof_) prof_->enter(p, items, count_call);
    }
    ~Scope() {
      if (prof_) prof_->leave();
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PhaseProfiler* prof_;
  };
  Scope scope(Phase p, std::uint64_t items = 0) { return Scope(*this, p, items); }
  /// A scope that adds time and items but no call: work that completes a call
  /// counted elsewhere (parallel growth's commit of a speculative Choose_Parent).
  Scope continue_scope(Phase p, std::uint64_t items = 0) { return Scope(*this, p, items, false); }

  Profile profile;
  PhaseTrace trace;

 private:
  PhaseStats& at(Phase p) { return profile.phases[static_cast<std::size_t>(p)]; }
  static double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
  double micros(Clock::time_point t) const {
    return std::chrono::duration<double, std::micro>(t - t0_).count();
  }

  std::array<Phase, 16> stack_{};
  int depth_ = 0;
  Clock::time_point mark_{}, t0_{};
  bool tracing_now_ = false;
};

nlohmann::json profile_to_json(const Profile& p);
/// Chrome trace-event JSON: {"traceEvents": [...]} with B/E pairs, pid 1, one tid per track.
nlohmann::json trace_to_json(const PhaseTrace& t);

}  // namespace carrt
