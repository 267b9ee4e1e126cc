#pragma once
// What every subcommand does besides its own work: the warnings on stderr, the one JSON document
// or text on stdout. What a command asks of cairn besides parsing its options (designs, names,
// the engines' runs, files) is the service layer's (service/), which the Python module calls too;
// the commands call its functions by their plain names.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "geometry/Algorithm.h"
#include "geometry/ShapeMap.h"
#include "service/DesignInput.h"
#include "service/ExplicitVerify.h"
#include "service/Lookups.h"
#include "service/OutputFile.h"

namespace cairn::tools {

using namespace cairn::service;

// Commands that work on any design that parses (SPEC §3) warn on stderr when it fails validation
// (for `algorithm`, when given; with `robotWidth` instead of the file's): "cairn: warning: F is
// not a valid design (hole; see `cairn validate`); <doing> it anyway".
void warnIfInvalid(const std::string& file, const geometry::ShapeMap& design, const char* doing,
                   std::optional<geometry::Algorithm> algorithm = std::nullopt,
                   std::optional<double> robotWidth = std::nullopt);

// --ties' help, shared by simulate and verify.
inline constexpr const char* kTiesHelp =
    "who attaches when robots that share a site all want it, and which of two Alg 2 robots "
    "whose row-lock requests for one run are both out: lowest-id (the default; the others "
    "back off or are refused) or first (whoever acts first; robot ids then play no part, so "
    "verify --robots --symmetry applies to 1B and 2)";

// Prints `doc` as the single JSON document on stdout (SPEC §4: nothing else goes there).
void printJson(const nlohmann::json& doc);

// The process's peak resident set so far, in bytes.
std::uint64_t peakRssBytes();

// How a command's one answer goes out (SPEC §4), the same for every command: under --json the
// document, with "file" and "cells" when `file` is set and, with --resources, "peak_rss_bytes"
// added to its "resources"; otherwise the text. Either way on stdout, and only one of the two is
// rendered.
struct Answer {
  bool json = false;
  std::string file;        // empty: no "file"/"cells" fields
  std::size_t cells = 0;
  bool resources = false;  // --resources
};
void emit(const Answer& answer, const std::function<nlohmann::json()>& document,
          const std::function<std::string()>& text);

}  // namespace cairn::tools
