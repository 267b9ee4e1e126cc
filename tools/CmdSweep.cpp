// `cairn sweep --max-cells N [--min-cells M] --rules R[,R...] [--variant 1A|1B|1C] [--holes]
//  [--out DIR [--max-files N]] [--json] [--threads T] [--time-limit SECONDS] [--mpi]`
//
// Verifies rule sets on every free polyomino of M..N cells with the marker at every cell
// (verifier/Sweep.h): one line per rule set and size, or SPEC §4's sweep document with --json
// ({"sweeps": [...]} for several rule sets). Exit 0 when every design is correct for every marker,
// 1 when any has a counterexample, 2 on input errors, 3 when --time-limit or an interruption
// (SIGINT, SIGTERM) stopped it first; it then says how far it got. Progress goes to stderr.
//
// --out DIR keeps, besides the table as CSV (sweep.csv), the failing designs as .shape files
// (DIR/<rules>/<cells>/<index>.shape, its shortest counterexample and `cairn replay` line in
// comments; the first --max-files of each rule set and size, 1000 by default, so that a rule set
// failing on most designs of 14 cells does not leave a million files; 0 writes them all), an SVG of the first failing design of each size (DIR/<rules>/first-failure-<cells>.svg)
// and the state of the sweep (DIR/sweep-state.json, rewritten every few seconds): the same
// command run again continues where an interrupted run stopped, and prints the same table.
//
// --mpi, under mpirun: the designs are handed out to the ranks by rank 0 and their results folded
// there (verifier/SweepDistribution.h), so everything printed and written is what one process
// gives; rank 0 alone prints and writes, every rank returns the same exit code.

#include <algorithm>
#include <array>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "geometry/InputError.h"
#include "geometry/Polyominoes.h"
#include "reports/SweepReport.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "tools/Mpi.h"
#include "tools/OptionChecks.h"
#include "tools/ResumeFile.h"
#include "service/SweepRequest.h"
#include "tools/Terminal.h"
#include "verifier/DistributedSearch.h"
#include "verifier/Interrupt.h"
#include "verifier/RuleSet.h"
#include "verifier/Sweep.h"

namespace cairn::tools {
namespace {

namespace fs = std::filesystem;

// Format 2 added the cairn version and the checksum.
constexpr const char* kStateFormat = "cairn-sweep-state 2";

// FNV-1a of the state without its "checksum" field, as dump() writes it (nlohmann keeps the
// keys sorted and prints every number so that it reads back the same, so the digest of what was
// read equals the digest of what was written).
std::string stateChecksum(nlohmann::json j) {
  j.erase("checksum");
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : j.dump()) h = (h ^ static_cast<std::uint8_t>(c)) * 0x100000001b3ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

struct SweepCliOptions {
  int maxCells = 0;
  int minCells = 1;
  std::vector<std::string> rules;
  std::string variant;
  bool holes = false;
  std::string out;
  bool json = false;
  unsigned threads = 0;
  double timeLimit = 0;
  std::uint64_t maxFiles = kDefaultMaxFiles;
  bool mpi = false;
  static constexpr std::uint64_t kDefaultMaxFiles = 1000;
};

std::string directoryName(const std::string& label) {
  std::string d = label;
  std::replace(d.begin(), d.end(), ':', '-');
  return d;
}

// The sweep state file: the rows per rule set, and what they were computed for.
nlohmann::json stateJson(const std::vector<std::string>& labels, bool holes, std::uint64_t maxFiles,
                         const verifier::SweepState& state,
                         const std::vector<std::vector<verifier::SweepRow>>& keep) {
  nlohmann::json sweeps = nlohmann::json::array();
  for (std::size_t r = 0; r < labels.size(); ++r) {
    std::vector<verifier::SweepRow> rows = r < keep.size() ? keep[r] : std::vector<verifier::SweepRow>{};
    for (const auto& row : state.rows[r]) {
      rows.erase(std::remove_if(rows.begin(), rows.end(),
                                [&](const verifier::SweepRow& x) { return x.cells == row.cells; }),
                 rows.end());
      rows.push_back(row);
    }
    std::sort(rows.begin(), rows.end(),
              [](const verifier::SweepRow& a, const verifier::SweepRow& b) { return a.cells < b.cells; });
    sweeps.push_back(reports::sweepJson(labels[r], holes, rows));
  }
  nlohmann::json j = {{"format", kStateFormat},
                      {"cairn", CAIRN_VERSION},
                      {"rules", labels},
                      {"holes", holes},
                      {"max_files", maxFiles},
                      {"sweeps", sweeps}};
  j["checksum"] = stateChecksum(j);
  return j;
}

// Rows of an earlier run from DIR/sweep-state.json, per rule set; empty when there is none.
// Anything else at that path than the regular file a sweep wrote is an input error: not a
// regular file, empty, not JSON, another format, a checksum that differs, another cairn, a
// state of other rules, another hole class or another --max-files (whose files the counts would
// misdescribe), or rows no sweep can have written (verifier::checkSweepRow).
std::vector<std::vector<verifier::SweepRow>> readState(const std::string& path,
                                                       const std::vector<std::string>& labels,
                                                       bool holes, std::uint64_t maxFiles) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (st.type() == fs::file_type::not_found) return {};
  const std::string text = readResumeFile(path, "a sweep state");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
    if (!j.is_object()) throw InputError(path, 0, 0, "not a cairn sweep state (not a JSON object)");
    const std::string format = j.at("format").get<std::string>();
    if (format == "cairn-sweep-state 1")
      throw InputError(path, 0, 0,
                       "a sweep state of format 1, written by an older cairn (it has no "
                       "checksum); remove it to sweep again, or use another --out directory");
    if (format != kStateFormat)
      throw InputError(path, 0, 0, "not a cairn sweep state (format '" + format + "')");
    if (!j.contains("checksum") || j.at("checksum").get<std::string>() != stateChecksum(j))
      throw InputError(path, 0, 0, "the sweep state is damaged (its checksum differs)");
    const std::string version = j.at("cairn").get<std::string>();
    if (version != CAIRN_VERSION)
      throw InputError(path, 0, 0,
                       "a sweep state of cairn " + version + ", this is cairn " + CAIRN_VERSION +
                           "; remove it to sweep again, or use another --out directory");
    if (j.at("rules").get<std::vector<std::string>>() != labels || j.at("holes").get<bool>() != holes)
      throw InputError(path, 0, 0,
                       "holds a sweep of other rule sets or another hole class (" +
                           j.at("rules").dump() + (j.at("holes").get<bool>() ? ", --holes" : "") +
                           "); use another --out directory or remove it");
    const std::uint64_t earlierCap = j.at("max_files").get<std::uint64_t>();
    if (earlierCap != maxFiles)
      throw InputError(path, 0, 0,
                       "holds a sweep run with --max-files " + std::to_string(earlierCap) +
                           "; continue it with the same --max-files, or use another --out "
                           "directory");
    std::vector<std::vector<verifier::SweepRow>> rows;
    const auto& sweeps = j.at("sweeps");
    if (!sweeps.is_array() || sweeps.size() != labels.size())
      throw InputError(path, 0, 0, "has the wrong number of sweeps");
    for (std::size_t r = 0; r < labels.size(); ++r) {
      const auto& s = sweeps[r];
      if (s.at("rules").get<std::string>() != labels[r] || s.at("holes").get<bool>() != holes)
        throw InputError(path, 0, 0, "its sweep " + std::to_string(r) + " is not of " + labels[r]);
      rows.emplace_back();
      for (const auto& size : s.at("sizes")) {
        rows.back().push_back(reports::sweepRowFromJson(size));
        if (rows.back().size() > 1 && rows.back()[rows.back().size() - 2].cells >= size.at("cells"))
          throw InputError(path, 0, 0, "its sizes are not in ascending order");
        verifier::checkSweepRow(rows.back().back());
      }
      // Sizes are swept in order: only the last one may be under way.
      for (std::size_t i = 0; i + 1 < rows.back().size(); ++i)
        if (!rows.back()[i].complete())
          throw InputError(path, 0, 0,
                           "its row of " + std::to_string(rows.back()[i].cells) +
                               " cells is unfinished but a larger size follows");
    }
    return rows;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    // nlohmann's errors, and checkSweepRow's.
    throw InputError(path, 0, 0, std::string("malformed sweep state: ") + e.what());
  }
}

int runSweep(const SweepCliOptions& o) {
  if (o.mpi && !mpi::available())
    throw InputError("--mpi", 0, 0,
                     "this cairn was built without MPI (configure with -DCAIRN_MPI=ON, Debian "
                     "packages openmpi-bin and libopenmpi-dev)");
  if (o.mpi) mpi::requireStarted();
  // Every rank checks the options alike, so a bad one ends every rank with the same error.
  SweepRequest request = sweepRequest(o.minCells, o.maxCells, o.rules, o.variant, o.holes,
                                      o.threads, o.timeLimit);
  verifier::SweepOptions& options = request.options;
  const std::vector<std::string>& labels = request.labels;
  verifier::Communicator* comm = o.mpi ? &mpi::world() : nullptr;
  // Rank 0 alone reads and writes --out, prints and shows progress.
  const bool leader = comm == nullptr || comm->rank() == 0;
  options.comm = comm;

  // --out: the directory, the earlier state, the failing designs as they are found.
  std::vector<std::vector<verifier::SweepRow>> earlier;
  verifier::SweepState resume;
  std::map<std::pair<std::size_t, int>, std::uint64_t> failingSeen;
  const std::string statePath = o.out.empty() ? "" : (fs::path(o.out) / "sweep-state.json").string();
  std::optional<InputError> outFailed;
  if (!o.out.empty() && leader) {
    try {
      std::error_code ec;
      fs::create_directories(o.out, ec);
      if (ec || !fs::is_directory(o.out))
        throw InputError(o.out, 0, 0, "cannot create the --out directory: " + ec.message());
      earlier = readState(statePath, labels, o.holes, o.maxFiles);
      if (!earlier.empty()) resume.rows = earlier;
      // Failing designs seen per rule set and size, those of the run resumed included, so that
      // the files kept are the first --max-files in enumeration order whether or not it was
      // interrupted.
      for (std::size_t r = 0; r < labels.size(); ++r)
        if (r < earlier.size())
          for (const auto& row : earlier[r]) failingSeen[{r, row.cells}] = row.failingDesigns;
      options.onFailure = [&](const verifier::SweepFailingDesign& f) {
        if (o.maxFiles != 0 && failingSeen[{f.rules, f.cells}]++ >= o.maxFiles) return;
        const fs::path dir =
            fs::path(o.out) / directoryName(labels[f.rules]) / std::to_string(f.cells);
        fs::create_directories(dir);
        char name[32];
        std::snprintf(name, sizeof name, "%07llu.shape", static_cast<unsigned long long>(f.index));
        const std::string file = (dir / name).string();
        writeOutputFile(file, reports::failingShapeText(options.rules[f.rules], f.cells, f.index,
                                                        f.design, f.buildable, *f.outcome, file));
      };
      options.onCheckpoint = [&](const verifier::SweepState& s) {
        writeOutputFile(statePath,
                        stateJson(labels, o.holes, o.maxFiles, s, earlier).dump(1) + "\n");
      };
    } catch (const InputError& e) {
      outFailed = e;
    }
  }
  // Under MPI the other ranks must not wait for a rank 0 that gave up on --out.
  std::array<std::uint64_t, 1> failedAnywhere = {outFailed ? 1u : 0u};
  if (comm != nullptr) comm->max(failedAnywhere);
  if (outFailed) throw *outFailed;
  if (failedAnywhere[0] != 0) throw verifier::PeerFailure("rank 0 cannot use --out");
  auto line = std::make_shared<ProgressLine>("sweep");
  options.progress = [line](const verifier::SweepProgress& p) {
    if (!line->due()) return;
    const double fraction =
        p.total ? static_cast<double>(p.done) / static_cast<double>(p.total) : 1.0;
    line->show(std::to_string(p.cells) + " cells " + progressBar(fraction, 12) + " " +
               std::to_string(p.done) + " of " + std::to_string(p.total) + " designs, " +
               std::to_string(p.markers) + " markers, " + roughDuration(p.seconds) + "; ~" +
               roughDuration(p.secondsLeftSize) + " left for this size, ~" +
               roughDuration(p.secondsLeftAll) + " for the sweep");
  };
  options.progressInterval = 2;

  if (!leader) options.progress = nullptr;

  // SIGINT and SIGTERM are main()'s (tools/Signals.h) from start to end: a first one stops the
  // sweep between designs, and one that comes after it stopped is no reason to leave the files
  // below half-written (a second one ends the process, removing the file being written).
  verifier::SweepResult result;
  try {
    result = verifier::runSweep(options, earlier.empty() ? nullptr : &resume);
  } catch (const std::invalid_argument& e) {
    if (!leader) throw verifier::PeerFailure(e.what());
    throw InputError(o.out.empty() ? "--rules" : statePath, 0, 0, e.what());
  } catch (const verifier::PeerFailure&) {
    throw;  // rank 0 reports its own failure
  } catch (const InputError&) {
    if (!leader) throw verifier::PeerFailure("rank 0 failed");
    throw;
  } catch (const std::bad_alloc&) {
    // Rank 0 ends the others in order; another rank cannot, and must not leave them waiting.
    if (!leader) mpi::abortAll(kLimit, "out of memory");
    throw;
  } catch (const std::exception& e) {
    if (!leader) mpi::abortAll(kUsage, std::string("internal error: ") + e.what());
    throw;
  }
  const bool stopped = result.limit != verifier::Limit::None;
  bool failed = false;
  for (const auto& rows : result.state.rows)
    for (const auto& row : rows) failed = failed || row.counterexampleTotal() + row.incomplete != 0;
  // Every rank has rank 0's result, hence its exit code; only rank 0 says anything.
  if (!leader) return stopped ? kLimit : failed ? kFails : kHolds;

  line->done();
  if (comm != nullptr) {
    std::string byRank;
    for (const std::uint64_t d : result.distribution.designsByRank)
      byRank += (byRank.empty() ? "" : ", ") + std::to_string(d);
    std::fprintf(stderr,
                 "cairn sweep: %.1f s on %d ranks of %u threads (designs verified by rank: %s)\n",
                 result.seconds, result.distribution.ranks, options.threads, byRank.c_str());
  } else {
    std::fprintf(stderr, "cairn sweep: %.1f s with %u threads\n", result.seconds, options.threads);
  }

  if (!o.out.empty()) {
    writeOutputFile((fs::path(o.out) / "sweep.csv").string(),
                        reports::sweepCsv(labels, result.state.rows, o.maxFiles));
    for (std::size_t r = 0; r < labels.size(); ++r)
      for (const auto& row : result.state.rows[r]) {
        if (!row.firstFailure) continue;
        const fs::path dir = fs::path(o.out) / directoryName(labels[r]);
        fs::create_directories(dir);
        writeOutputFile(
            (dir / ("first-failure-" + std::to_string(row.cells) + ".svg")).string(),
            reports::firstFailureSvg(labels[r], row));
      }
  }

  const std::string how = reports::sweepStopped(result, o.minCells);
  if (stopped)
    std::cerr << "cairn sweep: " << how
              << (o.out.empty() ? "; with --out DIR a second run continues from there\n"
                                : "; run the same command again to continue\n");

  // The designs --max-files left unwritten, per rule set and size.
  std::string unwritten;
  if (!o.out.empty())
    for (std::size_t r = 0; r < labels.size(); ++r)
      for (const auto& row : result.state.rows[r]) {
        const std::uint64_t written = reports::failingFilesWritten(row, o.maxFiles);
        if (written == row.failingDesigns) continue;
        unwritten += "--out: " + labels[r] + ", " + std::to_string(row.cells) + " cells: " +
                     std::to_string(written) + " of " + std::to_string(row.failingDesigns) +
                     " failing designs written (--max-files " + std::to_string(o.maxFiles) +
                     "), " + std::to_string(row.failingDesigns - written) +
                     " not written; --max-files 0 writes every one\n";
      }
  std::cerr << unwritten;
  // Under --out, each size of the JSON says how many failing designs have files.
  const auto addFileCounts = [&](nlohmann::json& sweep, std::size_t r) {
    if (o.out.empty()) return;
    for (auto& size : sweep["sizes"])
      for (const auto& row : result.state.rows[r])
        if (row.cells == size["cells"].get<int>()) {
          const std::uint64_t written = reports::failingFilesWritten(row, o.maxFiles);
          size["files_written"] = written;
          size["files_not_written"] = row.failingDesigns - written;
        }
  };

  if (o.json) {
    nlohmann::json doc = reports::sweepDocument(labels, o.holes, result, o.minCells, o.maxCells);
    for (std::size_t r = 0; r < labels.size(); ++r)
      addFileCounts(labels.size() == 1 ? doc : doc["sweeps"][r], r);
    if (!o.out.empty()) doc["max_files"] = o.maxFiles;
    if (comm != nullptr) doc["mpi"] = reports::sweepDistributionJson(result.distribution);
    printJson(doc);
  } else {
    printText(reports::sweepTable(labels, result.state.rows) + unwritten +
              (stopped ? "incomplete: " + how + "\n" : std::string()));
  }
  return stopped ? kLimit : failed ? kFails : kHolds;
}

const CommandRegistration registration(25, [](CLI::App& app) -> std::function<int()> {
  auto o = std::make_shared<SweepCliOptions>();
  auto* sub = app.add_subcommand(
      "sweep",
      "Verify rule sets on every free polyomino of up to N cells (each class under rotation and "
      "reflection once, hole-free unless --holes), with the marker at every cell, counting "
      "markers that are images of each other under the design's symmetries once. Exit 0 all "
      "correct, 1 some counterexample, 2 input error, 3 stopped by --time-limit or an "
      "interruption (re-run with the same --out to continue).");
  sub->add_option("--max-cells", o->maxCells, "largest design size, in cells")
      ->required()
      ->check(wholeNumber(1, geometry::kMaxPolyominoCells));
  sub->add_option("--min-cells", o->minCells, "smallest design size (default 1)")
      ->check(wholeNumber(1, geometry::kMaxPolyominoCells));
  sub->add_option("--rules", o->rules,
                  "rule sets, comma-separated (see `cairn rules`); alg1 takes a variant as "
                  "alg1:1A, alg1:1B or alg1:1C")
      ->required()
      ->expected(1, 64);
  sub->add_option("--variant,--algorithm", o->variant,
                  "Alg 1 variant for a plain `alg1` in --rules: 1A (every free face of the marker "
                  "tried as its marker-edge), 1B (default) or 1C");
  sub->add_flag("--holes", o->holes,
                "sweep the polyominoes with holes instead (A000105 - A000104 of them)");
  sub->add_option("--out", o->out,
                  "directory for the failing designs (.shape), sweep.csv, SVGs and the state a "
                  "second run resumes from");
  sub->add_option("--max-files", o->maxFiles,
                  "with --out: write at most N failing designs as .shape files per rule set and "
                  "size, the first in enumeration order (default 1000; 0: every one); the table, "
                  "the JSON and stderr say how many were not written")
      ->check(wholeNumber(0, maxOf<std::uint64_t>()));
  sub->add_flag("--json", o->json, "print one JSON document (SPEC §4's sweep document)");
  sub->add_option("--threads", o->threads,
                  "threads (default: 2, or fewer cores); per rank with --mpi")
      ->check(wholeNumber(0, kMaxThreads));
  sub->add_option("--time-limit", o->timeLimit,
                  "stop after SECONDS of this run (exit 3); with --out, run again to continue")
      ->check(seconds());
  sub->add_flag("--mpi", o->mpi,
                "under mpirun: rank 0 hands the designs out to the ranks as they ask for them and "
                "folds their results in enumeration order, so the output is the single-process "
                "one; rank 0 alone prints and writes --out (without mpirun: one process)");
  return [o] { return runSweep(*o); };
});

}  // namespace
}  // namespace cairn::tools
