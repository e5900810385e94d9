#pragma once
// Field readers shared by the scenario loaders (scenario.cc for the plane,
// arm_scenario.cc for the Nao arms), so that both give the same messages,
// "scenario field 'cost.map.file': missing", and apply the same limits
// (kMaxMagnitude) to every number. Internal to the engine library.
#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "carrt/engine/errors.hpp"
#include "carrt/engine/scenario.hpp"

namespace carrt::json_fields {

using nlohmann::json;

inline std::string join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

[[noreturn]] inline void fail_field(const std::string& path, const std::string& what) {
  throw InputError("scenario field '" + path + "': " + what);
}

inline const json& require(const json& obj, const std::string& prefix, const char* key) {
  if (!obj.is_object()) fail_field(prefix.empty() ? "(top level)" : prefix, "must be an object");
  auto it = obj.find(key);
  if (it == obj.end()) fail_field(join(prefix, key), "missing");
  return *it;
}

// Unknown keys are errors: a misspelt optional field would otherwise silently
// fall back to its default. A non-object is one too: its optional fields would all
// read as absent.
inline void check_keys(const json& obj, const std::string& prefix,
                       std::initializer_list<const char*> allowed) {
  if (!obj.is_object()) fail_field(prefix.empty() ? "(top level)" : prefix, "must be an object");
  for (const auto& item : obj.items()) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || item.key() == a;
    if (!ok) fail_field(join(prefix, item.key()), "unknown field");
  }
}

inline double number(const json& v, const std::string& path) {
  if (!v.is_number()) fail_field(path, "must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail_field(path, "must be finite");
  if (!(std::fabs(d) <= kMaxMagnitude)) fail_field(path, "magnitude above the limit of 1e15");
  return d;
}

inline double number_field(const json& obj, const std::string& prefix, const char* key) {
  return number(require(obj, prefix, key), join(prefix, key));
}

inline double number_or(const json& obj, const std::string& prefix, const char* key, double dflt) {
  if (!obj.contains(key)) return dflt;
  return number(obj.at(key), join(prefix, key));
}

inline double positive_or(const json& obj, const std::string& prefix, const char* key,
                          double dflt) {
  const double v = number_or(obj, prefix, key, dflt);
  if (!(v > 0)) fail_field(join(prefix, key), "must be > 0");
  return v;
}

inline std::string string_at(const json& v, const std::string& path) {
  if (!v.is_string()) fail_field(path, "must be a string");
  return v.get<std::string>();
}

inline std::string string_field(const json& obj, const std::string& prefix, const char* key) {
  return string_at(require(obj, prefix, key), join(prefix, key));
}

}  // namespace carrt::json_fields
