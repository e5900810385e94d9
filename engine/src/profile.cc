#include "carrt/engine/profile.hpp"

namespace carrt {

nlohmann::json profile_to_json(const Profile& p) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < p.phases.size(); ++i)
    j[kPhaseNames[i]] = {
        {"time_s", p.phases[i].time_s}, {"calls", p.phases[i].calls}, {"items", p.phases[i].items}};
  return j;
}

nlohmann::json trace_to_json(const PhaseTrace& t) {
  auto events = nlohmann::json::array();
  for (std::size_t tid = 0; tid < t.tracks.size(); ++tid) {
    if (t.tracks[tid].empty()) continue;
    events.push_back({{"name", "thread_name"},
                      {"ph", "M"},
                      {"pid", 1},
                      {"tid", tid},
                      {"ts", 0},
                      {"args", {{"name", tid == 0 ? "solver" : "worker " + std::to_string(tid)}}}});
    for (const auto& e : t.tracks[tid])
      events.push_back({{"name", kPhaseNames[static_cast<std::size_t>(e.phase)]},
                        {"cat", "carrt"},
                        {"ph", std::string(1, e.kind)},
                        {"ts", e.ts_us},
                        {"pid", 1},
                        {"tid", tid}});
  }
  return {{"traceEvents", events}, {"displayTimeUnit", "ms"}};
}

}  // namespace carrt
