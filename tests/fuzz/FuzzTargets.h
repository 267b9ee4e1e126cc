#pragma once
// The entry functions shared by the libFuzzer binaries (LibFuzzerEntry.cpp) and the regression
// driver (RegressionMain.cpp), so that a file the fuzzer found runs through exactly the same code
// in an ordinary build.
//
// Contract of every target: the documented failures of the code under test (cairn::InputError
// for malformed files, std::invalid_argument and std::length_error where the header says so) are
// caught and count as a correct answer; every other exception escapes, and a broken invariant of
// the result throws cairn::fuzz::Finding. Either is a finding: libFuzzer reports the uncaught
// exception (std::terminate -> abort), the regression driver reports it and fails.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cairn::fuzz {

// A result that contradicts what the code under test promises (not an input error).
class Finding : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// Parses the bytes as a .shape file; what parses is validated (under the marker rules of 1A and
// of 1B) and written back, which must parse to the same design.
void shapeTarget(std::string_view bytes);

// Parses the bytes as a trace and replays it on small built-in designs under every rule set.
void replayTarget(std::string_view bytes);

// Parses the bytes as a robot model JSON file (`cairn plan --robot FILE.json`); what parses must
// survive the JSON round trip unchanged.
void robotTarget(std::string_view bytes);

// Parses the bytes as a certificate (`cairn check-certificate`) for one of two small built-in
// designs (the one whose hash the text names; the first otherwise), with cells on every side of
// the marker. What parses must be written back to the same invariant; what its rule set has a
// circuit for is checked, and a certificate that holds must contain every reachable state and
// be for a rule set that explicit search finds correct there.
void certificateTarget(std::string_view bytes);

// Resumes the bytes as a checkpoint (`verify --resume`) of small built-in runs, as they are and
// with their checksum recomputed (so that crafted contents reach the checks past it): a refusal
// (verifier::CheckpointMismatch) is the documented answer; what is accepted must resume to a
// consistent result whose counterexample replays to its violation.
void checkpointTarget(std::string_view bytes);

// The runs the checkpoint target resumes: each checkpoint names one of them in its fingerprint.
// The seeds in corpus/checkpoint/ are real checkpoints of these runs (make-checkpoint-seeds.sh).
struct CheckpointRun {
  const char* fingerprint;  // the whole fingerprint a checkpoint of the run carries
  const char* shape;        // the design, as .shape text
  const char* rules;
  bool exploreAll;
};
const std::vector<CheckpointRun>& checkpointRuns();

struct Target {
  const char* name;  // also the folder of its corpus and regressions
  void (*run)(std::string_view bytes);
};

// shape, replay, robot, certificate, checkpoint.
const std::vector<Target>& targets();
// nullptr when unknown.
const Target* findTarget(std::string_view name);

}  // namespace cairn::fuzz
