#include "planner/RobotModel.h"

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "geometry/InputError.h"

namespace cairn::planner {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw InputError(source, 0, 0, what);
}

double number(const json& v, const std::string& key, const std::string& source) {
  if (!v.is_number()) fail(source, "robot model key '" + key + "' must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(source, "robot model key '" + key + "' must be finite");
  return d;
}

std::string readable(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A finite number in (lo, hi] (openLow) or [lo, hi].
double within(const json& v, const std::string& key, const std::string& source, double lo,
              double hi, bool openLow) {
  const double d = number(v, key, source);
  if (d < lo || d > hi || (openLow && d == lo))
    fail(source, "robot model key '" + key + "' must be in " + (openLow ? "(" : "[") +
                     readable(lo) + ", " + readable(hi) + "], got " + readable(d));
  return d;
}

}  // namespace

RobotModel defaultRobotModel() { return RobotModel{}; }

double passageWidth(const RobotModel& model) {
  if (model.gripper == GripperMode::Overhead) return model.baseWidth;
  const double left = std::max(model.baseWidth / 2, model.gripperLeft + 0.5);
  const double right = std::max(model.baseWidth / 2, 0.5 - model.gripperLeft);
  return left + right;
}

std::string cannotDrop(const RobotModel& m) {
  // The block goes down on the unit square around the gripper point; the base must stand clear
  // of it in front or beside, or every drop would put the robot where its block lands.
  const bool clearAhead = std::abs(m.gripperForward) - 0.5 >= m.baseLength / 2;
  const bool clearBeside = std::abs(m.gripperLeft) - 0.5 >= m.baseWidth / 2;
  if (clearAhead || clearBeside) return "";
  return "the robot cannot drop a block: the site it drops into (the unit square around "
         "gripper_offset [" + readable(m.gripperForward) + ", " + readable(m.gripperLeft) +
         "]) overlaps its own base (" + readable(m.baseLength) + " x " + readable(m.baseWidth) +
         " around the base centre)";
}

std::string toString(TurningModel t) {
  return t == TurningModel::ReedsShepp ? "reeds-shepp" : "dubins";
}
std::string toString(GripperMode g) { return g == GripperMode::Overhead ? "overhead" : "planar"; }

RobotModel parseRobotModel(const std::string& text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number no double holds (1e999).
    fail(source, std::string("robot model is not valid JSON: ") + e.what());
  }
  if (!doc.is_object()) fail(source, "robot model must be a JSON object");
  RobotModel m = defaultRobotModel();
  for (const auto& [key, v] : doc.items()) {
    if (key == "base_length") {
      m.baseLength = within(v, key, source, 0, kMaxRobotLength, true);
    } else if (key == "base_width") {
      m.baseWidth = within(v, key, source, 0, kMaxRobotLength, true);
    } else if (key == "gripper_offset") {
      if (!v.is_array() || v.size() != 2)
        fail(source, "robot model key 'gripper_offset' must be [forward, left]");
      m.gripperForward = within(v[0], key, source, -kMaxRobotLength, kMaxRobotLength, false);
      m.gripperLeft = within(v[1], key, source, -kMaxRobotLength, kMaxRobotLength, false);
    } else if (key == "capture_position") {
      m.capturePosition = within(v, key, source, 0, 0.5, false);
    } else if (key == "capture_rotation_deg") {
      m.captureRotationDeg = number(v, key, source);
      if (m.captureRotationDeg < 0 || m.captureRotationDeg >= 45)
        fail(source, "robot model key 'capture_rotation_deg' must be in [0, 45)");
    } else if (key == "turning_model") {
      const std::string s = v.is_string() ? v.get<std::string>() : "";
      if (s == "reeds-shepp")
        m.turning = TurningModel::ReedsShepp;
      else if (s == "dubins")
        m.turning = TurningModel::Dubins;
      else
        fail(source, "robot model key 'turning_model' must be \"reeds-shepp\" or \"dubins\", got " +
                         v.dump());
    } else if (key == "turning_radius") {
      m.turningRadius = within(v, key, source, kMinTurningRadius, kMaxRobotLength, false);
    } else if (key == "gripper_mode") {
      const std::string s = v.is_string() ? v.get<std::string>() : "";
      if (s == "overhead")
        m.gripper = GripperMode::Overhead;
      else if (s == "planar")
        m.gripper = GripperMode::Planar;
      else
        fail(source,
             "robot model key 'gripper_mode' must be \"overhead\" or \"planar\", got " + v.dump());
    } else {
      fail(source, "unknown robot model key '" + key + "'");
    }
  }
  if (const std::string why = cannotDrop(m); !why.empty()) fail(source, why);
  return m;
}

RobotModel readRobotModel(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail(path, "cannot open robot model file");
  std::ostringstream s;
  s << f.rdbuf();
  return parseRobotModel(s.str(), path);
}

std::string toJson(const RobotModel& m) {
  // Full precision so that the round trip is exact.
  json j = {{"base_length", m.baseLength},
            {"base_width", m.baseWidth},
            {"gripper_offset", {m.gripperForward, m.gripperLeft}},
            {"capture_position", m.capturePosition},
            {"capture_rotation_deg", m.captureRotationDeg},
            {"turning_model", toString(m.turning)},
            {"turning_radius", m.turningRadius},
            {"gripper_mode", toString(m.gripper)}};
  return j.dump(2);
}

}  // namespace cairn::planner
