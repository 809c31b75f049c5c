// The enclosure cache (enclosure_cache.h): a JSON file per key, numbers
// written so that they read back to the same double.
#include "analysis/bounds/enclosure_cache.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include <nlohmann/json.hpp>
#include <unistd.h>

namespace apverify::analysis::bounds {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kFormat = "apverify enclosure 3";  // bumped whenever the algorithm changes

struct Fnv {
  uint64_t h{1469598103934665603ull};
  void Bytes(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  void Double(double d) { Bytes(&d, sizeof d); }
  void Int(long v) { Bytes(&v, sizeof v); }
  void Vec(const Eigen::Vector3d& v) {
    for (int k = 0; k < 3; ++k) Double(v[k]);
  }
  void String(const std::string& s) {
    Int(static_cast<long>(s.size()));
    Bytes(s.data(), s.size());
  }
};

std::mutex& MemoryMutex() {
  static std::mutex m;
  return m;
}
std::map<uint64_t, ModelEnclosure>& Memory() {
  static std::map<uint64_t, ModelEnclosure> m;
  return m;
}

// Doubles as their exact decimal (17 significant digits), infinities and
// NaN by name.
json Number(double d) {
  if (std::isnan(d)) return "nan";
  if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", d);
  return buf;
}
double ParseNumber(const json& j) {
  const std::string s = j.get<std::string>();
  if (s == "nan") return NAN;
  if (s == "inf") return INFINITY;
  if (s == "-inf") return -INFINITY;
  return std::strtod(s.c_str(), nullptr);
}

json ToJson(const ModelEnclosure& e, uint64_t key) {
  json q = json::array();
  for (const auto& x : e.quantities)
    q.push_back({{"name", x.name}, {"sampled", Number(x.sampled)}, {"bound", Number(x.bound)}});
  json lo = json::array(), hi = json::array();
  for (double v : e.lower) lo.push_back(Number(v));
  for (double v : e.upper) hi.push_back(Number(v));
  return {{"format", kFormat},
          {"key", std::to_string(key)},
          {"energy", Number(e.energy)},
          {"computed", e.computed},
          {"why_not", e.why_not},
          {"lower", lo},
          {"upper", hi},
          {"quantities", q},
          {"collision_bodies", e.collision_bodies},
          {"boxes", e.boxes},
          {"open_boxes", e.open_boxes},
          {"gave_up", e.gave_up},
          {"largest_gap", Number(e.largest_gap)},
          {"seconds", Number(e.seconds)},
          {"tolerance", Number(e.tolerance)}};
}

bool FromJson(const json& j, uint64_t key, ModelEnclosure* e) {
  try {
    if (j.at("format") != kFormat || j.at("key") != std::to_string(key)) return false;
    e->energy = ParseNumber(j.at("energy"));
    e->computed = j.at("computed").get<bool>();
    e->why_not = j.at("why_not").get<std::string>();
    for (const auto& v : j.at("lower")) e->lower.push_back(ParseNumber(v));
    for (const auto& v : j.at("upper")) e->upper.push_back(ParseNumber(v));
    for (const auto& x : j.at("quantities"))
      e->quantities.push_back({x.at("name").get<std::string>(), ParseNumber(x.at("sampled")),
                               ParseNumber(x.at("bound"))});
    e->collision_bodies = j.at("collision_bodies").get<std::vector<int>>();
    e->boxes = j.at("boxes").get<long>();
    e->open_boxes = j.at("open_boxes").get<long>();
    e->gave_up = j.at("gave_up").get<bool>();
    e->largest_gap = ParseNumber(j.at("largest_gap"));
    e->seconds = ParseNumber(j.at("seconds"));
    e->tolerance = ParseNumber(j.at("tolerance"));
    return true;
  } catch (const std::exception&) {
    return false;  // unreadable: computed again
  }
}

}  // namespace

uint64_t EnclosureKey(const model::RobotModel& model, double energy,
                      const EnclosureOptions& options) {
  Fnv f;
  f.String(kFormat);
  f.Double(energy);
  f.Double(options.tolerance);
  f.Int(options.max_boxes);
  for (const model::Dof& d : model.dofs()) {
    f.Int(static_cast<long>(d.type));
    f.Double(d.lower);
    f.Double(d.upper);
    f.Double(d.effort);
    f.Double(d.damping);
  }
  for (const auto& j : model.joint_tree()) {
    f.Int(j.body);
    f.Int(j.parent);
    f.Int(j.dof);
    f.Int(static_cast<long>(j.type));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) f.Double(j.X_PJ.matrix()(r, c));
    f.Vec(j.axis);
  }
  const model::RobotDescription& d = model.description();
  f.Vec(d.gravity);
  for (const auto& b : d.bodies) {
    f.Double(b.mass);
    f.Vec(b.com);
    for (int r = 0; r < 3; ++r) f.Vec(b.inertia_com.row(r).transpose());
    for (const auto& piece : b.collision)
      for (const Eigen::Vector3d& v : piece.vertices()) f.Vec(v);
    f.Int(-1);
  }
  for (const auto& [a, b] : model.collision_pairs()) {
    f.Int(a);
    f.Int(b);
  }
  return f.h;
}

std::string DefaultCacheDir() {
  if (const char* d = std::getenv("APVERIFY_CACHE_DIR")) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/apverify";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/apverify";
  return "";
}

ModelEnclosure EncloseModelCached(const model::RobotModel& model, double energy,
                                  const EnclosureOptions& options, const std::string& dir) {
  const uint64_t key = EnclosureKey(model, energy, options);
  {
    std::lock_guard<std::mutex> lock(MemoryMutex());
    const auto it = Memory().find(key);
    if (it != Memory().end()) return it->second;
  }
  char name[64];
  std::snprintf(name, sizeof name, "enclosure-%016llx.json", static_cast<unsigned long long>(key));
  const fs::path file = dir.empty() ? fs::path() : fs::path(dir) / name;
  ModelEnclosure e;
  bool have = false;
  if (!file.empty()) {
    std::ifstream in(file);
    if (in) {
      std::stringstream text;
      text << in.rdbuf();
      const json j = json::parse(text.str(), nullptr, false);
      have = !j.is_discarded() && FromJson(j, key, &e);
      if (have) e.cache_file = file.string();
      else e = ModelEnclosure{};
    }
  }
  if (!have) {
    e = EncloseModel(model, energy, options);
    if (!file.empty()) {
      // Written beside, then renamed: a reader sees the whole file or none.
      std::error_code ec;
      fs::create_directories(dir, ec);
      const fs::path tmp = file.string() + ".tmp" + std::to_string(::getpid());
      {
        std::ofstream out(tmp);
        out << ToJson(e, key).dump(1) << "\n";
      }
      fs::rename(tmp, file, ec);
      if (ec) fs::remove(tmp, ec);
      else e.cache_file = file.string();
    }
  }
  std::lock_guard<std::mutex> lock(MemoryMutex());
  Memory()[key] = e;
  return e;
}

}  // namespace apverify::analysis::bounds
