#include "analysis/simulation/scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "analysis/simulation/method_block.h"
#include "model/robot_block.h"
#include "model/robot_model.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {
namespace {

using model::Dot;
using model::Index;
using model::InputError;
using model::YamlReader;

std::string Num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

class ScenarioParser {
 public:
  ScenarioParser(YamlReader* reader, std::vector<std::string>* robot_errors)
      : r_(*reader), robot_errors_(*robot_errors) {}

  Scenario Parse() {
    Scenario s;
    s.source = r_.path();
    const YAML::Node& root = r_.root();
    if (!r_.CheckMap(root, "", {"name", "robot", "duration", "control_rate", "trace_rate",
                                "integrator", "initial", "controller", "method",
                                "actuator_scale"}))
      return s;
    s.name = r_.String(root, "", "name");
    Robot(root, &s);
    s.duration = Positive(root, "", "duration", std::nullopt);
    if (s.duration > kMaxDurationS)
      r_.Error(root["duration"], "duration",
               "must be at most " + Num(kMaxDurationS) + " s (the longest run simulated)");
    ControlRate(root, &s);
    s.trace_rate = Positive(root, "", "trace_rate", 100.0);
    if (std::isfinite(s.duration) && s.trace_rate * std::min(s.duration, kMaxDurationS) >
                                         kMaxTraceRows)
      r_.Error(root["trace_rate"], "trace_rate",
               "times duration must be at most " + Num(kMaxTraceRows) + " trace rows");
    ActuatorScale(root, &s);
    Integrator(root, &s);
    Initial(root, &s);
    Controller(root, &s);
    MethodAndParams(root, &s);
    s.model = model_;
    return s;
  }

 private:
  // ---- robot --------------------------------------------------------------
  void Robot(const YAML::Node& root, Scenario* s) {
    const YAML::Node node = root["robot"];
    const std::string name = node.IsDefined() ? YamlReader::Render(node) : "builtin";
    if (!model::ReadRobotBlock(r_, root, &s->robot_source)) return;  // reported
    s->robot_path = s->robot_source.path;
    const YAML::Mark mark = node.IsDefined() ? node.Mark() : root.Mark();
    try {
      robot_ = model::LoadRobot(s->robot_source);
    } catch (const InputError& e) {
      r_.ErrorAt(mark, "robot", name,
                 "the robot description " + model::DescribeRobotSource(s->robot_source) +
                     " has " + std::to_string(e.messages().size()) +
                     " error(s), listed below");
      for (const auto& m : e.messages()) robot_errors_.push_back(m);
      return;
    }
    try {
      model_ = std::make_shared<const model::RobotModel>(robot_);
      n_ = model_->num_dofs();
    } catch (const std::exception& e) {
      r_.ErrorAt(mark, "robot", name, std::string("cannot build the model: ") + e.what());
    }
    if (model_ != nullptr && n_ == 0)
      r_.ErrorAt(mark, "robot", name, "the robot has no revolute or prismatic joint");
  }

  // ---- simulation settings --------------------------------------------------
  // A number > 0 (required if there is no fallback).
  double Positive(const YAML::Node& map, const std::string& key, const char* name,
                  std::optional<double> fallback) {
    const double v = r_.Number(map, key, name, fallback);
    if (std::isfinite(v) && !(v > 0)) r_.Error(map[name], Dot(key, name), "must be > 0");
    return v;
  }

  // A number >= 0 with a fallback.
  double NonNegative(const YAML::Node& map, const std::string& key, const char* name,
                     double fallback) {
    const double v = r_.Number(map, key, name, fallback);
    if (std::isfinite(v) && v < 0) r_.Error(map[name], Dot(key, name), "must be >= 0");
    return v;
  }

  // control_rate: a number > 0 [Hz], or "continuous" (stored as 0).
  void ControlRate(const YAML::Node& root, Scenario* s) {
    const YAML::Node n = r_.Child(root, "", "control_rate", false);
    if (!n.IsDefined()) return;
    if (n.IsScalar()) {
      const std::string& t = n.Scalar();
      if (t == "continuous") {
        s->control_rate = 0;
        return;
      }
      double v = 0;
      if (!model::ParseNumber(t, &v)) {
        r_.Error(n, "control_rate", "must be a number > 0 [Hz] or the word continuous");
        return;
      }
    }
    s->control_rate = Positive(root, "", "control_rate", 1000.0);
    if (!(s->control_rate > 0)) return;  // reported
    if (s->control_rate > kMaxControlRateHz)
      r_.Error(n, "control_rate", "must be at most " + Num(kMaxControlRateHz) + " Hz");
    // A rate below 1/duration never ticks: the run would simulate nothing.
    else if (std::isfinite(s->duration) && s->duration > 0 &&
             s->control_rate * s->duration < 1)
      r_.Error(n, "control_rate",
               "must be at least 1/duration = " + Num(1 / s->duration) +
                   " Hz (one control tick in the run), or the word continuous");
  }

  // actuator_scale: a number > 0 multiplying every joint's effort limit.
  void ActuatorScale(const YAML::Node& root, Scenario* s) {
    if (!root["actuator_scale"].IsDefined()) return;
    const double v = Positive(root, "", "actuator_scale", 1.0);
    if (!(std::isfinite(v) && v > 0)) return;  // reported
    s->actuator_scale = v;
    if (model_ == nullptr || v == 1) return;
    for (model::JointDescription& j : robot_.joints) j.effort *= v;
    model_ = std::make_shared<const model::RobotModel>(robot_);  // the scaled limits
  }

  void Integrator(const YAML::Node& root, Scenario* s) {
    const YAML::Node n = r_.Child(root, "", "integrator", false);
    if (!n.IsDefined()) return;
    const std::string k = "integrator";
    if (!r_.CheckMap(n, k, {"type", "accuracy", "max_step"})) return;
    IntegratorSpec& spec = s->integrator;
    const std::string type = r_.String(n, k, "type", ToString(spec.type));
    const bool known = ParseIntegratorType(type, &spec.type);
    if (!known && n["type"].IsDefined())
      r_.Error(n["type"], Dot(k, "type"),
               "must be rk-merson, rk3, rk2, verlet, explicit-euler, cpodes (the Simbody "
               "plant), eigen-rk-merson or eigen-rk4 (the fast plant)");
    // The fast plant integrates between control ticks only.
    if (known && IsFastPlant(spec.type) && s->control_rate == 0)
      r_.Error(n["type"], Dot(k, "type"),
               "the fast plant needs a sampled controller (control_rate > 0); continuous "
               "control runs on the Simbody plant (rk-merson, ...)");
    spec.accuracy = r_.Number(n, k, "accuracy", spec.accuracy);
    if (std::isfinite(spec.accuracy) && !(spec.accuracy > 0 && spec.accuracy < 1))
      r_.Error(n["accuracy"], Dot(k, "accuracy"), "must be > 0 and < 1 (a relative accuracy)");
    spec.max_step = NonNegative(n, k, "max_step", spec.max_step);
  }

  // ---- vectors of size N ------------------------------------------------------
  // A list of N numbers (any length if N is unknown); empty if missing or bad.
  Eigen::VectorXd Vector(const YAML::Node& map, const std::string& key, const char* name,
                         bool required) {
    const std::vector<double> v = r_.Numbers(map, key, name, n_ > 0 ? n_ : -1, required);
    Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
    for (size_t i = 0; i < v.size(); ++i) out[static_cast<Eigen::Index>(i)] = v[i];
    return out;
  }

  // Reports the entries of q (read from the list `node`) outside the joint limits.
  void CheckLimits(const YAML::Node& node, const std::string& key, const Eigen::VectorXd& q) {
    if (model_ == nullptr || q.size() != n_) return;
    for (int i = 0; i < n_; ++i) {
      const model::Dof& d = model_->dofs()[i];
      if (std::isfinite(q[i]) && (q[i] < d.lower || q[i] > d.upper))
        r_.Error(node[i], Index(key, i),
                 "must be within the joint limits [" + Num(d.lower) + ", " + Num(d.upper) +
                     "] of dof " + d.name);
    }
  }

  // A gain: a number (every entry the same) or a list of `size` numbers, each >= 0.
  std::optional<Eigen::VectorXd> Gain(const YAML::Node& map, const std::string& key,
                                      const char* name, int size,
                                      std::optional<double> fallback) {
    const YAML::Node n = r_.Child(map, key, name, !fallback.has_value());
    if (!n.IsDefined()) {
      if (!fallback.has_value() || size <= 0) return std::nullopt;
      return Eigen::VectorXd::Constant(size, *fallback);
    }
    const std::string k = Dot(key, name);
    if (size <= 0) return std::nullopt;  // N unknown: the robot's errors say why
    Eigen::VectorXd out(size);
    if (n.IsScalar()) {
      const double v = r_.AsNumber(n, k);
      if (std::isnan(v)) return std::nullopt;
      if (v < 0) {
        r_.Error(n, k, "must be >= 0");
        return std::nullopt;
      }
      out.setConstant(v);
      return out;
    }
    if (!n.IsSequence() || static_cast<int>(n.size()) != size) {
      r_.Error(n, k, "must be a number or a list of " + std::to_string(size) + " numbers");
      return std::nullopt;
    }
    bool ok = true;
    for (int i = 0; i < size; ++i) {
      out[i] = r_.AsNumber(n[i], Index(k, i));
      if (std::isnan(out[i])) {
        ok = false;
      } else if (out[i] < 0) {
        r_.Error(n[i], Index(k, i), "must be >= 0");
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    return out;
  }

  // ---- initial state ------------------------------------------------------------
  void Initial(const YAML::Node& root, Scenario* s) {
    const YAML::Node n = r_.Child(root, "", "initial", true);
    if (!n.IsDefined()) return;
    const std::string k = "initial";
    if (!r_.CheckMap(n, k, {"q", "qdot"})) return;
    s->q0 = Vector(n, k, "q", true);
    CheckLimits(n["q"], Dot(k, "q"), s->q0);
    if (n["qdot"].IsDefined())
      s->qdot0 = Vector(n, k, "qdot", false);
    else if (n_ > 0)
      s->qdot0 = Eigen::VectorXd::Zero(n_);
  }

  // ---- trajectories -------------------------------------------------------------
  // {interpolation, <list>: [{t, <value>: [...]}, ...]}. `size` is the size of
  // each value (3 for points, N otherwise; < 0 if unknown).
  Trajectory Waypoints(const YAML::Node& map, const std::string& key, const char* name,
                       const char* list, const char* value, int size, bool check_limits,
                       Interpolation fallback) {
    const YAML::Node n = r_.Child(map, key, name, true);
    const std::string k = Dot(key, name);
    if (!n.IsDefined()) return {};
    const size_t before = r_.errors().size();
    if (!r_.CheckMap(n, k, {"interpolation", list})) return {};
    Interpolation interp = fallback;
    const std::string iname = r_.String(n, k, "interpolation", ToString(fallback));
    if (!iname.empty() && !ParseInterpolation(iname, &interp))
      r_.Error(n["interpolation"], Dot(k, "interpolation"), "must be constant, linear or pchip");
    const YAML::Node pts = r_.Child(n, k, list, true);
    const std::string kl = Dot(k, list);
    if (!pts.IsDefined()) return {};
    if (!pts.IsSequence() || pts.size() == 0) {
      r_.Error(pts, kl, std::string("must be a non-empty list of {t, ") + value + "}");
      return {};
    }
    std::vector<double> times;
    std::vector<Eigen::VectorXd> values;
    double previous = NAN;
    for (size_t i = 0; i < pts.size(); ++i) {
      const std::string ki = Index(kl, i);
      if (!r_.CheckMap(pts[i], ki, {"t", value})) continue;
      const double t = r_.Number(pts[i], ki, "t");
      if (std::isfinite(t)) {
        if (t < 0)
          r_.Error(pts[i]["t"], Dot(ki, "t"), "must be >= 0 (time from the start) [s]");
        else if (std::isfinite(previous) && !(t > previous))
          r_.Error(pts[i]["t"], Dot(ki, "t"),
                   "must be greater than the previous waypoint's t (" + Num(previous) + ")");
        previous = t;
      }
      Eigen::VectorXd v;
      if (size == 3) {
        const Eigen::Vector3d p = r_.Vec3(pts[i], ki, value);
        v = p;
      } else {
        v = Vector(pts[i], ki, value, true);
        if (check_limits) CheckLimits(pts[i][value], Dot(ki, value), v);
      }
      times.push_back(t);
      values.push_back(v);
    }
    if (r_.errors().size() != before || size < 0) return {};
    try {
      return Trajectory(std::move(times), std::move(values), interp);
    } catch (const std::invalid_argument& e) {
      r_.Error(n, k, e.what());
      return {};
    }
  }

  // ---- controller ---------------------------------------------------------------
  void Controller(const YAML::Node& root, Scenario* s) {
    const YAML::Node n = r_.Child(root, "", "controller", true);
    if (!n.IsDefined()) return;
    const std::string k = "controller";
    if (!n.IsMap()) {
      r_.Error(n, k, "must be a mapping of keys to values");
      return;
    }
    const std::string type = r_.String(n, k, "type");
    ControllerSpec& c = s->controller;
    const size_t before = r_.errors().size();
    if (type == "task_pd") {
      c.type = ControllerSpec::Type::kTaskPd;
      r_.CheckMap(n, k, {"type", "body", "point", "kp", "kd", "posture", "null_kp", "null_kd",
                         "dls_damping", "reference"});
      TaskPd(n, k, s);
    } else if (type == "joint_pd") {
      c.type = ControllerSpec::Type::kJointPd;
      r_.CheckMap(n, k, {"type", "kp", "kd", "gravity_compensation", "reference"});
      JointPd(n, k, s);
    } else if (type == "torque_schedule") {
      c.type = ControllerSpec::Type::kTorqueSchedule;
      r_.CheckMap(n, k, {"type", "schedule"});
      c.torque_schedule = Waypoints(n, k, "schedule", "points", "f", n_, false,
                                    Interpolation::kLinear);
    } else {
      if (!type.empty())
        r_.Error(n["type"], Dot(k, "type"), "must be task_pd, joint_pd or torque_schedule");
      return;
    }
    // The factories' own checks, as a last line of defence.
    if (r_.errors().size() != before || n_ <= 0) return;
    try {
      switch (c.type) {
        case ControllerSpec::Type::kTaskPd: MakeTaskPdController(c.task_pd, n_); break;
        case ControllerSpec::Type::kJointPd: MakeJointPdController(c.joint_pd); break;
        case ControllerSpec::Type::kTorqueSchedule:
          MakeTorqueScheduleController(c.torque_schedule);
          break;
      }
    } catch (const std::invalid_argument& e) {
      r_.Error(n, k, e.what());
    }
  }

  void TaskPd(const YAML::Node& n, const std::string& k, Scenario* s) {
    TaskPdParams& p = s->controller.task_pd;
    const std::string body = r_.String(n, k, "body");
    if (!body.empty() && model_ != nullptr) {
      p.body = robot_.FindBody(body);
      if (p.body < 0)
        r_.Error(n["body"], Dot(k, "body"), "names no body of robot " + robot_.name);
      else if (model_->is_base_body(p.body))
        r_.Error(n["body"], Dot(k, "body"),
                 "must be a moving body (this one is part of the fixed base)");
    }
    p.p_B = r_.Vec3(n, k, "point");
    if (auto g = Gain(n, k, "kp", 3, p.kp[0])) p.kp = *g;
    if (auto g = Gain(n, k, "kd", 3, p.kd[0])) p.kd = *g;
    if (n["posture"].IsDefined()) {
      p.posture = Vector(n, k, "posture", false);
      CheckLimits(n["posture"], Dot(k, "posture"), p.posture);
    }
    p.null_kp = NonNegative(n, k, "null_kp", p.null_kp);
    p.null_kd = NonNegative(n, k, "null_kd", p.null_kd);
    p.dls_damping = NonNegative(n, k, "dls_damping", p.dls_damping);
    p.reference = Waypoints(n, k, "reference", "waypoints", "p", 3, false, Interpolation::kPchip);
  }

  void JointPd(const YAML::Node& n, const std::string& k, Scenario* s) {
    JointPdParams& p = s->controller.joint_pd;
    if (auto g = Gain(n, k, "kp", n_, std::nullopt)) p.kp = *g;
    if (auto g = Gain(n, k, "kd", n_, std::nullopt)) p.kd = *g;
    p.gravity_compensation = r_.Bool(n, k, "gravity_compensation", true);
    p.reference =
        Waypoints(n, k, "reference", "waypoints", "q", n_, true, Interpolation::kPchip);
  }

  // ---- method -------------------------------------------------------------------
  void MethodAndParams(const YAML::Node& root, Scenario* s) {
    const YAML::Node n = r_.Child(root, "", "method", true);
    if (!n.IsDefined()) return;
    ReadMethodBlock(r_, n, "method", IsBuiltinRobot(s->robot_path), &s->method, &s->params,
                    &s->warnings, &s->params_source);
  }

  YamlReader& r_;
  std::vector<std::string>& robot_errors_;
  model::RobotDescription robot_;
  std::shared_ptr<const model::RobotModel> model_;
  int n_{-1};  // the robot's dof count; -1 until the robot is loaded
};

Scenario ParseWith(YamlReader& reader) {
  reader.ThrowIfErrors();
  std::vector<std::string> robot_errors;
  Scenario s = ScenarioParser(&reader, &robot_errors).Parse();
  if (!reader.ok() || !robot_errors.empty()) {
    std::vector<std::string> all = reader.errors();
    all.insert(all.end(), robot_errors.begin(), robot_errors.end());
    throw InputError(std::move(all));
  }
  return s;
}

}  // namespace

namespace {
constexpr std::pair<IntegratorType, const char*> kIntegratorNames[] = {
    {IntegratorType::kRkMerson, "rk-merson"},
    {IntegratorType::kRk3, "rk3"},
    {IntegratorType::kRk2, "rk2"},
    {IntegratorType::kVerlet, "verlet"},
    {IntegratorType::kExplicitEuler, "explicit-euler"},
    {IntegratorType::kCpodes, "cpodes"},
    {IntegratorType::kEigenRkMerson, "eigen-rk-merson"},
    {IntegratorType::kEigenRk4, "eigen-rk4"},
};
}  // namespace

const char* ToString(IntegratorType type) {
  for (const auto& [t, name] : kIntegratorNames)
    if (t == type) return name;
  return "?";
}

bool ParseIntegratorType(const std::string& name, IntegratorType* type) {
  for (const auto& [t, n] : kIntegratorNames)
    if (name == n) {
      *type = t;
      return true;
    }
  return false;
}

std::string IntegratorTypeNames() {
  std::string all;
  for (const auto& [t, name] : kIntegratorNames) all += std::string(all.empty() ? "" : ", ") + name;
  return all;
}

bool IsFastPlant(IntegratorType type) {
  return type == IntegratorType::kEigenRkMerson || type == IntegratorType::kEigenRk4;
}

const char* ToString(ControllerSpec::Type type) {
  switch (type) {
    case ControllerSpec::Type::kTaskPd: return "task_pd";
    case ControllerSpec::Type::kJointPd: return "joint_pd";
    case ControllerSpec::Type::kTorqueSchedule: return "torque_schedule";
  }
  return "?";
}

Scenario LoadScenario(const std::string& path) {
  YamlReader reader(path);
  return ParseWith(reader);
}

Scenario ParseScenario(const std::string& path, const std::string& text) {
  YamlReader reader(path, text);
  return ParseWith(reader);
}

}  // namespace apverify::analysis
