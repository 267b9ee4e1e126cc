// The extension module cairn._cairn (README, "From Python"): the functions of the service layer
// (service/) that the commands of tools/ call too, with their results as Python objects whose
// to_dict() is the command's --json document and whose _repr_svg_/_repr_html_ are the pictures
// of reports/. Nothing is decided here that a command decides differently: options go through
// service/ as the CLI's do.
//
// Long calls run without the GIL. Ctrl-C during one sets verifier/Interrupt.h's flag (a SIGINT
// handler installed for the call's duration), the run ends at its next safe point as
// `incomplete` with limit "interrupted", and cairn.Interrupted (a KeyboardInterrupt) is raised
// carrying that incomplete result as `.result`.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <signal.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/InputError.h"
#include "geometry/Polyominoes.h"
#include "geometry/ShapeParser.h"
#include "geometry/ShapeWriter.h"
#include "geometry/Validation.h"
#include "planner/BuildPlan.h"
#include "planner/RobotModel.h"
#include "planner/Simulator.h"
#include "reports/Document.h"
#include "reports/Escape.h"
#include "reports/HtmlReport.h"
#include "reports/PlanReport.h"
#include "reports/RobotVerifyReport.h"
#include "reports/SimulateReport.h"
#include "reports/SwarmSvg.h"
#include "reports/SweepReport.h"
#include "reports/SymbolicReport.h"
#include "reports/ValidationReport.h"
#include "reports/VerifyReport.h"
#include "service/DesignInput.h"
#include "service/ExplicitVerify.h"
#include "service/Lookups.h"
#include "service/NumberChecks.h"
#include "service/RobotVerify.h"
#include "service/SweepRequest.h"
#include "service/SymbolicVerify.h"
#include "verifier/Interrupt.h"
#include "verifier/Replay.h"
#include "verifier/ThreadTeam.h"

namespace py = pybind11;

namespace cairn::python {
namespace {

using geometry::Cell;
using geometry::ShapeMap;

// ---- errors ----------------------------------------------------------------------------------

// Created in PYBIND11_MODULE; owned by the module for the interpreter's lifetime.
PyObject* inputErrorType = nullptr;
PyObject* designErrorType = nullptr;
PyObject* interruptedType = nullptr;

[[noreturn]] void raiseWith(PyObject* type, const std::string& message,
                        const std::vector<std::pair<const char*, py::object>>& attributes) {
  py::object error = py::reinterpret_borrow<py::object>(type)(message);
  for (const auto& [name, value] : attributes) error.attr(name) = value;
  PyErr_SetObject(type, error.ptr());
  throw py::error_already_set();
}

// ---- numbers ---------------------------------------------------------------------------------

// Every number is checked as the command checks its option (service/NumberChecks.h), with the same
// message, raised as cairn.InputError naming the option. A bool, a float or a str given for a
// count is refused as "2.5" typed on the command line is, never cast; an int of any size is
// compared as the digits a user would type.
std::string argumentText(py::handle value) {
  if (py::isinstance<py::bool_>(value)) return py::str(value);
  if (py::isinstance<py::int_>(value)) return py::str(value);
  if (py::isinstance<py::float_>(value)) return py::repr(value);
  return py::repr(value);
}

std::uint64_t countArgument(py::handle value, const char* option, std::uint64_t lo,
                            std::uint64_t hi) {
  return service::parseWholeNumber(option, argumentText(value), lo, hi);
}

// A float option (an int is accepted as its value, as the command accepts "5"); `problem` is
// the command's check of the text.
template <class Problem>
double numberArgument(py::handle value, const char* option, Problem problem) {
  const bool number = !py::isinstance<py::bool_>(value) &&
                      (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value));
  const std::string text = argumentText(value);
  const std::string why = number ? problem(text) : problem("'" + text + "'");
  if (!why.empty()) throw InputError(option, 0, 0, why);
  return py::cast<double>(value);
}

double secondsArgument(py::handle value, const char* option) {
  return numberArgument(value, option,
                        [](const std::string& t) { return service::secondsProblem(t); });
}

double rangeArgument(py::handle value, const char* option, double lo, double hi, bool openLow) {
  return numberArgument(value, option, [&](const std::string& t) {
    return service::finiteNumberProblem(t, lo, hi, openLow);
  });
}

// ---- interrupts ------------------------------------------------------------------------------

void onSigint(int) { verifier::requestInterrupt(); }

bool onMainThread() {
  const py::module_ threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

// Runs `work` without the GIL, with SIGINT asking it to stop (only on the main thread, where
// Python itself takes SIGINT); the previous handler is back before this returns. Returns whether
// an interrupt was requested during the call.
template <class Work>
bool runInterruptibly(Work&& work) {
  verifier::interruptFlag().store(false);
  const bool handle = onMainThread();
  struct sigaction previous {};
  if (handle) {
    struct sigaction sa {};
    sa.sa_handler = onSigint;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    ::sigaction(SIGINT, &sa, &previous);
  }
  struct Restore {
    bool handle;
    struct sigaction* previous;
    ~Restore() {
      if (handle) ::sigaction(SIGINT, previous, nullptr);
    }
  } restore{handle, &previous};
  {
    py::gil_scoped_release release;
    work();
  }
  const bool interrupted = verifier::interruptRequested();
  verifier::interruptFlag().store(false);
  return interrupted;
}

// Raises cairn.Interrupted carrying `result` when `interrupted`; returns `result` otherwise.
template <class Result>
py::object finish(std::shared_ptr<Result> result, bool interrupted) {
  py::object object = py::cast(result);
  if (interrupted)
    raiseWith(interruptedType, "interrupted: the run ended as incomplete; its result is .result",
          {{"result", object}});
  return object;
}

// ---- JSON and pictures -----------------------------------------------------------------------

py::object toPython(const nlohmann::json& doc) {
  return py::module_::import("json").attr("loads")(
      doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

// A notebook's rich view: the picture above the command's text report.
std::string htmlOf(const std::string& svg, const std::string& text) {
  return "<div class=\"cairn\">" + svg + "<pre>" + reports::escapeHtml(text) + "</pre></div>";
}

py::list cellList(const std::vector<Cell>& cells) {
  py::list out;
  for (const Cell c : cells) out.append(py::make_tuple(c.x, c.y));
  return out;
}

// ---- Shape -----------------------------------------------------------------------------------

// A pair of ints, each within int's range (a cell's coordinate); anything else is an InputError
// of `name` saying what was given.
std::pair<int, int> pairOf(py::handle item, const char* what, const std::string& name) {
  const auto refuse = [&] {
    throw InputError(name, 0, 0,
                     std::string(what) + " must be a pair of integers from " +
                         std::to_string(std::numeric_limits<int>::min()) + " to " +
                         std::to_string(std::numeric_limits<int>::max()) + ", not " +
                         std::string(py::repr(item)));
  };
  if (!py::isinstance<py::sequence>(item) || py::isinstance<py::str>(item) || py::len(item) != 2)
    refuse();
  const py::sequence s = py::reinterpret_borrow<py::sequence>(item);
  int v[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    const py::object x = s[static_cast<std::size_t>(i)];
    if (py::isinstance<py::bool_>(x) || !py::isinstance<py::int_>(x)) refuse();
    const long long n = PyLong_AsLongLong(x.ptr());
    if (n == -1 && PyErr_Occurred()) {
      PyErr_Clear();
      refuse();
    }
    if (n < std::numeric_limits<int>::min() || n > std::numeric_limits<int>::max()) refuse();
    v[i] = static_cast<int>(n);
  }
  return {v[0], v[1]};
}

// A design's name (and the file it stands for in messages): printable text on one line, as the
// parser requires of a file's `name =` (geometry/ShapeParser.cpp).
void checkName(const std::string& name) {
  for (const char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\t') || c == 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "0x%02X", c);
      throw InputError("name", 0, 0,
                       std::string("control character ") + buf +
                           " in the name; a name is printable text on one line");
    }
  }
}

// A design and the name it is shown under ("file" in documents and messages).
struct Shape {
  ShapeMap map;
  std::string file;
};

Shape shapeFromFile(const std::string& path) { return {service::loadShape(path), path}; }

Shape shapeFromText(const std::string& text, const std::string& name) {
  checkName(name);
  try {
    return {geometry::parseShape(text, name), name};
  } catch (const std::length_error& e) {
    throw InputError(name, 0, 0, e.what());
  }
}

// Cells as (x, y) pairs, x east and y north; or a 2-D boolean array drawn as a shape file is
// (row 0 the northmost, True a design cell), its marker given as (row, column).
Shape shapeFromCells(py::object cells, py::object marker, const std::string& name,
                     const std::string& markerEdge, py::object robotWidth) {
  checkName(name);
  std::vector<Cell> given;
  Cell markerCell{};
  const std::pair<int, int> m = pairOf(marker, "marker", name);
  if (py::hasattr(cells, "ndim") && py::hasattr(cells, "dtype")) {
    if (py::cast<int>(cells.attr("ndim")) != 2)
      throw py::value_error("an array of cells must be 2-D (rows north to south)");
    if (py::cast<std::string>(cells.attr("dtype").attr("kind")) != "b")
      throw py::type_error("an array of cells must be boolean (True: a design cell)");
    const py::list rows = cells.attr("tolist")();
    const int height = static_cast<int>(rows.size());
    for (int r = 0; r < height; ++r) {
      const py::list row = rows[static_cast<std::size_t>(r)];
      for (int c = 0; c < static_cast<int>(row.size()); ++c)
        if (py::cast<bool>(row[static_cast<std::size_t>(c)])) given.push_back({c, height - 1 - r});
    }
    markerCell = {m.second, height - 1 - m.first};
  } else {
    for (py::handle item : cells) {
      const auto [x, y] = pairOf(item, "each cell", name);
      given.push_back({x, y});
    }
    markerCell = {m.first, m.second};
  }
  // The box in 64 bits before any subtraction: cells at both ends of int's range would
  // overflow it. The same message as a file's box (geometry/ShapeMap.cpp).
  if (!given.empty()) {
    std::int64_t minX = given[0].x, maxX = minX, minY = given[0].y, maxY = minY;
    for (const Cell c : given) {
      minX = std::min<std::int64_t>(minX, c.x), maxX = std::max<std::int64_t>(maxX, c.x);
      minY = std::min<std::int64_t>(minY, c.y), maxY = std::max<std::int64_t>(maxY, c.y);
    }
    const std::int64_t width = maxX - minX + 1, height = maxY - minY + 1;
    if (width * height > ShapeMap::kMaxBoxSites)
      throw InputError(name, 0, 0,
                       "design bounding box of " + std::to_string(width) + " x " +
                           std::to_string(height) + " sites exceeds the limit of 5000 x 5000");
  }
  bool hasMarker = false;
  for (Cell& c : given) {
    hasMarker = hasMarker || c == markerCell;
    c = {c.x - markerCell.x, c.y - markerCell.y};
  }
  if (!hasMarker) throw InputError(name, 0, 0, "the marker is not one of the cells");
  // Through the writer and the parser, so that a design from cells obeys every rule and limit
  // of SPEC §1 that a file does.
  geometry::ShapeHeader header;
  header.name = name;
  header.robotWidth = rangeArgument(robotWidth, "robot_width", 0, geometry::kMaxRobotWidth, true);
  if (!markerEdge.empty()) {
    const auto edge = geometry::parseDirection(markerEdge);
    if (!edge) throw InputError(name, 0, 0, "marker_edge must be north, south, east or west, not '" + markerEdge + "'");
    header.markerEdge = edge;
  }
  std::sort(given.begin(), given.end(), geometry::rowMajorLess);
  if (std::adjacent_find(given.begin(), given.end()) != given.end())
    throw InputError(name, 0, 0, "a cell is given twice");
  try {
    return {geometry::parseShape(geometry::writeShape(ShapeMap(given, header)), name), name};
  } catch (const std::length_error& e) {
    throw InputError(name, 0, 0, e.what());
  }
}

std::string shapeSvg(const Shape& s) { return reports::designSvg(s.map, {}); }

// ---- validate --------------------------------------------------------------------------------

struct ValidationResult {
  Shape shape;
  geometry::ValidationReport report;
  nlohmann::json document() const {
    return reports::validationJson(service::shownName(shape.file), shape.map, report);
  }
  std::string text() const {
    return reports::validationText(service::shownName(shape.file), shape.map, report);
  }
  std::string svg() const { return reports::designSvg(shape.map, report); }
};

py::list problemList(const std::vector<geometry::Problem>& problems) {
  py::list out;
  for (const auto& p : problems) {
    py::dict d;
    d["kind"] = p.kind;
    d["cells"] = cellList(p.cells);
    d["message"] = p.message;
    out.append(d);
  }
  return out;
}

geometry::ValidationOptions validationOptions(const py::object& robotWidth,
                                              const std::optional<std::string>& algorithm,
                                              bool allProblems) {
  geometry::ValidationOptions vo;
  if (allProblems) vo.maxProblems = vo.maxCellsPerProblem = 0;
  if (algorithm) vo.algorithm = service::robotAlgorithmByName(*algorithm).markerRules;
  if (!robotWidth.is_none())
    vo.robotWidth = rangeArgument(robotWidth, "--robot-width", 0, geometry::kMaxRobotWidth, true);
  return vo;
}

std::shared_ptr<ValidationResult> validate(const Shape& shape, py::object robotWidth,
                                           std::optional<std::string> algorithm, bool allProblems) {
  const geometry::ValidationOptions vo = validationOptions(robotWidth, algorithm, allProblems);
  auto result = std::make_shared<ValidationResult>(ValidationResult{shape, {}});
  {
    py::gil_scoped_release release;
    result->report = geometry::validate(shape.map, vo);
  }
  return result;
}

// ---- verify and replay -----------------------------------------------------------------------

struct VerifyResult {
  Shape shape;       // with the marker where the run had it
  std::string marker;  // as asked ("3,3"), or empty
  std::string variant;
  bool exploreAll = false;
  verifier::Verification verification;
  std::optional<service::SymbolicRun> symbolic;
  // auto's directed search answered (its counterexample is not shown to be shortest).
  std::optional<verifier::DirectedSearchResult> directed;

  nlohmann::json document() const {
    nlohmann::json doc =
        symbolic   ? reports::symbolicVerificationJson(verification, symbolic->outcome,
                                                       symbolic->certificate)
        : directed ? reports::portfolioSearchJson(verification, variant, &*directed)
                   : reports::explicitVerificationJson(verification, exploreAll, variant);
    reports::addDesignFields(doc, shape.file, shape.map.size());
    return doc;
  }
  std::string text() const {
    if (symbolic)
      return reports::symbolicVerificationText(shape.file, shape.map, verification,
                                               symbolic->outcome, symbolic->certificate,
                                               {marker, variant});
    return reports::verificationText(shape.file, shape.map, verification, exploreAll,
                                     {marker, variant});
  }
  std::string svg() const {
    if (verification.counterexample && !verification.counterexample->violations.empty() &&
        shape.map.size() <= verifier::kMaxVerifierCells)
      return reports::counterexampleSvg(shape.map, *verification.counterexample);
    return reports::designSvg(shape.map, {});
  }
  std::string html() const {
    std::string plot;
    if (!verification.stats.layerStates.empty())
      plot = reports::layerPlotSvg(verification.stats.layerStates);
    return htmlOf(svg() + plot, text());
  }
};

py::object counterexampleObject(const VerifyResult& r) {
  if (!r.verification.counterexample) return py::none();
  const verifier::Counterexample& c = *r.verification.counterexample;
  py::list violations;
  for (const auto& v : c.violations) {
    py::dict d;
    d["kind"] = std::string(verifier::toString(v.kind));
    d["cells"] = cellList(v.cells);
    violations.append(d);
  }
  const py::object ns = py::module_::import("types").attr("SimpleNamespace");
  return ns(py::arg("violation") = std::string(verifier::toString(c.kind)),
            py::arg("trace") = cellList(c.trace), py::arg("structure") = cellList(c.structure),
            py::arg("cells") = c.violations.empty() ? py::list() : cellList(c.cells()),
            py::arg("violations") = violations);
}

// verify(all_markers=True): every design cell as the marker.
struct AllMarkersResult {
  Shape shape;
  std::string rules;
  std::string variant;
  bool exploreAll = false;
  std::vector<reports::MarkerRun> runs;
  nlohmann::json document() const {
    nlohmann::json doc = reports::allMarkersJson(rules, runs, exploreAll, variant);
    reports::addDesignFields(doc, shape.file, shape.map.size());
    return doc;
  }
  std::string text() const {
    return reports::allMarkersText(shape.file, rules, runs, exploreAll, variant);
  }
  // The first failing marker's counterexample, as the document's "counterexample" is.
  std::string svg() const {
    for (const auto& run : runs)
      if (run.result && run.result->counterexample &&
          !run.result->counterexample->violations.empty())
        return reports::counterexampleSvg(run.design, *run.result->counterexample);
    return reports::designSvg(shape.map, {});
  }
};

std::string byteSize(py::object value) {
  if (value.is_none()) return "";
  // As typed: "-1" and "2.5e30" are refused by parseByteSize with the command's message.
  if (py::isinstance<py::str>(value)) return py::cast<std::string>(value);
  return argumentText(value);
}

py::object verify(const Shape& shapeIn, const std::string& rulesName,
                  std::optional<std::string> variantIn, std::optional<std::string> marker,
                  py::object maxStatesArg, py::object maxMemory, py::object timeLimitArg,
                  py::object threadsArg, const std::string& engine, bool exploreAll, bool symmetry,
                  std::optional<std::string> certificate, bool allMarkers) {
  const std::string variantAsked = variantIn.value_or("");
  const std::string maxMemoryText = byteSize(maxMemory);
  const std::string certificatePath = certificate.value_or("");
  const std::uint64_t maxStates =
      countArgument(maxStatesArg, "--max-states", 0, service::maxOf<std::uint64_t>());
  const double timeLimit = secondsArgument(timeLimitArg, "--time-limit");
  const auto threads =
      static_cast<unsigned>(countArgument(threadsArg, "--threads", 0, service::kMaxThreads));
  if (symmetry && (engine == "induction" || engine == "pdr" || !certificatePath.empty()))
    throw InputError("--symmetry", 0, 0,
                     "reduces the explicit search; it cannot be combined with engine induction "
                     "or pdr, nor with a certificate");
  auto result = std::make_shared<VerifyResult>();
  result->shape = shapeIn;
  ShapeMap& design = result->shape.map;
  const std::string& file = result->shape.file;
  if (allMarkers && marker)
    throw InputError("--marker", 0, 0, "cannot be combined with --all-markers");
  // Before the engine is chosen: whether a circuit takes the design can depend on the marker.
  if (marker) {
    design = service::relocateMarker(file, design, *marker);
    result->marker = *marker;
  }
  const bool symbolic =
      service::wantsSymbolic(engine, certificatePath, design, rulesName, variantAsked, allMarkers,
                             maxStates != 0 || exploreAll || symmetry);
  if (!symbolic)
    service::checkCellLimit(file, design, verifier::kMaxVerifierCells, "the explicit verifier");
  const verifier::RuleSetInfo& info = service::ruleSetByName(rulesName, variantAsked);
  result->variant = service::variantInForce(info, variantAsked);
  result->exploreAll = exploreAll;
  if (symbolic) {
    service::SymbolicRequest request{file,   &design,         &info,     variantAsked,
                                     engine, certificatePath, timeLimit, true};
    request.maxMemory = maxMemoryText;
    request.marker = marker.value_or("");
    // The engine's rounds go to the "cairn" logger, not to the interpreter's stderr.
    request.log = [](const std::string& line) {
      py::gil_scoped_acquire gil;
      py::module_::import("logging").attr("getLogger")("cairn").attr("info")(line);
    };
    const bool interrupted =
        runInterruptibly([&] { result->symbolic = service::symbolicVerify(request); });
    result->verification = result->symbolic->verification;
    // Explicit (or the directed) search answered first under auto: its counts, reported as
    // that search's.
    if (result->symbolic->explicitAnswered) {
      result->directed = std::move(result->symbolic->directed);
      result->symbolic.reset();
    }
    return finish(result, interrupted);
  }
  verifier::SearchOptions search;
  search.exploreAll = exploreAll;
  search.maxStates = maxStates;
  search.maxMemoryBytes = service::memoryLimit(maxMemoryText);
  search.timeLimitSeconds = timeLimit;
  search.threads = service::searchThreads(threads);
  if (allMarkers) {
    auto all = std::make_shared<AllMarkersResult>();
    all->shape = result->shape;
    all->rules = info.name;
    all->variant = result->variant;
    all->exploreAll = exploreAll;
    const bool interrupted = runInterruptibly([&] {
      all->runs = service::exploreAllMarkers(design, info, variantAsked, search, file, symmetry);
    });
    return finish(all, interrupted);
  }
  const auto rules = service::makeRuleSet(info, design, file, variantAsked);
  const bool interrupted = runInterruptibly([&] {
    result->verification =
        service::exploreDesign(design, *rules, info, variantAsked, search, file, symmetry);
  });
  return finish(result, interrupted);
}

// verify_robots(): the robot step machines (SPEC §5), the request of `verify --robots`.
struct RobotVerifyResult {
  Shape shape;                                    // with the marker where the run had it
  std::optional<service::RobotVerifyRun> answer;  // set once the run returned
  nlohmann::json document() const {
    const service::RobotVerifyRun& run = *answer;
    nlohmann::json doc = reports::robotVerificationJson(run.verification, *run.swarm, run.instead);
    reports::addDesignFields(doc, shape.file, shape.map.size());
    return doc;
  }
  std::string text() const {
    return reports::robotVerificationText(shape.file, shape.map, answer->verification,
                                          answer->instead);
  }
  // A counterexample's violating state, else the design.
  std::string svg() const {
    const service::RobotVerifyRun& run = *answer;
    if (run.verification.counterexample)
      return reports::swarmSvg(run.swarm->view(run.verification.counterexample->state));
    return reports::designSvg(shape.map, {});
  }
};

// `robots`: a count, or "any" (the abstraction for every count, planner/AnyRobotsSearch.h).
py::object verifyRobots(const Shape& shapeIn, py::object robotsArg, const std::string& algorithm,
                        std::optional<std::string> marker, const std::string& collisions,
                        bool dropOnRobot, const std::string& ties, bool alg2Literal,
                        bool abstractMemory, bool symmetry, py::object maxStatesArg,
                        py::object maxMemory, py::object timeLimitArg, py::object threadsArg) {
  service::RobotVerifyRequest request;
  request.file = shapeIn.file;
  request.anyRobots =
      py::isinstance<py::str>(robotsArg) && py::cast<std::string>(robotsArg) == "any";
  // The range of the command's --robots (tools/CmdVerify.cpp).
  request.robots =
      request.anyRobots ? 1 : static_cast<int>(countArgument(robotsArg, "--robots", 1, 64));
  request.algorithm = algorithm;
  request.collisions = collisions;
  request.dropOnRobot = dropOnRobot;
  request.ties = ties;
  request.alg2Literal = alg2Literal;
  request.abstractMemory = abstractMemory;
  request.symmetry = symmetry;
  request.maxStates =
      countArgument(maxStatesArg, "--max-states", 0, service::maxOf<std::uint64_t>());
  request.maxMemory = byteSize(maxMemory);
  request.timeLimit = secondsArgument(timeLimitArg, "--time-limit");
  request.threads =
      static_cast<unsigned>(countArgument(threadsArg, "--threads", 0, service::kMaxThreads));
  // As the command does: the options are checked before the design is used.
  service::checkRobotRequest(request);
  service::checkCellLimit(shapeIn.file, shapeIn.map, verifier::kMaxVerifierCells,
                          "robot-level verification");
  auto result = std::make_shared<RobotVerifyResult>();
  result->shape = shapeIn;
  if (marker) result->shape.map = service::relocateMarker(shapeIn.file, shapeIn.map, *marker);
  const bool interrupted = runInterruptibly(
      [&] { result->answer.emplace(service::robotVerify(request, result->shape.map)); });
  return finish(result, interrupted);
}

struct ReplayResult {
  Shape shape;
  std::string rules;
  std::vector<Cell> trace;
  verifier::ReplayResult replay;
  nlohmann::json document() const {
    nlohmann::json doc = reports::replayJson(rules, replay);
    reports::addDesignFields(doc, shape.file, shape.map.size());
    return doc;
  }
  std::string text() const { return reports::replayText(shape.file, rules, shape.map, replay); }
  // The final structure as a counterexample is drawn when it violates a property; else the
  // design.
  std::string svg() const {
    if (replay.violations.empty()) return reports::designSvg(shape.map, {});
    verifier::Counterexample c;
    c.kind = replay.violations.front().kind;
    c.violations = replay.violations;
    for (const auto& step : replay.steps)
      if (step.allowed) c.trace.push_back(step.cell);
    c.structure = replay.structure;
    return reports::counterexampleSvg(shape.map, c);
  }
};

std::string traceText(py::object trace) {
  if (py::isinstance<py::str>(trace)) return py::cast<std::string>(trace);
  std::string joined;
  for (py::handle item : trace) {
    const auto [x, y] = pairOf(item, "each trace step", "--trace");
    joined += (joined.empty() ? "" : " ") + std::to_string(x) + "," + std::to_string(y);
  }
  return joined;
}

std::shared_ptr<ReplayResult> replay(const Shape& shape, py::object trace,
                                     const std::string& rulesName,
                                     std::optional<std::string> variant,
                                     std::optional<std::string> marker) {
  auto result = std::make_shared<ReplayResult>();
  result->shape = shape;
  if (marker) result->shape.map = service::relocateMarker(shape.file, shape.map, *marker);
  const verifier::RuleSetInfo& info = service::ruleSetByName(rulesName, variant.value_or(""));
  result->rules = info.name;
  try {
    result->trace = verifier::parseTrace(traceText(trace));
  } catch (const std::invalid_argument& e) {
    throw InputError("--trace", 0, 0, e.what());
  }
  const auto rules =
      service::makeRuleSet(info, result->shape.map, shape.file, variant.value_or(""));
  try {
    result->replay = verifier::replay(result->shape.map, *rules, result->trace);
  } catch (const std::invalid_argument& e) {
    throw InputError("--trace", 0, 0, e.what());
  } catch (const std::length_error& e) {
    throw InputError(shape.file, 0, 0, e.what());
  }
  return result;
}

// ---- simulate --------------------------------------------------------------------------------

struct SimulateResult {
  Shape shape;
  reports::SimulationSummary summary;
  std::string finalPicture;  // the first run's end, reports/SwarmSvg.h
  nlohmann::json document() const { return reports::simulationJson(summary); }
  std::string text() const { return reports::simulationText(summary); }
  std::string svg() const {
    return finalPicture.empty() ? reports::designSvg(shape.map, {}) : finalPicture;
  }
};

py::object simulate(const Shape& shape, const std::string& algorithmName, py::object robotsArg,
                    py::object runsArg, py::object seedArg, const std::string& collisions,
                    bool dropOnRobot, bool alg2Literal, py::object maxTicksArg,
                    py::object travelTicksArg, bool force, py::object miscountRateArg,
                    py::object dropRateArg, py::object robotLossArg, py::object robotLossTickArg,
                    const std::string& ties) {
  // The ranges of the command's options (tools/CmdSimulate.cpp).
  const double miscountRate = rangeArgument(miscountRateArg, "--miscount-rate", 0, 1, false);
  const double dropRate = rangeArgument(dropRateArg, "--drop-rate", 0, 1, false);
  const auto robots = static_cast<int>(countArgument(robotsArg, "--robots", 1, 10000));
  const auto runs = static_cast<int>(countArgument(runsArg, "--runs", 1, 1000000));
  const std::uint64_t seed = countArgument(seedArg, "--seed", 0, service::maxOf<std::uint64_t>());
  const std::uint64_t maxTicks = countArgument(maxTicksArg, "--max-ticks", 0, service::kMaxTicks);
  const auto travelTicks =
      static_cast<int>(countArgument(travelTicksArg, "--travel-ticks", 1, 60000));
  const auto robotLoss =
      static_cast<int>(countArgument(robotLossArg, "--robot-loss", 0, service::maxOf<int>()));
  const std::uint64_t robotLossTick =
      countArgument(robotLossTickArg, "--robot-loss", 0, service::maxOf<std::uint64_t>());
  const planner::RobotAlgorithmInfo& algorithm = service::robotAlgorithmByName(algorithmName);
  geometry::ValidationOptions vo;
  vo.algorithm = algorithm.markerRules;
  auto validation = std::make_shared<ValidationResult>(
      ValidationResult{shape, geometry::validate(shape.map, vo)});
  if (!validation->report.valid && !force)
    raiseWith(designErrorType,
          shape.file + " is not a valid design for Alg " + algorithmName +
              "; nothing simulated (force=True simulates it anyway); see .validation",
          {{"validation", py::cast(validation)}});
  planner::SimulationOptions so;
  so.algorithm = algorithm.markerRules;
  so.algorithmInfo = &algorithm;
  so.robots = robots;
  so.collisions = service::collisionsFor(algorithm, collisions, dropOnRobot, ties);
  so.alg2Literal = alg2Literal;
  so.travelTicks = travelTicks;
  so.maxTicks = maxTicks;
  so.faults.miscountRate = miscountRate;
  so.faults.dropRate = dropRate;
  so.faults.robotLoss = robotLoss;
  so.faults.robotLossTick = robotLossTick;
  so.seed = seed;
  auto result = std::make_shared<SimulateResult>();
  result->shape = shape;
  std::vector<planner::RunResult> results;
  const bool interrupted = runInterruptibly([&] {
    results = planner::simulateRuns(shape.map, so, runs, [&](int i, planner::SimulationOptions& run) {
      if (i != 0) {
        run.snapshot = nullptr;
        return;
      }
      // Only the end of the first run is drawn: "every" that many ticks is never reached.
      run.snapshotEvery = UINT64_MAX;
      run.snapshot = [&](const planner::SwarmView& v) { result->finalPicture = reports::swarmSvg(v); };
    });
  });
  result->summary =
      reports::summarizeRuns(shape.file, algorithmName, so, std::move(results), interrupted);
  return finish(result, interrupted);
}

// ---- plan ------------------------------------------------------------------------------------

struct PlanResult {
  Shape shape;
  std::string rules;
  planner::BuildPlan plan;
  bool interrupted = false;
  nlohmann::json document() const {
    if (interrupted) return reports::interruptedPlanJson(shape.file, rules, plan.drops.size());
    nlohmann::json doc = reports::planJson(plan, nullptr);
    reports::addDesignFields(doc, shape.file, shape.map.size());
    return doc;
  }
  std::string text() const { return reports::planText(shape.file, shape.map, plan); }
  std::string svg() const { return reports::planSvg(shape.map, plan); }
};

py::object plan(const Shape& shape, const std::string& rulesName, py::object robotsArg,
                std::optional<std::string> variant, std::optional<std::string> marker,
                py::object seedArg, py::object maxStatesArg, py::object dropTimeBudgetArg,
                std::optional<std::string> robotFile) {
  // The ranges of the command's options (tools/CmdPlan.cpp).
  const auto robots =
      static_cast<unsigned>(countArgument(robotsArg, "--robots", 1, service::kMaxPlanRobots));
  const auto seed =
      static_cast<unsigned>(countArgument(seedArg, "--seed", 0, service::maxOf<unsigned>()));
  const std::uint64_t maxStates =
      countArgument(maxStatesArg, "--max-states", 0, service::maxOf<std::uint64_t>());
  const double dropTimeBudget =
      rangeArgument(dropTimeBudgetArg, "--drop-time-budget", 0, 3600, true);
  auto result = std::make_shared<PlanResult>();
  result->shape = shape;
  ShapeMap& design = result->shape.map;
  service::checkCellLimit(shape.file, design, verifier::kMaxVerifierCells, "plan");
  if (marker) design = service::relocateMarker(shape.file, design, *marker);
  const planner::RobotModel robot =
      robotFile ? service::robotModel(*robotFile) : planner::defaultRobotModel();
  const verifier::RuleSetInfo& info = service::ruleSetByName(rulesName, variant.value_or(""));
  result->rules = info.name;
  const auto rules = service::makeRuleSet(info, design, shape.file, variant.value_or(""));
  planner::BuildPlanOptions options;
  options.schedule.robots = robots;
  options.schedule.maxStates = maxStates;
  options.drops.seed = seed;
  options.drops.timeBudgetSeconds = dropTimeBudget;
  result->interrupted = runInterruptibly([&] {
    try {
      result->plan = planner::planBuild(design, *rules, info.name, robot, options);
    } catch (const std::length_error& e) {
      throw InputError(shape.file, 0, 0, e.what());
    }
  });
  return finish(result, result->interrupted);
}

// ---- sweep -----------------------------------------------------------------------------------

struct SweepResult {
  std::vector<std::string> labels;
  bool holes = false;
  int minCells = 1, maxCells = 1;
  verifier::SweepResult result;
  nlohmann::json document() const {
    return reports::sweepDocument(labels, holes, result, minCells, maxCells);
  }
  std::string text() const {
    const std::string how = reports::sweepStopped(result, minCells);
    return reports::sweepTable(labels, result.state.rows) +
           (how.empty() ? "" : "incomplete: " + how + "\n");
  }
  // The first failure of the first rule set that has one; None when every design holds.
  std::optional<std::string> svg() const {
    for (std::size_t r = 0; r < labels.size(); ++r)
      for (const auto& row : result.state.rows[r])
        if (row.firstFailure) return reports::firstFailureSvg(labels[r], row);
    return std::nullopt;
  }
  std::string html() const { return htmlOf(svg().value_or(""), text()); }
};

py::object sweep(py::object maxCellsArg, py::object rules, py::object minCellsArg, bool holes,
                 std::optional<std::string> variant, py::object threadsArg,
                 py::object timeLimitArg) {
  // The ranges of the command's options (tools/CmdSweep.cpp); sweepRequest checks the rest.
  const auto maxCells =
      static_cast<int>(countArgument(maxCellsArg, "--max-cells", 1, geometry::kMaxPolyominoCells));
  const auto minCells =
      static_cast<int>(countArgument(minCellsArg, "--min-cells", 1, geometry::kMaxPolyominoCells));
  const auto threads =
      static_cast<unsigned>(countArgument(threadsArg, "--threads", 0, service::kMaxThreads));
  const double timeLimit = secondsArgument(timeLimitArg, "--time-limit");
  std::vector<std::string> names;
  if (py::isinstance<py::str>(rules))
    names.push_back(py::cast<std::string>(rules));
  else
    names = py::cast<std::vector<std::string>>(rules);
  service::SweepRequest request = service::sweepRequest(
      minCells, maxCells, names, variant.value_or(""), holes, threads, timeLimit);
  auto result = std::make_shared<SweepResult>();
  result->labels = request.labels;
  result->holes = holes;
  result->minCells = minCells;
  result->maxCells = maxCells;
  const bool interrupted = runInterruptibly([&] {
    try {
      result->result = verifier::runSweep(request.options);
    } catch (const std::invalid_argument& e) {
      throw InputError("--rules", 0, 0, e.what());
    }
  });
  return finish(result, interrupted);
}

// Every result class: to_dict(), the text report as str(), and the notebook pictures.
template <class Result>
py::class_<Result, std::shared_ptr<Result>> resultClass(py::module_& m, const char* name,
                                                        const char* doc) {
  return py::class_<Result, std::shared_ptr<Result>>(m, name, doc)
      .def("to_dict", [](const Result& r) { return toPython(r.document()); },
           "The command's --json document, as a dict")
      .def("__str__", &Result::text)
      .def("_repr_svg_", &Result::svg)
      .def("_repr_html_", [](const Result& r) {
        if constexpr (requires { r.html(); })
          return r.html();
        else
          return htmlOf(r.svg(), r.text());
      });
}

std::string verdictOf(const verifier::Verification& v) {
  return std::string(verifier::toString(v.verdict));
}

py::object limitOf(const verifier::Verification& v) {
  if (v.stats.limit == verifier::Limit::None) return py::none();
  return py::str(std::string(verifier::limitName(v.stats.limit)));
}

}  // namespace
}  // namespace cairn::python

PYBIND11_MODULE(_cairn, m) {
  using namespace cairn;
  using namespace cairn::python;
  m.doc() = "cairn's verifier, simulator and planner (the functions behind the cairn command)";
  m.attr("__version__") = CAIRN_VERSION;

  inputErrorType = PyErr_NewExceptionWithDoc(
      "cairn.InputError",
      "Malformed input: .file, .line and .column (1-based; None: the whole file or an option) "
      "and .message, as the CLI reports them with exit code 2.",
      PyExc_ValueError, nullptr);
  designErrorType = PyErr_NewExceptionWithDoc(
      "cairn.DesignError",
      "The design is not valid for what was asked (simulate without force=True); .validation "
      "holds the validation result.",
      PyExc_ValueError, nullptr);
  interruptedType = PyErr_NewExceptionWithDoc(
      "cairn.Interrupted",
      "Ctrl-C stopped a run: it ended as incomplete (limit 'interrupted'); .result holds it.",
      PyExc_KeyboardInterrupt, nullptr);
  m.attr("InputError") = py::handle(inputErrorType);
  m.attr("DesignError") = py::handle(designErrorType);
  m.attr("Interrupted") = py::handle(interruptedType);
  py::register_exception_translator([](std::exception_ptr p) {
    const auto raise = [](const InputError& e) {
      py::object error = py::reinterpret_borrow<py::object>(inputErrorType)(e.what());
      error.attr("file") = e.file();
      // None where the CLI's error document has null: the whole file, or an option.
      error.attr("line") = e.line() > 0 ? py::object(py::int_(e.line())) : py::none();
      error.attr("column") = e.column() > 0 ? py::object(py::int_(e.column())) : py::none();
      error.attr("message") = e.message();
      PyErr_SetObject(inputErrorType, error.ptr());
    };
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      raise(e);
    } catch (const verifier::ThreadStartError& e) {
      // As the command reports it (tools/main.cpp): the thread count is what to change.
      raise(InputError("--threads", 0, 0, e.what()));
    }
  });

  py::class_<Shape>(m, "Shape", "A design (SPEC §1): its cells, marker-relative, and its header")
      .def_static("from_file", &shapeFromFile, py::arg("path"), "Read a .shape file")
      .def_static("from_text", &shapeFromText, py::arg("text"), py::arg("name") = "<text>",
                  "Parse the text of a .shape file; `name` stands for the file in messages")
      .def_static("from_cells", &shapeFromCells, py::arg("cells"), py::arg("marker"),
                  py::arg("name") = "<cells>", py::arg("marker_edge") = "",
                  py::arg("robot_width") = 1.0,
                  "A design from (x, y) cells (x east, y north) with the marker at `marker`, or "
                  "from a 2-D boolean array read as a shape file's grid (row 0 northmost) with "
                  "the marker at index (row, column)")
      .def("to_text", [](const Shape& s) { return geometry::writeShape(s.map); },
           "The design as the text of a .shape file")
      .def_property_readonly("cells", [](const Shape& s) { return cellList(s.map.cells()); },
                             "Marker-relative (x, y), row-major")
      .def_property_readonly("name", [](const Shape& s) { return s.map.name(); })
      .def_property_readonly("file", [](const Shape& s) { return s.file; })
      .def_property_readonly("robot_width", [](const Shape& s) { return s.map.robotWidth(); })
      .def_property_readonly("marker_edge",
                             [](const Shape& s) -> py::object {
                               if (!s.map.markerEdge()) return py::none();
                               return py::str(std::string(geometry::toString(*s.map.markerEdge())));
                             })
      .def("__len__", [](const Shape& s) { return s.map.size(); })
      .def("__eq__", [](const Shape& a, const Shape& b) { return a.map == b.map; })
      .def("__repr__",
           [](const Shape& s) {
             return "<cairn.Shape " + s.file + ": " + std::to_string(s.map.size()) + " cells>";
           })
      .def("_repr_svg_", &shapeSvg);

  resultClass<ValidationResult>(m, "ValidationResult", "What validate() found")
      .def_property_readonly("valid", [](const ValidationResult& r) { return r.report.valid; })
      .def_property_readonly("problems",
                             [](const ValidationResult& r) { return problemList(r.report.problems); })
      .def_property_readonly("warnings",
                             [](const ValidationResult& r) { return problemList(r.report.warnings); });
  m.def("validate", &validate, py::arg("shape"), py::arg("robot_width") = py::none(),
        py::arg("algorithm") = py::none(), py::arg("all_problems") = false,
        "cairn validate: connectivity, holes, narrow concavities, marker placement (for "
        "`algorithm`: 1A, 1B, 1C, 2); robot_width overrides the file's");

  resultClass<VerifyResult>(m, "VerifyResult", "What verify() found")
      .def_property_readonly("verdict", [](const VerifyResult& r) { return verdictOf(r.verification); })
      .def_property_readonly("rules", [](const VerifyResult& r) { return r.verification.rules; })
      // As the JSON document has them: None where a symbolic engine counted no states.
      .def_property_readonly("states",
                             [](const VerifyResult& r) { return toPython(r.document()["states"]); })
      .def_property_readonly(
          "transitions", [](const VerifyResult& r) { return toPython(r.document()["transitions"]); })
      .def_property_readonly("limit", [](const VerifyResult& r) { return limitOf(r.verification); })
      .def_property_readonly("counterexample", &counterexampleObject,
                             "None, or .violation, .trace, .cells, .structure, .violations");
  m.def("verify", &verify, py::arg("shape"), py::arg("rules") = "row",
        py::arg("variant") = py::none(), py::arg("marker") = py::none(),
        py::arg("max_states") = 0, py::arg("max_memory") = py::none(),
        py::arg("time_limit") = 0.0, py::arg("threads") = 0, py::arg("engine") = "auto",
        py::arg("explore_all") = false, py::arg("symmetry") = false,
        py::arg("certificate") = py::none(), py::arg("all_markers") = false,
        "cairn verify: every order of attachment under a rule set; the options are the "
        "command's (max_memory in bytes or as '2G'; 0 means no limit). With all_markers=True, "
        "every design cell as the marker: an AllMarkersResult");

  resultClass<RobotVerifyResult>(m, "RobotVerifyResult", "What verify_robots() found")
      .def_property_readonly(
          "verdict",
          [](const RobotVerifyResult& r) {
            return std::string(verifier::toString(r.answer->verification.verdict));
          })
      .def_property_readonly(
          "rules", [](const RobotVerifyResult& r) { return r.answer->verification.rules; })
      .def_property_readonly(
          "states", [](const RobotVerifyResult& r) { return toPython(r.document()["states"]); })
      .def_property_readonly("limit", [](const RobotVerifyResult& r) -> py::object {
        if (r.answer->verification.limit == verifier::Limit::None) return py::none();
        return py::str(std::string(verifier::limitName(r.answer->verification.limit)));
      });
  m.def("verify_robots", &verifyRobots, py::arg("shape"), py::arg("robots") = 2,
        py::arg("algorithm") = "2", py::arg("marker") = py::none(), py::arg("collisions") = "",
        py::arg("drop_on_robot") = false, py::arg("ties") = "", py::arg("alg2_literal") = false,
        py::arg("abstract_memory") = false, py::arg("symmetry") = false, py::arg("max_states") = 0,
        py::arg("max_memory") = py::none(), py::arg("time_limit") = 0.0, py::arg("threads") = 0,
        "cairn verify --robots: every interleaving of K robots' single steps (robots='any': "
        "for every number of robots); the options are the command's");

  resultClass<AllMarkersResult>(m, "AllMarkersResult", "What verify(all_markers=True) found")
      .def_property_readonly("verdict", [](const AllMarkersResult& r) {
        return std::string(verifier::toString(reports::combinedVerdict(r.runs)));
      })
      .def_property_readonly("markers", [](const AllMarkersResult& r) {
        py::list out;
        for (const auto& run : r.runs)
          out.append(py::make_tuple(py::make_tuple(run.marker.x, run.marker.y),
                                    run.result ? verdictOf(*run.result) : std::string("skipped")));
        return out;
      }, "(marker, verdict) per design cell, the marker in the file's frame");

  resultClass<ReplayResult>(m, "ReplayResult", "What replay() found")
      .def_property_readonly("refused",
                             [](const ReplayResult& r) -> py::object {
                               if (!r.replay.refused) return py::none();
                               return py::int_(*r.replay.refused + 1);
                             },
                             "The 1-based step refused, or None")
      .def_property_readonly("complete", [](const ReplayResult& r) { return r.replay.complete; })
      .def_property_readonly("structure",
                             [](const ReplayResult& r) { return cellList(r.replay.structure); })
      .def_property_readonly("violations", [](const ReplayResult& r) {
        py::list out;
        for (const auto& v : r.replay.violations)
          out.append(py::make_tuple(std::string(verifier::toString(v.kind)), cellList(v.cells)));
        return out;
      });
  m.def("replay", &replay, py::arg("shape"), py::arg("trace"), py::arg("rules") = "row",
        py::arg("variant") = py::none(), py::arg("marker") = py::none(),
        "cairn replay: re-apply a trace (a counterexample's .trace, or the text 'x,y x,y')");

  resultClass<SimulateResult>(m, "SimulateResult", "What simulate() found")
      .def_property_readonly("complete",
                             [](const SimulateResult& r) { return reports::allComplete(r.summary); })
      .def_property_readonly("runs", [](const SimulateResult& r) {
        py::list out;
        for (const auto& run : r.summary.runs) out.append(toPython(reports::runJson(run)));
        return out;
      });
  m.def("simulate", &simulate, py::arg("shape"), py::arg("algorithm") = "2",
        py::arg("robots") = 10, py::arg("runs") = 1, py::arg("seed") = 1,
        py::arg("collisions") = "", py::arg("drop_on_robot") = false,
        py::arg("alg2_literal") = false, py::arg("max_ticks") = 0, py::arg("travel_ticks") = 1,
        py::arg("force") = false, py::arg("miscount_rate") = 0.0, py::arg("drop_rate") = 0.0,
        py::arg("robot_loss") = 0, py::arg("robot_loss_tick") = 0, py::arg("ties") = "",
        "cairn simulate: robots building the design; run r uses seed + r (robot_loss N at "
        "robot_loss_tick is --robot-loss N@TICK; tick 0: when half the blocks are placed)");

  resultClass<PlanResult>(m, "PlanResult", "What plan() found")
      .def_property_readonly("ok", [](const PlanResult& r) { return !r.interrupted && r.plan.ok(); })
      .def_property_readonly("rounds",
                             [](const PlanResult& r) {
                               py::list out;
                               for (const auto& round : r.plan.schedule.rounds)
                                 out.append(cellList(round));
                               return out;
                             })
      .def_property_readonly("interrupted", [](const PlanResult& r) { return r.interrupted; });
  m.def("plan", &plan, py::arg("shape"), py::arg("rules") = "row", py::arg("robots") = 2,
        py::arg("variant") = py::none(), py::arg("marker") = py::none(), py::arg("seed") = 1,
        py::arg("max_states") = 2000000, py::arg("drop_time_budget") = 1.0,
        py::arg("robot") = py::none(),
        "cairn plan: rounds for K robots and an OMPL-planned drop per block");

  resultClass<SweepResult>(m, "SweepResult", "What sweep() found")
      .def_property_readonly("complete", [](const SweepResult& r) {
        return r.result.limit == verifier::Limit::None;
      })
      .def_property_readonly("limit", [](const SweepResult& r) -> py::object {
        if (r.result.limit == verifier::Limit::None) return py::none();
        return py::str(std::string(verifier::limitName(r.result.limit)));
      });
  m.def("sweep", &sweep, py::arg("max_cells"), py::arg("rules") = "row", py::arg("min_cells") = 1,
        py::arg("holes") = false, py::arg("variant") = py::none(), py::arg("threads") = 0,
        py::arg("time_limit") = 0.0,
        "cairn sweep: every free polyomino of min_cells to max_cells cells with every marker "
        "under each rule set (`rules`: a name, 'row,physical', or a list); no --out");
}
