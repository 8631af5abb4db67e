#include "tools/suite/record.h"

#include <type_traits>
#include <utility>

#include "slam/util/error.h"

namespace abslam::suite {
using nlohmann::json;

namespace {

// The typed fields of a record, by key; one list serves reading and writing.
template <typename R, typename F>
void VisitFields(R& r, F&& f) {
  f("job_id", r.job_id);
  f("scenario", r.scenario);
  f("mode", r.mode);
  f("system", r.system);
  f("job_index", r.job_index);
  f("repeat", r.repeat);
  f("seed", r.seed);
  f("amplitude", r.amplitude);
  f("duration_s", r.duration_s);
  f("status", r.status);
  f("outcome", r.outcome);
  f("error", r.error);
  f("note", r.note);
  f("log", r.log);
  f("plot", r.plot);
  f("completion", r.completion);
  f("ate_pct", r.ate_pct);
  f("scale", r.scale);
  f("frames", r.frames);
  f("track_ms_median", r.track_ms_median);
  f("track_ms_p95", r.track_ms_p95);
  f("fps", r.fps);
  f("wall_s", r.wall_s);
  f("ate", r.ate);
  f("rpe_trans", r.rpe_trans);
  f("rpe_rot_deg", r.rpe_rot_deg);
  f("regressed", r.regressed);
  f("regression_reasons", r.regression_reasons);
}

// The keys of an error-statistics object, in the order they are read and written.
using StatsMember = std::optional<double> ErrorStatsField::*;
constexpr std::pair<const char*, StatsMember> kStatsKeys[] = {
    {"rmse", &ErrorStatsField::rmse},     {"mean", &ErrorStatsField::mean},
    {"median", &ErrorStatsField::median}, {"std", &ErrorStatsField::std},
    {"min", &ErrorStatsField::min},       {"max", &ErrorStatsField::max}};

// `where` is "FILE: results[3]" (a key inside it follows a dot) or "FILE:" (a top-level key).
[[noreturn]] void Fail(const std::string& where, const std::string& key, const char* expected) {
  const std::string sep = !where.empty() && where.back() == ':' ? " " : ".";
  throw InputError(where + sep + key + ": expected " + expected + " (docs/systems.md)");
}

std::vector<std::string> Strings(const json& v, const std::string& where, const std::string& key) {
  if (!v.is_array()) Fail(where, key, "an array of strings");
  std::vector<std::string> out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_string()) Fail(where, key + "[" + std::to_string(i) + "]", "a string");
    out.push_back(v[i].get<std::string>());
  }
  return out;
}

// Reads one field of type T from `v` (present in the object).
template <typename T>
void Read(const json& v, const std::string& where, const std::string& key, std::optional<T>* out) {
  if constexpr (std::is_same_v<T, std::string>) {
    if (!v.is_string()) Fail(where, key, "a string");
    *out = v.get<std::string>();
  } else if constexpr (std::is_same_v<T, int64_t>) {
    if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() > 1000000000) {
      Fail(where, key, "an integer from 0 to 1e9");
    }
    *out = v.get<int64_t>();
  } else if constexpr (std::is_same_v<T, double>) {
    if (v.is_null()) return;
    if (!v.is_number()) Fail(where, key, "a number");
    *out = v.get<double>();
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) Fail(where, key, "true or false");
    *out = v.get<bool>();
  } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
    *out = Strings(v, where, key);
  } else {
    static_assert(std::is_same_v<T, ErrorStatsField>);
    if (!v.is_object()) Fail(where, key, "an object of error statistics");
    ErrorStatsField s;
    for (const auto& [k, member] : kStatsKeys) {
      if (v.contains(k)) Read(v[k], where + "." + key, k, &(s.*member));
    }
    *out = s;
  }
}

template <typename T>
json Write(const T& value) {
  if constexpr (std::is_same_v<T, ErrorStatsField>) {
    json o = json::object();
    for (const auto& [k, member] : kStatsKeys) {
      const std::optional<double>& m = value.*member;
      o[k] = m ? json(*m) : json(nullptr);
    }
    return o;
  } else {
    return json(value);
  }
}

}  // namespace

SuiteRecord SuiteRecord::FromJson(const json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(where + ": expected an object (docs/systems.md)");
  SuiteRecord r;
  r.rest = j;
  VisitFields(r, [&](const char* key, auto& member) {
    if (!j.contains(key)) return;
    Read(j[key], where, key, &member);
    if (member) r.rest.erase(key);  // a null number stays in `rest`, and so stays null
  });
  return r;
}

json SuiteRecord::ToJson() const {
  json j = rest;
  VisitFields(*this, [&](const char* key, const auto& member) {
    if (member) j[key] = Write(*member);
  });
  return j;
}

ResultsFile ResultsFile::FromJson(const json& root, const std::string& file) {
  if (!root.is_object()) throw InputError(file + ": expected an object (docs/systems.md)");
  ResultsFile f;
  auto str = [&](const char* key) {
    if (!root[key].is_string()) Fail(file + ":", key, "a string");
    return root[key].get<std::string>();
  };
  if (root.contains("kind")) f.kind = str("kind");
  if (root.contains("wall_s")) {
    if (!root["wall_s"].is_number()) Fail(file + ":", "wall_s", "a number");
    f.wall_s = root["wall_s"].get<double>();
  }
  if (root.contains("modes")) f.modes = Strings(root["modes"], file + ":", "modes");
  if (root.contains("bad_inputs")) {
    f.bad_inputs = Strings(root["bad_inputs"], file + ":", "bad_inputs");
  }
  if (root.contains("systems")) {
    const json& s = root["systems"];
    if (!s.is_array()) Fail(file + ":", "systems", "an array of {name, label}");
    for (size_t i = 0; i < s.size(); ++i) {
      const std::string key = "systems[" + std::to_string(i) + "]";
      if (!s[i].is_object() || !s[i].value("name", json()).is_string() ||
          !s[i].value("label", json()).is_string()) {
        Fail(file + ":", key, "an object with the strings name and label");
      }
      f.systems.emplace_back(s[i]["name"].get<std::string>(), s[i]["label"].get<std::string>());
    }
  }
  if (!root.contains("results") || !root["results"].is_array()) {
    Fail(file + ":", "results", "an array");
  }
  const json& results = root["results"];
  for (size_t i = 0; i < results.size(); ++i) {
    f.results.push_back(
        SuiteRecord::FromJson(results[i], file + ": results[" + std::to_string(i) + "]"));
  }
  return f;
}

}  // namespace abslam::suite
