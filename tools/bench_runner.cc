#include "bench_runner.hpp"

#include <fcntl.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>

#include "carrt/engine/api.hpp"
#include "carrt/engine/reference.hpp"
#include "cli_checks.hpp"

#ifndef CARRT_SCENARIO_DIR
#define CARRT_SCENARIO_DIR "scenarios"
#endif

namespace carrt::bench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw InputError("suite field '" + field + "': " + what);
}

json num_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double num_from(const json& j) { return j.is_null() ? kInf : j.get<double>(); }

std::uint64_t get_uint(const json& j, const std::string& field) {
  if (!j.is_number_integer() ||
      (j.is_number_integer() && !j.is_number_unsigned() && j.get<long long>() < 0))
    fail(field, "must be a non-negative integer");
  return j.get<std::uint64_t>();
}

double get_number(const json& j, const std::string& field) {
  if (!j.is_number()) fail(field, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(field, "must be finite");
  return v;
}

void apply_block(const json& block, const std::string& path, PlannerSettings& s) {
  if (!block.is_object()) fail(path, "must be an object of planner settings");
  for (const auto& [k, v] : block.items()) {
    const std::string f = path + "." + k;
    if (k == "time_limit_s" || k == "checkpoints_s") fail(f, "is set by the suite's 'deadlines'");
    if (k == "seed") fail(f, "is set by the suite's 'seeds'");
    if (k == "threads") fail(f, "is set by the suite's 'threads_per_job'");
    if (k == "max_iterations") fail(f, "is set by the suite's 'max_iterations'");
    const auto& fields = setting_fields();
    // An init-capture: clang 14 cannot capture the structured binding itself.
    const auto it = std::find_if(fields.begin(), fields.end(),
                                 [&key = k](const SettingField& sf) { return key == sf.name; });
    if (it == fields.end()) fail(f, "unknown planner setting (docs/planners.md lists them)");
    if (it->integer) {
      const std::uint64_t u = get_uint(v, f);
      if (u > 1000000) fail(f, "must be <= 1000000");
      it->set(s, static_cast<double>(u));
    } else {
      it->set(s, get_number(v, f));
    }
  }
}

std::string fmt(double v, const char* spec = "%.12g") {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

std::string iso_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "UNKNOWN";
  return buf;
}

std::string cpu_info() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto p = line.find(':');
      if (p != std::string::npos) return line.substr(p + 2);
    }
  return "unknown";
}

}  // namespace

// ---- suite ---------------------------------------------------------------------

json Suite::to_json() const {
  json j;
  j["name"] = name;
  auto sc = json::array();
  for (const auto& s : scenarios) {
    json e = {{"file", s.file.string()}};
    if (s.c_ref) e["c_ref"] = *s.c_ref;
    sc.push_back(e);
  }
  j["scenarios"] = sc;
  j["planners"] = planners;
  j["seeds"] = seeds;
  j["deadlines"] = deadlines;
  j["threads_per_job"] = threads_per_job;
  j["max_iterations"] = max_iterations;
  j["settings"] = settings;
  return j;
}

Suite parse_suite(const json& j, const fs::path& base_dir) {
  if (!j.is_object()) fail("(top level)", "must be a JSON object");
  static const std::set<std::string> known = {"name",           "scenarios", "planners",
                                              "seeds",          "deadlines", "threads_per_job",
                                              "max_iterations", "settings"};
  for (const auto& [k, v] : j.items())
    if (!known.count(k))
      fail(k,
           "unknown field (expected name, scenarios, planners, seeds, deadlines, threads_per_job, "
           "max_iterations or settings)");
  Suite s;
  if (j.contains("name")) {
    if (!j["name"].is_string() || j["name"].get<std::string>().empty())
      fail("name", "must be a non-empty string");
    s.name = j["name"].get<std::string>();
  }
  if (!j.contains("scenarios")) fail("scenarios", "missing");
  if (!j["scenarios"].is_array() || j["scenarios"].empty())
    fail("scenarios", "must be a non-empty array");
  for (std::size_t i = 0; i < j["scenarios"].size(); ++i) {
    const json& e = j["scenarios"][i];
    const std::string f = "scenarios[" + std::to_string(i) + "]";
    ScenarioSpec spec;
    std::string file;
    if (e.is_string()) {
      file = e.get<std::string>();
    } else if (e.is_object()) {
      for (const auto& [k, v] : e.items())
        if (k != "file" && k != "c_ref")
          fail(f + "." + k, "unknown field (expected file or c_ref)");
      if (!e.contains("file")) fail(f + ".file", "missing");
      if (!e["file"].is_string()) fail(f + ".file", "must be a string");
      file = e["file"].get<std::string>();
      if (e.contains("c_ref")) {
        const double c = get_number(e["c_ref"], f + ".c_ref");
        if (!(c > 0)) fail(f + ".c_ref", "must be > 0");
        spec.c_ref = c;
      }
    } else {
      fail(f, "must be a file name or an object {\"file\": ..., \"c_ref\": ...}");
    }
    if (file.empty()) fail(f, "empty file name");
    spec.file =
        fs::path(file).is_absolute() ? fs::path(file) : (base_dir / file).lexically_normal();
    s.scenarios.push_back(spec);
  }
  if (!j.contains("planners")) fail("planners", "missing");
  if (!j["planners"].is_array() || j["planners"].empty())
    fail("planners", "must be a non-empty array of names");
  for (std::size_t i = 0; i < j["planners"].size(); ++i) {
    const std::string f = "planners[" + std::to_string(i) + "]";
    if (!j["planners"][i].is_string()) fail(f, "must be a string");
    const std::string p = j["planners"][i].get<std::string>();
    if (std::find(s.planners.begin(), s.planners.end(), p) != s.planners.end())
      fail(f, "duplicate planner '" + p + "'");
    s.planners.push_back(p);
  }
  if (!j.contains("seeds")) fail("seeds", "missing");
  const json& seeds = j["seeds"];
  if (seeds.is_number_integer()) {
    const std::uint64_t n = get_uint(seeds, "seeds");
    if (n < 1 || n > 100000) fail("seeds", "a count must be in [1, 100000]");
    for (std::uint64_t k = 1; k <= n; ++k) s.seeds.push_back(k);
  } else if (seeds.is_array() && !seeds.empty()) {
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      const std::string f = "seeds[" + std::to_string(i) + "]";
      const std::uint64_t v = get_uint(seeds[i], f);
      if (std::find(s.seeds.begin(), s.seeds.end(), v) != s.seeds.end()) fail(f, "duplicate seed");
      s.seeds.push_back(v);
    }
    std::sort(s.seeds.begin(), s.seeds.end());
  } else {
    fail("seeds", "must be a count (1..N) or a non-empty array of non-negative integers");
  }
  if (!j.contains("deadlines")) fail("deadlines", "missing");
  if (!j["deadlines"].is_array() || j["deadlines"].empty())
    fail("deadlines", "must be a non-empty array of seconds");
  for (std::size_t i = 0; i < j["deadlines"].size(); ++i) {
    const std::string f = "deadlines[" + std::to_string(i) + "]";
    const double d = get_number(j["deadlines"][i], f);
    if (!(d > 0)) fail(f, "must be > 0 seconds");
    if (!s.deadlines.empty() && !(d > s.deadlines.back()))
      fail(f, "deadlines must be strictly increasing");
    s.deadlines.push_back(d);
  }
  if (j.contains("threads_per_job")) {
    const std::uint64_t t = get_uint(j["threads_per_job"], "threads_per_job");
    if (t > kMaxThreads) fail("threads_per_job", kMaxThreadsRule);
    s.threads_per_job = static_cast<unsigned>(t);
  }
  if (j.contains("max_iterations"))
    s.max_iterations = get_uint(j["max_iterations"], "max_iterations");
  if (j.contains("settings")) {
    if (!j["settings"].is_object())
      fail("settings", "must be an object {\"*\": {...}, \"<planner>\": {...}}");
    s.settings = j["settings"];
    for (const auto& [k, v] : s.settings.items())
      if (k != "*" && std::find(s.planners.begin(), s.planners.end(), k) == s.planners.end())
        fail("settings." + k, "not a planner of the suite");
    for (const auto& p : s.planners) planner_settings(s, p);  // every block must apply and validate
  }
  return s;
}

Suite load_suite(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError("suite file '" + file.string() + "': cannot be read");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw InputError("suite file '" + file.string() + "': malformed JSON: " + e.what());
  }
  try {
    return parse_suite(j, file.parent_path());
  } catch (const InputError& e) {
    throw InputError("suite file '" + file.string() + "': " + e.what());
  }
}

bool is_polish_label(const std::string& label) {
  return label.size() > kPolishSuffix.size() &&
         label.compare(label.size() - kPolishSuffix.size(), kPolishSuffix.size(), kPolishSuffix) ==
             0;
}

std::string polish_base(const std::string& label) {
  return label.substr(0, label.size() - kPolishSuffix.size());
}

CarrtLabel parse_carrt_label(const std::string& label) {
  if (is_polish_label(label)) return {parse_planner_kind(polish_base(label)), true};
  return {parse_planner_kind(label), false};
}

PlannerSettings planner_settings(const Suite& suite, const std::string& planner) {
  PlannerSettings s;
  if (suite.settings.contains("*")) apply_block(suite.settings["*"], "settings.*", s);
  if (suite.settings.contains(planner))
    apply_block(suite.settings[planner], "settings." + planner, s);
  // A polished solve is one solve per deadline (its polish comes at the end of
  // its own budget), so only the "+polish" labels (carrt's, or a backend's such
  // as carrt_ompl's) may polish; they default to a fifth of each budget.
  const bool polished = is_polish_label(planner);
  if (polished && s.polish == 0) s.polish = kDefaultPolishShare;
  if (!polished && s.polish > 0)
    fail("settings." + planner + ".polish",
         "polishes only under a planner label '<planner>+polish' (one solve per deadline)");
  s.time_limit_s = suite.deadlines.empty() ? 1.0 : suite.deadlines.back();
  s.checkpoints_s = suite.deadlines;
  s.threads = suite.threads_per_job;
  if (suite.max_iterations > 0) s.max_iterations = suite.max_iterations;
  try {
    // A backend's planners (OMPL's RRT* family) read range and rewire_factor as
    // RRT* does, and never eta.
    PlannerKind kind = PlannerKind::RrtStar;
    try {
      kind = parse_carrt_label(planner).kind;
    } catch (const InputError&) {
    }
    s.validate(kind);
  } catch (const InputError& e) {
    fail("settings." + planner, e.what());
  }
  return s;
}

std::string JobKey::str() const { return scenario + "/" + planner + "/" + std::to_string(seed); }

std::vector<JobKey> suite_jobs(const Suite& suite, const std::vector<std::string>& names) {
  std::vector<JobKey> keys;
  for (const auto& n : names)
    for (const auto& p : suite.planners)
      for (auto seed : suite.seeds) keys.push_back({n, p, seed});
  std::sort(keys.begin(), keys.end());
  return keys;
}

// ---- job records ---------------------------------------------------------------

json JobOutput::to_json() const {
  json j;
  j["key"] = {{"scenario", key.scenario}, {"planner", key.planner}, {"seed", key.seed}};
  auto rs = json::array();
  for (const auto& r : rows)
    rs.push_back({{"deadline", r.deadline},
                  {"time", r.time},
                  {"solved", r.solved},
                  {"cost", num_or_null(r.cost)},
                  {"iterations", r.iterations},
                  {"vertices_T", r.vertices_t},
                  {"vertices_Te", r.vertices_te},
                  {"ce_extensions", r.ce_extensions},
                  {"long_extensions", r.long_extensions}});
  j["rows"] = rs;
  auto tr = json::array();
  for (const auto& e : trace) tr.push_back({e.t, e.iterations, e.cost});
  j["trace"] = tr;
  j["final"] = {{"solved", solved},         {"cost", num_or_null(cost)},
                {"path_valid", path_valid}, {"path_length", path_length},
                {"iterations", iterations}, {"vertices_Te", vertices_te},
                {"time_s", time_s}};
  j["settings"] = settings;
  return j;
}

JobOutput JobOutput::from_json(const json& j) {
  JobOutput o;
  try {
    const json& k = j.at("key");
    o.key = {k.at("scenario").get<std::string>(), k.at("planner").get<std::string>(),
             k.at("seed").get<std::uint64_t>()};
    for (const auto& r : j.at("rows")) {
      DeadlineRow d;
      d.deadline = r.at("deadline").get<double>();
      d.time = r.at("time").get<double>();
      d.solved = r.at("solved").get<bool>();
      d.cost = num_from(r.at("cost"));
      d.iterations = r.at("iterations").get<std::uint64_t>();
      d.vertices_t = r.at("vertices_T").get<std::uint64_t>();
      d.vertices_te = r.at("vertices_Te").get<std::uint64_t>();
      d.ce_extensions = r.at("ce_extensions").get<std::uint64_t>();
      d.long_extensions = r.at("long_extensions").get<std::uint64_t>();
      o.rows.push_back(d);
    }
    for (const auto& e : j.at("trace"))
      o.trace.push_back(
          {e.at(0).get<double>(), e.at(1).get<std::uint64_t>(), e.at(2).get<double>()});
    const json& f = j.at("final");
    o.solved = f.at("solved").get<bool>();
    o.cost = num_from(f.at("cost"));
    o.path_valid = f.at("path_valid").get<bool>();
    o.path_length = f.at("path_length").get<double>();
    o.iterations = f.at("iterations").get<std::uint64_t>();
    o.vertices_te = f.at("vertices_Te").get<std::uint64_t>();
    o.time_s = f.at("time_s").get<double>();
    if (j.contains("settings"))
      o.settings = j.at("settings").get<std::map<std::string, std::string>>();
  } catch (const json::exception& e) {
    throw InputError(std::string("not a job record: ") + e.what());
  }
  return o;
}

// ---- the carrt planners ----------------------------------------------------------

namespace {
double path_length(const std::vector<std::vector<double>>& path) {
  double len = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    double sq = 0;
    for (std::size_t k = 0; k < path[i].size(); ++k)
      sq += (path[i][k] - path[i - 1][k]) * (path[i][k] - path[i - 1][k]);
    len += std::sqrt(sq);
  }
  return len;
}
}  // namespace

namespace {
/// Stops the bench on a reported path that is invalid or whose cost is not the
/// independent sum of check_path: the planner's costs are exact, so a
/// disagreement beyond rounding is a bug worth stopping for.
void verify_result(const PreparedScenario& s, const JobKey& key, const PlanResult& r) {
  if (!r.solved) return;
  const PathCheck check = check_path(s.scenario, r.path);
  if (!check.valid || std::abs(check.cost - r.cost) > 1e-6 * std::max(1.0, r.cost))
    throw std::runtime_error(
        "job " + key.str() + ": the reported path does not check (" +
        (check.valid ? "cost " + std::to_string(check.cost) + " vs " + std::to_string(r.cost)
                     : check.problem) +
        ")");
}
}  // namespace

JobOutput run_carrt_job(const PreparedScenario& s, const Suite& suite, const JobKey& key) {
  const PlannerKind kind = parse_carrt_label(key.planner).kind;
  PlannerSettings ps = planner_settings(suite, key.planner);
  ps.seed = key.seed;
  JobOutput o;
  o.key = key;
  PlanResult r;
  if (ps.polish > 0) {
    // One solve per deadline, each polished at the end of its own budget; a row
    // holds that solve's final state.
    const std::vector<double> deadlines = ps.checkpoints_s;
    ps.checkpoints_s.clear();
    for (const double d : deadlines) {
      ps.time_limit_s = d;
      r = plan(s.scenario, kind, ps);
      verify_result(s, key, r);
      o.rows.push_back({d, r.stats.time_s, r.solved, r.solved ? r.cost : kInf, r.stats.iterations,
                        r.stats.vertices_t, r.stats.vertices_te, r.stats.ce_extensions,
                        r.stats.long_extensions});
    }
  } else {
    r = plan(s.scenario, kind, ps);
    for (const auto& c : r.checkpoints)
      o.rows.push_back({c.at, c.t, c.solved, c.solved ? c.cost : kInf, c.iterations, c.vertices_t,
                        c.vertices_te, c.ce_extensions, c.long_extensions});
  }
  o.trace = r.trace;
  o.solved = r.solved;
  o.iterations = r.stats.iterations;
  o.vertices_te = r.stats.vertices_te;
  o.time_s = r.stats.time_s;
  if (r.solved) {
    // The planner's cost (the one its trace and checkpoints hold), verified
    // against the independent sum of check_path.
    verify_result(s, key, r);
    o.path_valid = true;
    o.cost = r.cost;
    o.path_length = path_length(r.path);
  }
  // The log names the settings that ran (N_iter and the rewire factor resolved
  // by the planner, not 0).
  for (const auto& f : setting_fields()) o.settings[f.name] = fmt(f.get(r.settings));
  o.settings["planner"] = key.planner;
  return o;
}

JobFn carrt_job_fn() { return &run_carrt_job; }

// ---- journal -------------------------------------------------------------------

JournalContents read_journal(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError("journal '" + file.string() + "': cannot be read");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  JournalContents c;
  std::set<JobKey> seen;
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // a torn last line: the job did not finish writing
    ++line_no;
    const std::string line = text.substr(pos, nl - pos);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception&) {
      throw InputError("journal '" + file.string() + "' line " + std::to_string(line_no) +
                       ": malformed JSON");
    }
    if (line_no == 1) {
      if (!j.is_object() || j.value("format", "") != "carrt-bench-journal")
        throw InputError("journal '" + file.string() +
                         "': line 1 is not a carrt bench journal header");
      c.header = j;
    } else {
      JobOutput o;
      try {
        o = JobOutput::from_json(j);
      } catch (const InputError& e) {
        throw InputError("journal '" + file.string() + "' line " + std::to_string(line_no) + ": " +
                         e.what());
      }
      if (seen.insert(o.key).second) c.jobs.push_back(std::move(o));
    }
    pos = nl + 1;
  }
  if (line_no == 0) throw InputError("journal '" + file.string() + "': empty (no header)");
  c.good_bytes = pos;
  return c;
}

struct Journal::Impl {
  int fd = -1;
  fs::path file;
  std::mutex mutex;
  void write_line(const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex);
    std::size_t done = 0;
    while (done < line.size()) {
      const ssize_t n = ::write(fd, line.data() + done, line.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error("journal '" + file.string() + "': write failed");
      }
      done += static_cast<std::size_t>(n);
    }
  }
};

Journal::Journal(const fs::path& file, const json& header, bool append, std::uintmax_t good_bytes)
    : impl_(std::make_unique<Impl>()) {
  impl_->file = file;
  if (append) {
    std::error_code ec;
    if (fs::file_size(file, ec) != good_bytes && !ec) fs::resize_file(file, good_bytes, ec);
    if (ec) throw InputError("journal '" + file.string() + "': cannot repair: " + ec.message());
    impl_->fd = ::open(file.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  } else {
    impl_->fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  }
  if (impl_->fd < 0) throw InputError("journal '" + file.string() + "': cannot be written");
  if (!append) impl_->write_line(header.dump() + "\n");
}

Journal::~Journal() {
  if (impl_ && impl_->fd >= 0) ::close(impl_->fd);
}

void Journal::append(const JobOutput& job) { impl_->write_line(job.to_json().dump() + "\n"); }

// ---- statistics ----------------------------------------------------------------

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double h = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double frac = h - static_cast<double>(lo);
  if (frac == 0 || v[lo] == v[hi]) return v[lo];
  if (!std::isfinite(v[hi])) return kInf;
  return v[lo] + frac * (v[hi] - v[lo]);
}

namespace {
double time_to(const std::vector<TraceEntry>& trace, double target) {
  for (const auto& e : trace)
    if (e.cost <= target) return e.t;
  return kInf;
}
double gap_of(double cost, double c_ref) {
  if (!std::isfinite(cost) || !std::isfinite(c_ref)) return kInf;
  return (cost - c_ref) / c_ref;
}
}  // namespace

std::vector<SummaryRow> summarize(const std::vector<JobOutput>& jobs,
                                  const std::map<std::string, double>& c_ref) {
  std::map<std::pair<std::string, std::string>, std::vector<const JobOutput*>> groups;
  for (const auto& j : jobs) groups[{j.key.scenario, j.key.planner}].push_back(&j);
  std::vector<SummaryRow> out;
  for (const auto& [sp, runs] : groups) {
    const auto it = c_ref.find(sp.first);
    const double ref = it == c_ref.end() ? kInf : it->second;
    std::vector<double> t_first, t5, t1;
    for (const auto* r : runs) {
      t_first.push_back(r->trace.empty() ? kInf : r->trace.front().t);
      t5.push_back(std::isfinite(ref) ? time_to(r->trace, 1.05 * ref) : kInf);
      t1.push_back(std::isfinite(ref) ? time_to(r->trace, 1.01 * ref) : kInf);
    }
    auto finite_count = [](const std::vector<double>& v) {
      return static_cast<std::size_t>(
          std::count_if(v.begin(), v.end(), [](double x) { return std::isfinite(x); }));
    };
    std::set<double> deadlines;
    for (const auto* r : runs)
      for (const auto& row : r->rows) deadlines.insert(row.deadline);
    for (double d : deadlines) {
      SummaryRow s;
      s.scenario = sp.first;
      s.planner = sp.second;
      s.deadline = d;
      s.c_ref = ref;
      std::vector<double> costs, gaps, solved_costs;
      for (const auto* r : runs)
        for (const auto& row : r->rows)
          if (row.deadline == d) {
            const double c = row.solved ? row.cost : kInf;
            costs.push_back(c);
            gaps.push_back(gap_of(c, ref));
            if (std::isfinite(c)) solved_costs.push_back(c);
          }
      s.runs = costs.size();
      s.solved = solved_costs.size();
      s.cost_median = quantile(costs, 0.5);
      s.cost_q1 = quantile(costs, 0.25);
      s.cost_q3 = quantile(costs, 0.75);
      if (std::isfinite(ref)) {
        s.gap_median = quantile(gaps, 0.5);
        s.gap_q1 = quantile(gaps, 0.25);
        s.gap_q3 = quantile(gaps, 0.75);
      }
      if (!solved_costs.empty()) {
        double sum = 0;
        for (double c : solved_costs) sum += c;
        s.cost_mean = sum / static_cast<double>(solved_costs.size());
        double ss = 0;
        for (double c : solved_costs) ss += (c - s.cost_mean) * (c - s.cost_mean);
        // Population standard deviation (the spread of these runs, as the paper's error bars).
        s.cost_std = std::sqrt(ss / static_cast<double>(solved_costs.size()));
      }
      s.t_first = quantile(t_first, 0.5);
      s.t_5pct = quantile(t5, 0.5);
      s.t_1pct = quantile(t1, 0.5);
      s.n_first = finite_count(t_first);
      s.n_5pct = finite_count(t5);
      s.n_1pct = finite_count(t1);
      out.push_back(s);
    }
  }
  return out;
}

// ---- outputs -------------------------------------------------------------------

namespace {

void write_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();  // a full disk shows only when the buffer is flushed
  if (!out) throw InputError("cannot write '" + file.string() + "'");
}

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string pct(double gap) {
  if (!std::isfinite(gap)) return "unsolved";
  return fmt(100 * gap, "%.2f") + " %";
}

std::string secs(double t, std::size_t n, std::size_t runs) {
  if (!std::isfinite(t)) return "— (" + std::to_string(n) + "/" + std::to_string(runs) + ")";
  return fmt(t, "%.3g") + " s (" + std::to_string(n) + "/" + std::to_string(runs) + ")";
}

}  // namespace

std::string ompl_log(const PreparedScenario& scenario, const json& header,
                     const std::vector<const JobOutput*>& jobs) {
  const json& suite = header.at("suite");
  std::ostringstream out;
  std::map<std::string, std::vector<const JobOutput*>> by_planner;
  std::vector<std::string> order;
  double total = 0;
  std::set<std::uint64_t> seeds;
  for (const auto* j : jobs) {
    if (!by_planner.count(j->key.planner)) order.push_back(j->key.planner);
    by_planner[j->key.planner].push_back(j);
    total += j->time_s;
    seeds.insert(j->key.seed);
  }
  const auto deadlines = suite.at("deadlines").get<std::vector<double>>();
  out << "carrt version " << version() << "\n";
  out << "Experiment " << scenario.name << "\n";
  out << (std::isfinite(scenario.c_ref) ? 2 : 1) << " experiment properties\n";
  if (std::isfinite(scenario.c_ref)) out << "c_ref REAL = " << fmt(scenario.c_ref) << "\n";
  out << "deadlines INTEGER = " << deadlines.size() << "\n";
  out << "Running on " << header.value("host", "UNKNOWN") << "\n";
  out << "Starting at " << header.value("started", "1970-01-01T00:00:00") << "\n";
  out << "<<<|\n"
      << "carrt bench suite '" << suite.value("name", "suite") << "', scenario file "
      << scenario.file.string() << "\n"
      << "deadlines (s):";
  for (double d : deadlines) out << " " << fmt(d);
  out << "\nthreads per job: " << suite.value("threads_per_job", 1) << "\n|>>>\n";
  out << "<<<|\n" << header.value("cpu", "unknown") << "\n|>>>\n";
  out << (seeds.empty() ? 0 : *seeds.begin()) << " is the random seed\n";
  out << fmt(deadlines.empty() ? 0.0 : deadlines.back()) << " seconds per run\n";
  out << "0 MB per run\n";
  out << seeds.size() << " runs per planner\n";
  out << fmt(total) << " seconds spent to collect the data\n";
  out << "1 enum type\n";
  // ompl::base::PlannerStatus::asString() of UNKNOWN ... ABORT, in enum order.
  out << "status|Unknown status|Invalid start|Invalid goal|Unrecognized goal "
         "type|Timeout|Approximate solution|"
         "Exact solution|Crash|Abort\n";
  out << order.size() << " planners\n";
  for (const auto& p : order) {
    const auto& runs = by_planner[p];
    out << p << "\n";
    std::map<std::string, std::string> common = runs.front()->settings;
    out << common.size() << " common properties\n";
    for (const auto& [k, v] : common) out << k << " = " << v << "\n";
    const std::vector<std::string> props = {
        "best cost REAL", "correct solution BOOLEAN", "graph states INTEGER", "iterations INTEGER",
        "seed INTEGER",   "solution length REAL",     "solved BOOLEAN",       "status ENUM",
        "time REAL"};
    out << props.size() << " properties for each run\n";
    for (const auto& name : props) out << name << "\n";
    out << runs.size() << " runs\n";
    for (const auto* r : runs) {
      out << (r->solved ? fmt(r->cost) : "inf") << "; " << (r->path_valid ? 1 : 0) << "; "
          << r->vertices_te << "; " << r->iterations << "; " << r->key.seed << "; "
          << (r->solved ? fmt(r->path_length) : "inf") << "; " << (r->solved ? 1 : 0) << "; "
          << (r->solved ? 6 : 4) << "; " << fmt(r->time_s) << "; \n";
    }
    // Progress: every improvement of the trace and every checkpoint, by time.
    out << "3 progress properties for each run\nbest cost REAL\niterations INTEGER\ntime REAL\n";
    out << runs.size() << " runs\n";
    for (const auto* r : runs) {
      std::map<double, std::pair<double, std::uint64_t>> points;
      for (const auto& e : r->trace) points[e.t] = {e.cost, e.iterations};
      for (const auto& row : r->rows)
        points[row.time] = {row.solved ? row.cost : kInf, row.iterations};
      for (const auto& [t, ci] : points)
        out << (std::isfinite(ci.first) ? fmt(ci.first) : "inf") << "," << ci.second << ","
            << fmt(t) << ",;";
      out << "\n";
    }
    out << ".\n";
  }
  return out.str();
}

void write_outputs(const fs::path& out_dir, const json& header, std::vector<JobOutput> jobs,
                   const std::map<std::string, double>& c_ref,
                   const std::vector<PreparedScenario>& scenarios) {
  std::sort(jobs.begin(), jobs.end(),
            [](const JobOutput& a, const JobOutput& b) { return a.key < b.key; });
  auto ref_of = [&](const std::string& n) {
    const auto it = c_ref.find(n);
    return it == c_ref.end() ? kInf : it->second;
  };
  // rows.csv / rows.json
  std::ostringstream csv;
  csv << "scenario,planner,seed,deadline,time,solved,cost,c_ref,gap,iterations,vertices_T,vertices_"
         "Te,"
         "ce_extensions,long_extensions\n";
  json rows = json::array();
  for (const auto& j : jobs)
    for (const auto& r : j.rows) {
      const double ref = ref_of(j.key.scenario);
      const double gap = gap_of(r.solved ? r.cost : kInf, ref);
      csv << csv_escape(j.key.scenario) << "," << csv_escape(j.key.planner) << "," << j.key.seed
          << "," << fmt(r.deadline) << "," << fmt(r.time) << "," << (r.solved ? 1 : 0) << ","
          << fmt(r.solved ? r.cost : kInf) << "," << fmt(ref) << "," << fmt(gap) << ","
          << r.iterations << "," << r.vertices_t << "," << r.vertices_te << "," << r.ce_extensions
          << "," << r.long_extensions << "\n";
      rows.push_back({{"scenario", j.key.scenario},
                      {"planner", j.key.planner},
                      {"seed", j.key.seed},
                      {"deadline", r.deadline},
                      {"time", r.time},
                      {"solved", r.solved},
                      {"cost", num_or_null(r.solved ? r.cost : kInf)},
                      {"c_ref", num_or_null(ref)},
                      {"gap", num_or_null(gap)},
                      {"iterations", r.iterations},
                      {"vertices_T", r.vertices_t},
                      {"vertices_Te", r.vertices_te},
                      {"ce_extensions", r.ce_extensions},
                      {"long_extensions", r.long_extensions}});
    }
  write_file(out_dir / "rows.csv", csv.str());
  json runs = json::array();
  for (const auto& j : jobs) runs.push_back(j.to_json());
  json refs = json::object();
  for (const auto& [k, v] : c_ref) refs[k] = num_or_null(v);
  write_file(out_dir / "rows.json", json{{"carrt_version", version()},
                                         {"suite", header.at("suite")},
                                         {"c_ref", refs},
                                         {"rows", rows},
                                         {"runs", runs}}
                                            .dump(1) +
                                        "\n");
  // traces.csv
  std::ostringstream tr;
  tr << "scenario,planner,seed,t,iterations,cost,gap\n";
  for (const auto& j : jobs)
    for (const auto& e : j.trace)
      tr << csv_escape(j.key.scenario) << "," << csv_escape(j.key.planner) << "," << j.key.seed
         << "," << fmt(e.t) << "," << e.iterations << "," << fmt(e.cost) << ","
         << fmt(gap_of(e.cost, ref_of(j.key.scenario))) << "\n";
  write_file(out_dir / "traces.csv", tr.str());
  // summary.csv / summary.md
  const auto summary = summarize(jobs, c_ref);
  std::ostringstream sc;
  sc << "scenario,planner,deadline,c_ref,runs,solved,success_rate,cost_median,cost_q1,cost_q3,gap_"
        "median,gap_q1,"
        "gap_q3,cost_mean,cost_std,t_first_median,n_first,t_5pct_median,n_5pct,t_1pct_median,n_"
        "1pct\n";
  for (const auto& s : summary)
    sc << csv_escape(s.scenario) << "," << csv_escape(s.planner) << "," << fmt(s.deadline) << ","
       << fmt(s.c_ref) << "," << s.runs << "," << s.solved << ","
       << fmt(static_cast<double>(s.solved) / static_cast<double>(s.runs)) << ","
       << fmt(s.cost_median) << "," << fmt(s.cost_q1) << "," << fmt(s.cost_q3) << ","
       << fmt(s.gap_median) << "," << fmt(s.gap_q1) << "," << fmt(s.gap_q3) << ","
       << fmt(s.cost_mean) << "," << fmt(s.cost_std) << "," << fmt(s.t_first) << "," << s.n_first
       << "," << fmt(s.t_5pct) << "," << s.n_5pct << "," << fmt(s.t_1pct) << "," << s.n_1pct
       << "\n";
  write_file(out_dir / "summary.csv", sc.str());
  std::ostringstream md;
  md << "# Benchmark summary: suite '" << header.at("suite").value("name", "suite") << "'\n\n"
     << "Medians over seeds with the interquartile range [Q1, Q3]; an unsolved run counts as +inf. "
        "Gap = (cost - c_ref) / c_ref. Times to the first solution and to within 5 % / 1 % of "
        "c_ref are "
        "medians over the runs, from the anytime trace (reached/runs in brackets).\n";
  std::string current;
  for (std::size_t i = 0; i < summary.size(); ++i) {
    const auto& s = summary[i];
    if (s.scenario != current) {
      current = s.scenario;
      // Without a reference there is no gap (not an unsolved one).
      const bool known = std::isfinite(s.c_ref);
      md << "\n## " << s.scenario << " (c_ref " << (known ? fmt(s.c_ref, "%.6g") : "unknown")
         << ")\n\n| planner | deadline | solved | cost median [Q1, Q3] | gap median [Q1, Q3] "
            "|\n|---|---|---|---|---|\n";
      for (std::size_t k = i; k < summary.size() && summary[k].scenario == current; ++k) {
        const auto& r = summary[k];
        auto c = [](double v) { return std::isfinite(v) ? fmt(v, "%.6g") : std::string("inf"); };
        md << "| " << r.planner << " | " << fmt(r.deadline, "%g") << " s | " << r.solved << "/"
           << r.runs << " | " << c(r.cost_median) << " [" << c(r.cost_q1) << ", " << c(r.cost_q3)
           << "] | ";
        if (known) {
          md << pct(r.gap_median) << " [" << pct(r.gap_q1) << ", " << pct(r.gap_q3) << "] |\n";
        } else {
          md << "n/a |\n";
        }
      }
      md << "\n| planner | success (last deadline) | first solution | within 5 % | within 1 % "
            "|\n|---|---|---|---|---|\n";
      std::string last_planner;
      for (std::size_t k = i; k < summary.size() && summary[k].scenario == current; ++k) {
        const auto& r = summary[k];
        const bool last = k + 1 == summary.size() || summary[k + 1].scenario != current ||
                          summary[k + 1].planner != r.planner;
        if (!last) continue;
        md << "| " << r.planner << " | "
           << fmt(100.0 * static_cast<double>(r.solved) / static_cast<double>(r.runs), "%.0f")
           << " % | " << secs(r.t_first, r.n_first, r.runs) << " | "
           << (known ? secs(r.t_5pct, r.n_5pct, r.runs) : std::string("n/a")) << " | "
           << (known ? secs(r.t_1pct, r.n_1pct, r.runs) : std::string("n/a")) << " |\n";
      }
    }
  }
  write_file(out_dir / "summary.md", md.str());
  // One OMPL benchmark log per scenario.
  fs::create_directories(out_dir / "ompl");
  for (const auto& sc_ : scenarios) {
    std::vector<const JobOutput*> mine;
    for (const auto& j : jobs)
      if (j.key.scenario == sc_.name) mine.push_back(&j);
    if (!mine.empty())
      write_file(out_dir / "ompl" / (sc_.name + ".log"), ompl_log(sc_, header, mine));
  }
}

// ---- running -------------------------------------------------------------------

namespace {

class Progress {
 public:
  Progress(std::size_t total, bool enabled)
      : total_(total), enabled_(enabled && total > 0), tty_(isatty(2) == 1) {}
  void tick(const JobKey& key) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (!enabled_) return;
    const double el =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = el / static_cast<double>(done_) * static_cast<double>(total_ - done_);
    const int width = 30;
    const int filled = static_cast<int>(width * done_ / total_);
    if (tty_) {
      std::fprintf(stderr, "\r[%s%s] %zu/%zu jobs, %.0f s elapsed, ~%.0f s left  %-40.40s",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   done_, total_, el, eta, key.str().c_str());
      if (done_ == total_) std::fprintf(stderr, "\n");
    } else if (done_ == total_ || done_ * 10 / total_ != (done_ - 1) * 10 / total_) {
      std::fprintf(stderr, "carrt bench: %zu/%zu jobs, %.0f s elapsed, ~%.0f s left\n", done_,
                   total_, el, eta);
    }
    std::fflush(stderr);
  }

 private:
  std::mutex mutex_;
  std::size_t total_, done_ = 0;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

std::map<std::string, double> resolve_c_ref(const Suite& suite,
                                            std::vector<PreparedScenario>& scenarios,
                                            const fs::path& out_dir, unsigned threads) {
  const fs::path cache_file = out_dir / "c_ref.json";
  json cache = json::object();
  {
    std::ifstream in(cache_file);
    if (in) {
      try {
        in >> cache;
      } catch (const json::exception&) {
        cache = json::object();  // a broken cache is recomputed, not trusted
      }
      if (!cache.is_object()) cache = json::object();
    }
  }
  std::map<std::string, double> refs;
  bool changed = false;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    auto& s = scenarios[i];
    if (suite.scenarios[i].c_ref) {
      s.c_ref = *suite.scenarios[i].c_ref;
    } else if (cache.contains(s.name) && cache[s.name].is_object() &&
               cache[s.name].value("file", "") == s.file.string() &&
               cache[s.name].value("source", "") == "reference") {
      s.c_ref = num_from(cache[s.name]["c_ref"]);
    } else if (!std::holds_alternative<PlaneScenario>(s.scenario)) {
      std::fprintf(
          stderr,
          "carrt bench: c_ref of %s: unknown (the reference solver is 2-D; give one in the "
          "suite as {\"file\": ..., \"c_ref\": ...}), so its gaps are left empty\n",
          s.name.c_str());
      s.c_ref = kInf;
    } else {
      std::fprintf(stderr,
                   "carrt bench: c_ref of %s: running the reference solver once (cached in %s)\n",
                   s.name.c_str(), cache_file.c_str());
      ReferenceSettings rs;
      rs.threads = threads;
      const ReferenceResult r = reference_solve(std::get<PlaneScenario>(s.scenario), rs);
      s.c_ref = r.cost;
      cache[s.name] = {{"c_ref", num_or_null(r.cost)},
                       {"file", s.file.string()},
                       {"source", "reference"},
                       {"time_s", r.time_s}};
      changed = true;
    }
    if (suite.scenarios[i].c_ref)
      cache[s.name] = {{"c_ref", s.c_ref}, {"file", s.file.string()}, {"source", "suite"}};
    refs[s.name] = s.c_ref;
  }
  (void)changed;
  write_file(cache_file, cache.dump(1) + "\n");
  return refs;
}

std::map<std::string, JobFn> job_functions(const Suite& suite,
                                           const std::vector<Backend>& backends) {
  // A name no backend claims must parse as a carrt planner.
  std::map<std::string, JobFn> fn_of;
  for (std::size_t i = 0; i < suite.planners.size(); ++i) {
    const std::string& p = suite.planners[i];
    for (const auto& b : backends)
      if (std::find(b.planners.begin(), b.planners.end(), p) != b.planners.end()) fn_of[p] = b.run;
    if (fn_of.count(p)) continue;
    try {
      parse_carrt_label(p);
    } catch (const InputError& e) {
      std::string hint;
      if (p.rfind("ompl-", 0) == 0)
        hint = "; OMPL planners run with carrt_ompl bench (built when OMPL is installed)";
      fail("planners[" + std::to_string(i) + "]", e.what() + hint);
    }
    fn_of[p] = carrt_job_fn();
  }
  return fn_of;
}

std::vector<PreparedScenario> prepare_scenarios(const Suite& suite) {
  // Loaded once; names unique (they key the jobs and name the output files).
  std::vector<PreparedScenario> scenarios;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < suite.scenarios.size(); ++i) {
    PreparedScenario p;
    p.file = suite.scenarios[i].file;
    p.scenario = load_any_scenario(p.file);
    p.name = scenario_name(p.scenario);
    if (std::find(names.begin(), names.end(), p.name) != names.end())
      fail("scenarios[" + std::to_string(i) + "]", "a second scenario named '" + p.name + "'");
    if (p.name.find_first_of("/\\") != std::string::npos || p.name.empty())
      fail("scenarios[" + std::to_string(i) + "]",
           "scenario name '" + p.name + "' cannot name an output file");
    names.push_back(p.name);
    scenarios.push_back(std::move(p));
  }
  return scenarios;
}

PreparedSuite prepare_suite(const Suite& suite, const std::vector<Backend>& backends) {
  PreparedSuite p{job_functions(suite, backends), prepare_scenarios(suite), {}};
  for (const auto& sc : p.scenarios) p.names.push_back(sc.name);
  return p;
}

JobOutput PreparedSuite::run(const Suite& suite, const JobKey& key) const {
  const auto it = std::find(names.begin(), names.end(), key.scenario);
  if (it == names.end()) throw InputError("job " + key.str() + ": no such scenario in the suite");
  const auto fn = fn_of.find(key.planner);
  if (fn == fn_of.end()) throw InputError("job " + key.str() + ": no such planner in the suite");
  JobOutput out = fn->second(scenarios[static_cast<std::size_t>(it - names.begin())], suite, key);
  out.key = key;
  return out;
}

RunReport run_suite(const Suite& suite, const RunOptions& options,
                    const std::vector<Backend>& backends) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.out_dir.empty()) throw InputError("--out: an output directory is required");
  PreparedSuite prepared = prepare_suite(suite, backends);
  auto& scenarios = prepared.scenarios;
  const auto& names = prepared.names;
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec)
    throw InputError("--out: cannot create '" + options.out_dir.string() + "': " + ec.message());
  const fs::path journal_file = options.out_dir / "journal.jsonl";
  json header;
  std::set<JobKey> done;
  std::uintmax_t good_bytes = 0;
  const bool exists = fs::exists(journal_file);
  if (exists && !options.resume)
    throw InputError("journal '" + journal_file.string() +
                     "' exists: continue it with --resume, or choose a new --out directory");
  if (exists) {
    const JournalContents c = read_journal(journal_file);
    if (c.header.value("suite", json()) != suite.to_json())
      throw InputError("journal '" + journal_file.string() +
                       "' belongs to a different suite (scenarios, planners, seeds, deadlines or "
                       "settings differ); "
                       "use a new --out directory");
    header = c.header;
    for (const auto& j : c.jobs) done.insert(j.key);
    good_bytes = c.good_bytes;
  } else {
    header = {{"format", "carrt-bench-journal"},
              {"version", 1},
              {"carrt_version", carrt::version()},
              {"suite", suite.to_json()},
              {"host", host_name()},
              {"started", iso_now()},
              {"cpu", cpu_info()}};
  }
  const unsigned workers = options.jobs > 0
                               ? options.jobs
                               : static_cast<unsigned>(tbb::this_task_arena::max_concurrency());
  const auto c_ref = resolve_c_ref(suite, scenarios, options.out_dir, workers);
  const std::vector<JobKey> all = suite_jobs(suite, names);
  std::vector<JobKey> todo;
  for (const auto& k : all)
    if (!done.count(k)) todo.push_back(k);
  RunReport report;
  report.total = all.size();
  report.skipped = all.size() - todo.size();
  if (report.skipped > 0)
    std::fprintf(stderr, "carrt bench: resuming: %zu of %zu jobs are in the journal\n",
                 report.skipped, report.total);
  {
    Journal journal(journal_file, header, exists, good_bytes);
    const std::size_t n_run =
        options.stop_after > 0 ? std::min(options.stop_after, todo.size()) : todo.size();
    Progress progress(n_run, options.progress);
    if (options.loop)  // another distribution of the jobs (MPI, bench_mpi.hpp), journalled here
      report.ran = options.loop(
          todo, n_run, [&](const JobKey& key) { return prepared.run(suite, key); },
          [&](const JobOutput& out) {
            journal.append(out);
            progress.tick(out.key);
          });
    std::atomic<std::size_t> claimed{0};
    tbb::task_arena arena(static_cast<int>(workers));
    if (!options.loop)
      arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, todo.size(), 1),
            [&](const tbb::blocked_range<std::size_t>& r) {
              for (std::size_t i = r.begin(); i != r.end(); ++i) {
                if (claimed.fetch_add(1) >= n_run) return;
                const JobKey& key = todo[i];
                const JobOutput out = prepared.run(suite, key);
                journal.append(out);
                progress.tick(key);
              }
            },
            tbb::simple_partitioner());
      });
    if (!options.loop) report.ran = std::min<std::size_t>(claimed.load(), n_run);
  }
  const JournalContents c = read_journal(journal_file);
  std::vector<JobOutput> jobs;
  const std::set<JobKey> wanted(all.begin(), all.end());
  for (const auto& j : c.jobs)
    if (wanted.count(j.key)) jobs.push_back(j);
  report.complete = jobs.size() == all.size();
  if (report.complete) write_outputs(options.out_dir, c.header, jobs, c_ref, scenarios);
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

// ---- presets and the command line ---------------------------------------------

namespace {
const char* const kSharedNames[] = {"p1-s1",     "p1-s2",  "p1-s3",  "p1-s4",   "p1o-s1",
                                    "p1o-s2",    "p1o-s3", "p1o-s4", "p2-hill", "p2-mixed",
                                    "p2-valley", "p2c-s1", "p2c-s2", "p2c-s3",  "p2c-s4"};
}

Suite quick_suite(const fs::path& dir) {
  Suite s;
  s.name = "quick";
  for (const char* n : {"p1o-s2", "p2-valley"})
    s.scenarios.push_back({dir / "shared" / (std::string(n) + ".json"), {}});
  s.scenarios.push_back({dir / "toy-valley.json", {}});
  s.planners = {"rrt", "rrtstar", "carrt-w", "carrt-m", "scerrt", "tcerrt"};
  s.seeds = {1, 2, 3};
  s.deadlines = {0.01, 0.05, 0.1, 0.5};
  return s;
}

Suite full_suite(const fs::path& dir) {
  Suite s;
  s.name = "full";
  for (const char* n : kSharedNames)
    s.scenarios.push_back({dir / "shared" / (std::string(n) + ".json"), {}});
  s.planners = {"rrt", "rrtstar", "carrt-w", "carrt-m", "scerrt", "tcerrt"};
  for (std::uint64_t k = 1; k <= 20; ++k) s.seeds.push_back(k);
  s.deadlines = {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10};
  return s;
}

void add_cli_options(CLI::App& sub, CliOptions& o) {
  sub.add_option("suite", o.suite_file,
                 "Suite JSON file (docs/benchmarks.md); or use --quick / --full");
  sub.add_flag("--quick", o.quick,
               "Preset: 3 scenarios x 6 planners x 3 seeds, deadlines up to 0.5 s (CI; < 2 min)");
  sub.add_flag("--full", o.full,
               "Preset: the 15 shared scenarios x 6 planners x 20 seeds, deadlines 0.01 ... 10 s");
  sub.add_option("--out", o.run.out_dir, "Output directory (journal, rows, summary, OMPL logs)")
      ->required();
  sub.add_option("--jobs", o.run.jobs, "Parallel jobs (0: all cores)")->capture_default_str();
  sub.add_flag("--resume", o.run.resume,
               "Continue the journal in --out: run only the jobs it lacks");
  sub.add_option("--scenarios", o.scenarios, "Scenario files (replace the suite's)");
  sub.add_option("--planners", o.planners, "Planner names (replace the suite's)")->delimiter(',');
  sub.add_option("--seeds", o.seeds, "Seeds 1..N (replace the suite's)")
      ->check(CLI::Range(1, 100000));
  sub.add_option("--deadlines", o.deadlines,
                 "Deadlines in seconds, increasing (replace the suite's)")
      ->delimiter(',');
  sub.add_option("--threads-per-job", o.threads_per_job,
                 "Worker threads per solve (default: the suite's, 1)");
  sub.add_option("--iterations", o.iterations, "Iteration limit per job (0: none; for tests)")
      ->check(carrt::cli::non_negative_integer());
  sub.add_option("--scenario-dir", o.scenario_dir,
                 "Where the presets find shared/ and toy-valley.json");
  sub.add_option("--stop-after", o.run.stop_after,
                 "Stop after N new jobs (exit code 3), as a kill would")
      ->check(carrt::cli::non_negative_integer());
  sub.add_flag("--no-progress", o.no_progress, "No progress bar on stderr");
}

Suite suite_from_cli(const CliOptions& o, const std::vector<Backend>& backends) {
  const int sources = (o.quick ? 1 : 0) + (o.full ? 1 : 0) + (o.suite_file.empty() ? 0 : 1);
  if (sources > 1) throw InputError("bench: give one of SUITE.json, --quick or --full");
  fs::path dir = o.scenario_dir.empty() ? fs::path(CARRT_SCENARIO_DIR) : fs::path(o.scenario_dir);
  if (o.scenario_dir.empty() && !fs::exists(dir / "shared") && fs::exists("scenarios/shared"))
    dir = "scenarios";
  json j;
  fs::path base = fs::current_path();
  if (o.quick || o.full) {
    Suite preset = o.quick ? quick_suite(dir) : full_suite(dir);
    // Presets name all six planners of the paper; drop the ones this build lacks.
    std::vector<std::string> kept;
    for (const auto& p : preset.planners) {
      bool known = false;
      for (const auto& b : backends)
        known = known || std::find(b.planners.begin(), b.planners.end(), p) != b.planners.end();
      try {
        parse_carrt_label(p);
        known = true;
      } catch (const InputError&) {
      }
      if (known)
        kept.push_back(p);
      else
        std::fprintf(stderr,
                     "carrt bench: planner '%s' is not in this build; the preset runs without it\n",
                     p.c_str());
    }
    preset.planners = kept;
    j = preset.to_json();
  } else if (!o.suite_file.empty()) {
    std::ifstream in(o.suite_file);
    if (!in) throw InputError("suite file '" + o.suite_file + "': cannot be read");
    try {
      in >> j;
    } catch (const json::exception& e) {
      throw InputError("suite file '" + o.suite_file + "': malformed JSON: " + e.what());
    }
    base = fs::path(o.suite_file).parent_path();
  } else {
    j = {{"planners", {"rrt", "rrtstar", "carrt-w", "carrt-m"}},
         {"seeds", 5},
         {"deadlines", {0.01, 0.1, 1.0}}};
  }
  if (!j.is_object())
    throw InputError("suite file '" + o.suite_file +
                     "': suite field '(top level)': must be a JSON object");
  // Flags replace suite fields; relative --scenarios are relative to the working directory.
  if (!o.scenarios.empty()) {
    json sc = json::array();
    for (const auto& f : o.scenarios) sc.push_back(fs::absolute(f).lexically_normal().string());
    j["scenarios"] = sc;
  }
  if (!o.planners.empty()) j["planners"] = o.planners;
  if (o.seeds > 0) j["seeds"] = o.seeds;
  if (!o.deadlines.empty()) j["deadlines"] = o.deadlines;
  if (o.threads_per_job > 0) j["threads_per_job"] = o.threads_per_job;
  if (o.iterations > 0) j["max_iterations"] = o.iterations;
  if (!j.contains("scenarios") && o.suite_file.empty())
    throw InputError("bench: no scenarios (give SUITE.json, --quick, --full or --scenarios)");
  try {
    return parse_suite(j, base);
  } catch (const InputError& e) {
    if (o.suite_file.empty()) throw;
    throw InputError("suite file '" + o.suite_file + "': " + e.what());
  }
}

int run_cli(const CliOptions& o, const std::vector<Backend>& backends) {
  const Suite suite = suite_from_cli(o, backends);
  RunOptions ro = o.run;
  ro.progress = !o.no_progress;
  return report_end(run_suite(suite, ro, backends), ro.out_dir, "");
}

int report_end(const RunReport& r, const std::filesystem::path& out_dir, const std::string& where) {
  if (!r.complete) {
    std::fprintf(stderr,
                 "carrt bench: stopped after %zu new jobs; %zu of %zu are in the journal (rerun "
                 "with --resume)\n",
                 r.ran, r.skipped + r.ran, r.total);
    return 3;
  }
  std::printf(
      "carrt bench: %zu jobs (%zu run now, %zu from the journal)%s in %.1f s; results in %s\n",
      r.total, r.ran, r.skipped, where.c_str(), r.wall_s, out_dir.c_str());
  return 0;
}

}  // namespace carrt::bench
