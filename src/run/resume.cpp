#include "fluidbed/run/resume.hpp"

#include <omp.h>

#include <ostream>
#include <sstream>

#include "fluidbed/run/config_reader.hpp"
#include "fluidbed/run/run_error.hpp"

namespace fluidbed {

namespace {

// The config with the keys a resumed run may change removed.
nlohmann::json resume_relevant(nlohmann::json j) {
  if (!j.is_object()) return j;
  j.erase("output");
  auto time = j.find("time");
  if (time != j.end() && time->is_object()) {
    time->erase("end");
    if (time->empty()) j.erase(time);
  }
  return j;
}

// Path of the first key where a and b differ ("" if they are equal).
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b, const std::string& path) {
  if (a == b) return "";
  if (a.is_object() && b.is_object()) {
    // An absent object reads as an empty one, so the message names the leaf that differs.
    static const nlohmann::json empty = nlohmann::json::object();
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string key = path.empty() ? it.key() : path + "." + it.key();
      const nlohmann::json& other = b.contains(it.key()) ? b.at(it.key()) : (it->is_object() ? empty : nlohmann::json());
      if (!b.contains(it.key()) && !it->is_object()) return key;
      const std::string d = first_difference(*it, other, key);
      if (!d.empty()) return d;
    }
    for (auto it = b.begin(); it != b.end(); ++it) {
      if (a.contains(it.key())) continue;
      const std::string key = path.empty() ? it.key() : path + "." + it.key();
      if (!it->is_object()) return key;
      const std::string d = first_difference(empty, *it, key);
      if (!d.empty()) return d;
    }
    return "";
  }
  return path.empty() ? "(top level)" : path;
}

const nlohmann::json* find_path(const nlohmann::json& j, const std::string& path) {
  const nlohmann::json* at = &j;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!at->is_object() || !at->contains(key)) return nullptr;
    at = &at->at(key);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return at;
}

}  // namespace

void check_resume_config(const nlohmann::json& config, const std::string& checkpoint_config_json,
                         const std::string& checkpoint_file) {
  nlohmann::json saved;
  try {
    saved = nlohmann::json::parse(checkpoint_config_json);
  } catch (const nlohmann::json::exception&) {
    throw ConfigError("config: " + checkpoint_file + ": the stored config is not valid JSON (corrupt checkpoint?)");
  }
  const nlohmann::json now = resume_relevant(config), then = resume_relevant(saved);
  const std::string key = first_difference(now, then, "");
  if (key.empty()) return;
  const nlohmann::json* a = find_path(now, key);
  const nlohmann::json* b = find_path(then, key);
  throw ConfigError("config: " + key + ": " + (a ? a->dump() : std::string("(absent)")) + " here, but " +
                    (b ? b->dump() : std::string("(absent)")) + " in the checkpoint " + checkpoint_file +
                    "; a resumed run must use the same config, except time.end and output");
}

Checkpoint open_checkpoint(const Config& config, const std::filesystem::path& file, std::int64_t last_step,
                           std::ostream* log) {
  Checkpoint c;
  try {
    c = read_checkpoint(file);
  } catch (const std::runtime_error& e) {
    throw RunError(std::string("cannot resume: ") + e.what());
  }
  check_resume_config(config.source, c.config_json, file.string());
  if (c.step > last_step) {
    std::ostringstream os;
    os << "cannot resume: " << file.string() << " is at t = " << c.time_s << " s, past time.end = " << config.end_time_s
       << " s (give a later --end)";
    throw RunError(os.str());
  }
  if (log) {
    *log << "resuming from " << file.string() << " at t = " << c.time_s << " s (step " << c.step << ")\n";
    if (c.threads != omp_get_max_threads()) {
      *log << "note: the checkpoint was written with " << c.threads << " thread(s), this run uses "
           << omp_get_max_threads() << ": the continuation is not bit-identical to the uninterrupted run\n";
    }
  }
  return c;
}

}  // namespace fluidbed
