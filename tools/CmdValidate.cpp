// `cairn validate FILE... [--json] [--algorithm A] [--robot-width W] [--clearance M]`
//
// Every file is read before anything is printed, so an input error (exit 2) never leaves a
// half-written report. One file gives SPEC §4's document; several give
// {"valid": all, "files": [document, ...]}.

#include <iostream>
#include <memory>

#include "geometry/InputError.h"
#include "geometry/ShapeParser.h"
#include "geometry/Validation.h"
#include "planner/RobotAlgorithms.h"
#include "planner/RobotModel.h"
#include "reports/ValidationReport.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "tools/OptionChecks.h"
#include "tools/Terminal.h"

namespace cairn::tools {
namespace {

struct ValidateOptions {
  std::vector<std::string> files;
  bool json = false;
  std::string algorithm;
  double robotWidth = 0;
  std::string robotFile;
  std::string clearance = "auto";
  bool allProblems = false;
};

int runValidate(const ValidateOptions& o) {
  geometry::ValidationOptions vo;
  if (o.allProblems) vo.maxProblems = vo.maxCellsPerProblem = 0;
  if (!o.algorithm.empty()) vo.algorithm = geometry::parseAlgorithm(o.algorithm);
  if (o.robotWidth > 0) vo.robotWidth = o.robotWidth;
  if (!o.robotFile.empty())
    vo.robotWidth = planner::passageWidth(robotModel(o.robotFile));
  vo.clearance = o.clearance == "exact"  ? geometry::ClearanceMethod::Exact
                 : o.clearance == "grid" ? geometry::ClearanceMethod::Grid
                                         : geometry::ClearanceMethod::Auto;
  std::vector<geometry::ShapeMap> shapes;
  for (const auto& f : o.files) shapes.push_back(loadShape(f));
  if (vo.clearance == geometry::ClearanceMethod::Grid)
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      const double c = 2 * vo.robotWidth.value_or(shapes[i].robotWidth());
      if (c != static_cast<double>(static_cast<long long>(c)))
        throw InputError(o.files[i], 0, 0,
                         "--clearance grid needs an integer clearance, but 2 x robot-width is " +
                             std::to_string(c) + "; use --clearance exact or auto");
    }

  bool allValid = true;
  nlohmann::json docs = nlohmann::json::array();
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const auto report = geometry::validate(shapes[i], vo);
    allValid = allValid && report.valid;
    if (o.json)
      docs.push_back(reports::validationJson(shownName(o.files[i]), shapes[i], report));
    else
      printText((i ? "\n" : "") + reports::validationText(shownName(o.files[i]), shapes[i], report));
  }
  if (o.json) printJson(docs.size() == 1 ? docs[0] : nlohmann::json{{"valid", allValid}, {"files", docs}});
  return allValid ? kHolds : kFails;
}

const CommandRegistration registration(10, [](CLI::App& app) -> std::function<int()> {
  auto o = std::make_shared<ValidateOptions>();
  auto* sub = app.add_subcommand(
      "validate",
      "Check designs for connectivity, holes, concavities too narrow for two robots, and marker "
      "placement (SPEC §2). Exit 0 valid, 1 problems, 2 input error.");
  sub->add_option("FILE", o->files, "shape files (.shape)")->required();
  sub->add_flag("--json", o->json, "print one JSON document (SPEC §4)");
  sub->add_option("--algorithm", o->algorithm,
                  "apply the marker checks of this algorithm: 1A (marker-edge), 1B (marker-interior "
                  "warning), 1C, 2")
      ->check(CLI::IsMember(planner::robotAlgorithmList(/*paperOnly=*/true)));
  sub->add_option("--robot-width", o->robotWidth,
                  "robot width in block widths (overrides the file's robot-width); clearance is "
                  "twice this")
      ->check(finiteNumber(0, geometry::kMaxRobotWidth, true));
  sub->add_option("--robot", o->robotFile,
                  "robot model JSON, as `cairn plan --robot` takes it: the width is the one the "
                  "robot needs to pass between blocks (its base across the heading, and the held "
                  "block too with the planar gripper); `default` is the paper's ER1 that plan "
                  "uses by default (1.5 blocks)")
      ->excludes("--robot-width");
  sub->add_flag("--all-problems", o->allProblems,
                "list every problem and every cell of each (by default the first " +
                    std::to_string(geometry::kDefaultMaxProblems) + " problems and " +
                    std::to_string(geometry::kDefaultMaxProblemCells) +
                    " cells of each are listed, and every problem is counted)");
  sub->add_option("--clearance", o->clearance,
                  "clearance test: auto (grid when 2 x width is an integer, else exact), exact "
                  "(CGAL), grid")
      ->check(CLI::IsMember({"auto", "exact", "grid"}));
  return [o] { return runValidate(*o); };
});

}  // namespace
}  // namespace cairn::tools
