#pragma once
// The physical robot a drop is planned for: its base footprint, where the
// gripper holds the block, how forgiving the self-aligning magnets are, how it turns, and whether
// the held block clears the placed ones. All lengths are in block widths (1 = one 8.5-inch block).

#include <string>

namespace cairn::planner {

enum class TurningModel { ReedsShepp, Dubins };
// Overhead: the held block rides above placed blocks (paper, Sec. VI: about 2 inches of clearance
// over 1.5-inch blocks), so only the base must avoid them. Planar: the held block must avoid them
// as well, as a gripper holding the block at floor level would.
enum class GripperMode { Overhead, Planar };

struct RobotModel {
  // Default: the paper's ER1 with 8.5-inch blocks. These figures are ASSUMPTIONS (the paper gives
  // no base dimensions): an ER1 wheelbase with its laptop deck is about 13.6 in long and 12.75 in
  // wide, i.e. 1.6 x 1.5 blocks; the gripper holds the block centre 1.35 blocks ahead of the base
  // centre (half the base, half a block, and a 0.4 in gap), on the centre line; the magnets pull
  // in a block dropped up to 0.15 blocks (1.3 in) off centre and 10 degrees rotated. The ER1 is a
  // differential drive (it can reverse), so Reeds-Shepp curves; the 0.5-block turning radius is a
  // planning choice for smooth, trackable paths, not a hardware limit (it can turn in place).
  double baseLength = 1.6;           // along the heading
  double baseWidth = 1.5;            // across the heading
  double gripperForward = 1.35;      // held block centre, in the robot frame: ahead of base centre
  double gripperLeft = 0.0;          // ... and to the left of it
  double capturePosition = 0.15;     // max distance of held block centre from the site centre
  double captureRotationDeg = 10.0;  // max rotation of the held block from the grid (mod 90 deg)
  TurningModel turning = TurningModel::ReedsShepp;
  double turningRadius = 0.5;
  GripperMode gripper = GripperMode::Overhead;

  friend bool operator==(const RobotModel&, const RobotModel&) = default;
};

RobotModel defaultRobotModel();

// The documented ranges of a robot model's lengths (block widths).
inline constexpr double kMaxRobotLength = 20;
// Below about 0.05 the drop planner's cost outside its per-drop budget grows steeply (24 drops of
// the 5 x 5 square: 0.2 s at radius 0.5, 2.4 s at 0.02, 17 s at 0.01) while adding nothing
// physical (0.05 blocks is 0.4 inch: turning in place).
inline constexpr double kMinTurningRadius = 0.05;

// The width (block widths) of what must pass between placed blocks when this robot travels along
// the structure: the width across the heading that SPEC §2's clearance (two robots side by
// side) is checked with, so that `validate --robot` and `plan` judge a design by one robot. With
// the overhead gripper the held block rides above the blocks and only the base counts; with the
// planar gripper the held block's extent across the heading counts too.
double passageWidth(const RobotModel& model);

// Why this robot can never drop a block ("" when it can): its base covers the drop site.
std::string cannotDrop(const RobotModel& model);

// The JSON form: one object, every key optional (missing keys keep the default above):
//   {"base_length": 1.6, "base_width": 1.5, "gripper_offset": [1.35, 0.0],
//    "capture_position": 0.15, "capture_rotation_deg": 10, "turning_model": "reeds-shepp",
//    "turning_radius": 0.5, "gripper_mode": "overhead"}
// Unknown keys, wrong types and out-of-range values throw cairn::InputError naming `source` and
// the key. Ranges (block widths, degrees): base_length and base_width in (0, 20], each
// gripper_offset coordinate in [-20, 20], capture_position in [0, 0.5], capture_rotation_deg in
// [0, 45), turning_radius in [0.05, 20]. A model whose base covers the site it drops into
// (cannotDrop) is refused too: every drop of such a robot would be impossible, never "ok".
RobotModel parseRobotModel(const std::string& json, const std::string& source);
// Reads a file; an unreadable file is an InputError too.
RobotModel readRobotModel(const std::string& path);
// The JSON form above, all keys written; parseRobotModel(toJson(m), s) == m.
std::string toJson(const RobotModel& model);

std::string toString(TurningModel t);  // "reeds-shepp" | "dubins"
std::string toString(GripperMode g);   // "overhead" | "planar"

}  // namespace cairn::planner
