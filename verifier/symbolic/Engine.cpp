#include "verifier/symbolic/Engine.h"

#include <cadical.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <mutex>
#include <new>
#include <regex>
#include <stdexcept>
#include <thread>

#include "verifier/ChildProcesses.h"
#include "verifier/DesignMasks.h"
#include "verifier/Interrupt.h"
#include "verifier/MemoryBudget.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Disposal.h"
#include "verifier/symbolic/Induction.h"
#include "verifier/symbolic/SiteSplit.h"

extern char** environ;

namespace cairn::verifier::symbolic {

namespace {

// A deadline that also gives up when the other half of a portfolio has answered.
class Cancellable : public CaDiCaL::Terminator {
 public:
  Cancellable(Deadline& d, const std::atomic<bool>* cancel) : d_(d), cancel_(cancel) {}
  bool terminate() override { return d_.expired() || (cancel_ && cancel_->load()); }

 private:
  Deadline& d_;
  const std::atomic<bool>* cancel_;
};

// The limit that ended a SAT call (a solve() that returns 0 was stopped by its terminator).
Limit limitOf(const Deadline& deadline) {
  if (deadline.limit() != Limit::None) return deadline.limit();
  return interruptRequested() ? Limit::Interrupted : Limit::Time;
}

std::string mebibytes(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f MiB", static_cast<double>(bytes) / 1048576.0);
  return text;
}

}  // namespace

bool autoChoosesExplicit(const geometry::ShapeMap& design, const std::string& rules) {
  // The same size rule for every rule set with a circuit, alg1 included.
  return !circuitSupports(rules.substr(0, rules.find(':'))) ||
         design.size() <= kAutoExplicitCells || !circuitObstacle(design, rules).empty();
}

std::uint64_t encodingBytesAtLeast(std::size_t cells, std::string_view rules) {
  const RuleSetInfo* info = findRuleSet(rules.substr(0, rules.find(':')));
  const std::uint64_t gatesPerCell = info != nullptr ? info->circuitGatesPerCell : 11;
  return static_cast<std::uint64_t>(cells) * gatesPerCell * (kAigBytesPerGate + kFrameBytesPerGate);
}

std::uint64_t frameBytesAtLeast(std::size_t gates) {
  return static_cast<std::uint64_t>(gates) * kFrameBytesPerGate;
}

namespace {

SymbolicOutcome bmcWithin(const Circuit& circuit, const geometry::ShapeMap& design,
                          Deadline& deadline, std::size_t maxDepth,
                          const std::function<void(const std::string&)>& progress,
                          const std::atomic<bool>* cancel, SymbolicOutcome& out) {
  const Disposable<CaDiCaL::Solver> solverOwner = makeDisposable<CaDiCaL::Solver>();
  CaDiCaL::Solver& solver = *solverOwner;
  Cancellable stop(deadline, cancel);
  solver.connect_terminator(&stop);
  Cnf cnf(solver, &deadline);
  const Aig& aig = circuit.aig;
  // Each frame: room for its variables first (Cnf::reserve), and none that cannot fit.
  const auto makeRoom = [&] {
    const std::uint64_t cap = deadline.memoryLimit();
    if (cap != 0 && residentBytes() + frameBytesAtLeast(aig.gateCount()) > cap)
      throw LimitReached(Limit::Memory);
    cnf.reserve(aig.inputCount() + aig.gateCount() + 1);
  };
  makeRoom();
  std::vector<std::vector<int>> frames{cnf.frame(aig, cnf.initialLatches(aig))};
  for (std::size_t depth = 0;; ++depth) {
    out.frames = depth;
    const std::vector<int>& f = frames.back();
    solver.assume(Cnf::lit(f, circuit.bad));
    const int res = solver.solve();
    if (res == 0) {
      out.limit = cancel && cancel->load() ? Limit::None : limitOf(deadline);
      out.reason = "bounded model checking found no counterexample within " +
                   std::to_string(depth) + " steps";
      return out;
    }
    if (res == 10) {
      out.verdict = Verdict::Counterexample;
      for (std::size_t k = 0; k + 1 < frames.size(); ++k)
        for (std::size_t i = 0; i < design.size(); ++i)
          if (!Cnf::isTrue(solver, Cnf::lit(frames[k], circuit.block[i])) &&
              Cnf::isTrue(solver, Cnf::lit(frames[k + 1], circuit.block[i])))
            out.trace.push_back(design.cells()[i]);
      const auto& last = frames.back();
      if (Cnf::isTrue(solver, Cnf::lit(last, circuit.deadEnd)))
        out.violated.push_back(Property::DeadEnd);
      if (Cnf::isTrue(solver, Cnf::lit(last, circuit.blocked)))
        out.violated.push_back(Property::Blocked);
      if (Cnf::isTrue(solver, Cnf::lit(last, circuit.trapped)))
        out.violated.push_back(Property::Trapped);
      return out;
    }
    if (progress) progress("bmc: no counterexample of " + std::to_string(depth) + " steps");
    if (maxDepth != 0 && depth >= maxDepth) {
      out.reason = "no counterexample within " + std::to_string(depth) + " steps";
      return out;
    }
    // The next frame's latches are this frame's next-state functions.
    std::vector<int> latches(aig.latchCount());
    for (std::size_t l = 0; l < latches.size(); ++l) latches[l] = Cnf::lit(f, aig.latch(l).next);
    makeRoom();
    frames.push_back(cnf.frame(aig, latches));
  }
}

}  // namespace

SymbolicOutcome bmc(const Circuit& circuit, const geometry::ShapeMap& design, Deadline& deadline,
                    std::size_t maxDepth, const std::function<void(const std::string&)>& progress,
                    const std::atomic<bool>* cancel) {
  SymbolicOutcome out;
  out.engine = "bmc";
  try {
    return bmcWithin(circuit, design, deadline, maxDepth, progress, cancel, out);
  } catch (const LimitReached& e) {
    out.limit = e.limit;
  } catch (const std::bad_alloc&) {
    out.limit = Limit::Memory;
  }
  // Stopped while adding the frame after depth `frames`, which had no counterexample.
  out.reason = out.frames ? "bounded model checking found no counterexample within " +
                                std::to_string(*out.frames) + " steps"
                          : "bounded model checking stopped while it built its first frame";
  return out;
}

namespace {

struct AbcAnswer {
  enum class Kind { Proved, Falsified, Unknown } kind = Kind::Unknown;
  std::optional<std::size_t> frames;
  std::string log;
  // ABC ended by a signal that cairn did not send while it had an address-space limit: it
  // crashes when an allocation fails (SIGSEGV), so its share of the memory ran out.
  bool outOfMemory = false;
  std::uint64_t memoryLimit = 0;  // its RLIMIT_AS; 0: none
  int signal = 0;                 // the signal that ended it, 0 when it exited
};

// The executable `name` stands for: itself when it holds a slash, else the first match on PATH;
// "" when there is none. Resolved before fork(), since the child may only call async-signal-safe
// functions (the BMC thread runs beside it).
std::string executableOnPath(const std::string& name) {
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  for (std::size_t from = 0; from <= dirs.size();) {
    std::size_t to = dirs.find(':', from);
    if (to == std::string::npos) to = dirs.size();
    const std::string dir = to > from ? dirs.substr(from, to - from) : ".";
    const std::string candidate = dir + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    from = to + 1;
  }
  return "";
}

// The circuit in a scratch file under $TMPDIR (or /tmp), removed when this goes out of scope and,
// through the registration, by a signal handler that ends cairn at once.
class ScratchCircuit {
 public:
  explicit ScratchCircuit(const Circuit& circuit) {
    const char* tmp = std::getenv("TMPDIR");
    path_ = std::string(tmp && *tmp ? tmp : "/tmp") + "/cairn-pdr-" +
            std::to_string(::getpid()) + "-XXXXXX.aig";
    const int fd = ::mkstemps(path_.data(), 4);
    if (fd < 0) throw std::runtime_error("cannot create a temporary file for ABC in " + path_);
    try {
      registration_.emplace(path_.c_str());
    } catch (...) {
      ::close(fd);
      ::unlink(path_.c_str());
      throw;
    }
    const std::string aig = circuit.aig.toAiger(true, "cairn " + circuit.rules);
    const bool written = ::write(fd, aig.data(), aig.size()) == static_cast<ssize_t>(aig.size());
    ::close(fd);
    if (!written) {
      ::unlink(path_.c_str());
      throw std::runtime_error("cannot write the circuit for ABC to " + path_);
    }
  }
  ~ScratchCircuit() {
    ::unlink(path_.c_str());
    registration_.reset();
  }
  ScratchCircuit(const ScratchCircuit&) = delete;
  ScratchCircuit& operator=(const ScratchCircuit&) = delete;
  const std::string& path() const { return path_; }
  ChildRegistration& registration() { return *registration_; }

 private:
  std::string path_;
  std::optional<ChildRegistration> registration_;
};

// Runs `abc -c "read_aiger F; pdr -T S"` and reads its verdict; kills it when `cancel` is set
// or at any limit of the deadline (Deadline::expired: the time, the memory of this process, an
// interruption), polled every 0.1 s. S is a second past the deadline, so that the deadline, not
// ABC's rounding of it, ends the run. With a memory limit, ABC gets half of what is left of it as
// its address-space limit (RLIMIT_AS, set in the child), and this process's limit is lowered by
// as much, so that the two together stay within it. The child asks the kernel for SIGKILL when
// the thread that started it ends (PR_SET_PDEATHSIG), so not even a crash or SIGKILL of cairn
// leaves ABC running.
AbcAnswer runAbcPdr(const Circuit& circuit, const SymbolicOptions& options, Deadline& deadline,
                    std::atomic<bool>& cancel) {
  const std::string exe = executableOnPath(options.abc);
  if (exe.empty())
    throw std::runtime_error("cannot run ABC ('" + options.abc +
                             "' is not an executable on PATH): install the Debian package "
                             "berkeley-abc");
  ScratchCircuit scratch(circuit);
  const double remaining = deadline.remaining();
  std::string script = "read_aiger " + scratch.path() + "; pdr";
  if (std::isfinite(remaining))
    script += " -T " + std::to_string(std::max(1, static_cast<int>(std::ceil(remaining)) + 1));
  AbcAnswer answer;
  if (const std::uint64_t cap = deadline.memoryLimit(); cap != 0) {
    const std::uint64_t used = residentBytes();
    answer.memoryLimit = std::max<std::uint64_t>(cap > used ? (cap - used) / 2 : 0, 1);
    deadline.setMemoryLimit(cap - std::min(cap - 1, answer.memoryLimit));
  }
  // Lowered from cairn's own (ulimit -v) only: the hard limit stays, so setrlimit cannot fail.
  struct rlimit abcMemory {};
  const bool limitAbc = answer.memoryLimit != 0 && ::getrlimit(RLIMIT_AS, &abcMemory) == 0;
  if (limitAbc && (abcMemory.rlim_cur == RLIM_INFINITY || abcMemory.rlim_cur > answer.memoryLimit))
    abcMemory.rlim_cur = answer.memoryLimit;
  answer.memoryLimit = limitAbc ? abcMemory.rlim_cur : 0;
  std::vector<std::string> args{options.abc, "-c", script};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipefd[2];
  if (::pipe2(pipefd, O_CLOEXEC) != 0) throw std::runtime_error("cannot create a pipe for ABC");
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(pipefd[0]);
    ::close(pipefd[1]);
    throw std::runtime_error("cannot start ABC: fork failed");
  }
  if (pid == 0) {
    // Async-signal-safe calls only until exec.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(126);  // cairn ended before the request took effect
    if (limitAbc && ::setrlimit(RLIMIT_AS, &abcMemory) != 0) ::_exit(125);
    ::dup2(pipefd[1], 1);
    ::dup2(pipefd[1], 2);
    ::execve(exe.c_str(), argv.data(), environ);
    ::_exit(errno == ENOMEM ? 124 : 127);
  }
  scratch.registration().setPid(pid);
  ::close(pipefd[1]);
  char buf[4096];
  bool killed = false;
  for (;;) {
    pollfd p{pipefd[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);
    if (ready > 0) {
      const ssize_t n = ::read(pipefd[0], buf, sizeof buf);
      if (n <= 0) break;
      answer.log.append(buf, static_cast<std::size_t>(n));
    }
    if (!killed && (cancel.load() || deadline.expired())) {
      ::kill(pid, SIGKILL);
      killed = true;
    }
  }
  ::close(pipefd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  scratch.registration().setPid(0);
  if (killed) return answer;
  // Under its memory limit, an ABC that cannot even be loaded (execve's ENOMEM, 124, or the
  // dynamic loader's failure to map a library, 127) ran out of memory too.
  const int exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 0;
  if ((exitCode == 124 || exitCode == 127) && answer.memoryLimit != 0 &&
      answer.log.find("Property") == std::string::npos) {
    answer.outOfMemory = true;
    return answer;
  }
  if (exitCode == 127) throw std::runtime_error("cannot run ABC ('" + exe + "')");
  if (WIFEXITED(status) && WEXITSTATUS(status) == 125)
    throw std::runtime_error("cannot give ABC its memory limit (setrlimit failed)");
  if (WIFSIGNALED(status)) {
    answer.signal = WTERMSIG(status);
    answer.outOfMemory = answer.memoryLimit != 0;
    return answer;
  }
  std::smatch m;
  if (answer.log.find("Property proved") != std::string::npos) {
    answer.kind = AbcAnswer::Kind::Proved;
    static const std::regex frame("Invariant F\\[(\\d+)\\]");
    for (auto it = std::sregex_iterator(answer.log.begin(), answer.log.end(), frame);
         it != std::sregex_iterator(); ++it)
      answer.frames = std::stoul((*it)[1]);
  } else if (std::regex_search(answer.log, m, std::regex("asserted in frame (\\d+)"))) {
    answer.kind = AbcAnswer::Kind::Falsified;
    answer.frames = std::stoul(m[1]);
  }
  return answer;
}

SymbolicOutcome pdrPortfolio(const Circuit& circuit, const geometry::ShapeMap& design,
                             const SymbolicOptions& options, Deadline& deadline) {
  std::atomic<bool> cancelBmc{false}, cancelAbc{false};
  SymbolicOutcome fromBmc;
  std::exception_ptr bmcFailure;
  std::thread bmcThread([&] {
    try {
      fromBmc = bmc(circuit, design, deadline, 0, options.progress, &cancelBmc);
    } catch (...) {
      bmcFailure = std::current_exception();
    }
    // A counterexample ends ABC. BMC out of memory (its next frame would not fit, or the system
    // refused it) leaves ABC to go on: a proof needs PDR, not BMC.
    if (bmcFailure || fromBmc.verdict == Verdict::Counterexample) cancelAbc = true;
  });
  AbcAnswer abc;
  try {
    abc = runAbcPdr(circuit, options, deadline, cancelAbc);
  } catch (...) {
    cancelBmc = true;
    bmcThread.join();
    throw;
  }
  // A proof ends BMC; a counterexample from PDR leaves BMC to find the shortest one (it is at
  // most as deep as PDR's frame).
  if (abc.kind == AbcAnswer::Kind::Proved) cancelBmc = true;
  if (abc.kind == AbcAnswer::Kind::Unknown && !cancelAbc.load())
    cancelBmc = true;  // ABC stopped (a limit, its memory, its own end): so does the portfolio
  bmcThread.join();
  if (bmcFailure) std::rethrow_exception(bmcFailure);
  if (fromBmc.verdict == Verdict::Counterexample) return fromBmc;
  SymbolicOutcome out;
  out.engine = "pdr";
  out.frames = abc.frames;
  if (abc.kind == AbcAnswer::Kind::Proved) {
    out.verdict = Verdict::Correct;
    return out;
  }
  out.limit = deadline.limit();
  const bool bmcOutOfMemory = fromBmc.limit == Limit::Memory;
  if (out.limit == Limit::None && abc.outOfMemory) {
    out.limit = Limit::Memory;
    out.reason = "ABC's PDR ended (" +
                 (abc.signal != 0 ? "signal " + std::to_string(abc.signal)
                                  : std::string("it could not load")) +
                 ") within its share of the memory limit, an address space of " +
                 mebibytes(abc.memoryLimit);
  } else if (out.limit == Limit::None && abc.kind == AbcAnswer::Kind::Falsified) {
    out.limit = bmcOutOfMemory ? Limit::Memory : Limit::None;
    out.reason = bmcOutOfMemory ? "ABC's PDR reported a counterexample, and BMC, which gives its "
                                  "trace, stopped at the memory limit: " +
                                      fromBmc.reason
                                : "ABC's PDR reported a counterexample that BMC did not confirm";
  } else if (out.limit == Limit::None) {
    out.reason = abc.signal != 0 ? "ABC's PDR ended by signal " + std::to_string(abc.signal)
                                 : "ABC's PDR gave no answer";
  }
  if (bmcOutOfMemory && out.limit != Limit::Memory)
    out.reason += (out.reason.empty() ? "" : "; ") +
                  std::string(
                      "BMC stopped at the memory "
                      "limit: ") +
                  fromBmc.reason;
  return out;
}

// Every incomplete verdict names its limit (SPEC §4.1): one without a budget or signal behind it
// ended by the engine's own method.
SymbolicOutcome finished(SymbolicOutcome out, Deadline& deadline) {
  if (out.verdict == Verdict::Incomplete && out.limit == Limit::None) out.limit = Limit::Engine;
  out.seconds = deadline.elapsed();
  return out;
}

}  // namespace

SymbolicOutcome confirmUnderRules(SymbolicOutcome out, const geometry::ShapeMap& design,
                                  const std::string& key) {
  const std::size_t colon = key.find(':');
  const RuleSetInfo& info = ruleSetNamed(key.substr(0, colon));
  const std::string variant = colon == std::string::npos ? "" : key.substr(colon + 1);
  std::string kinds;
  for (Property p : out.violated)
    kinds += (kinds.empty() ? "" : " and ") + std::string(toString(p));
  std::string why;
  if (design.size() > kMaxVerifierCells) {
    why = "the design has more than " + std::to_string(kMaxVerifierCells) +
          " cells, too many to replay the trace under " + info.name;
  } else {
    const std::unique_ptr<RuleSet> rules = info.make(design, variant);
    const ReplayResult r = replay(design, *rules, out.trace);
    if (!r.refused && !r.violations.empty()) {
      out.violated.clear();
      for (const Violation& v : r.violations) out.violated.push_back(v.kind);
      return out;
    }
    if (r.refused) {
      const ReplayStep& step = r.steps[*r.refused];
      why = "its step " + std::to_string(*r.refused + 1) + ", " + geometry::toString(step.cell) +
            ", is not a site " + info.name + " attaches at" +
            (step.reason.empty() ? "" : " (" + step.reason + ")");
    } else {
      why = "under " + info.name + " the state it reaches violates nothing";
    }
  }
  SymbolicOutcome abstract;
  abstract.engine = out.engine;
  abstract.frames = out.frames;
  abstract.limit = Limit::Engine;
  abstract.reason = "the abstraction allows a " + std::to_string(out.trace.size()) +
                    "-step trace to a state with " + (kinds.empty() ? "a violation" : kinds) +
                    " that " + info.name + " does not follow: " + why;
  return abstract;
}

namespace {

// Incomplete for memory before a part of the encoding is built: `why` says what it needs.
SymbolicOutcome refused(SymbolicOutcome out, const std::string& why, std::uint64_t need,
                        std::uint64_t cap, const SymbolicOptions& options, Deadline& deadline) {
  out.limit = Limit::Memory;
  out.reason = why + " need at least " + mebibytes(need) + " beside the " +
               mebibytes(residentBytes()) + " in use, more than the memory limit of " +
               mebibytes(cap) + ": refused before building them";
  if (options.progress) options.progress(out.reason);
  return finished(out, deadline);
}

SymbolicOutcome runEngines(const Circuit& circuit, const geometry::ShapeMap& design,
                           const std::string& engine, const SymbolicOptions& options,
                           Deadline& deadline, SymbolicOutcome out, std::atomic<bool>& portfolio) {
  if (engine == "induction" || engine == "symbolic") {
    // The protocols' face candidates can take induction past any time limit while BMC would
    // find a counterexample in seconds: under `auto` with a time limit, induction gets half of
    // it and the PDR/BMC portfolio the rest.
    const bool share = engine == "symbolic" && circuit.protocol && options.timeLimitSeconds > 0;
    // The protocols first by the face relation asked site by site (verifier/symbolic/
    // SiteSplit.h): induction's first candidates, one round, in a fraction of induction's time;
    // under `auto` with a time limit it may take three quarters of it (it ends at the first
    // step that falsifies a candidate, and counterexamples are the other engines'). Only where
    // it proves nothing, or stops at its share, induction (within half the limit) and PDR/BMC.
    InductionResult r;
    bool relationStopped = false;
    if (circuit.protocol) {
      if (options.progress)
        options.progress("induction: the face relation site by site, " +
                         std::to_string(std::max(1u, options.relationThreads)) +
                         (options.relationThreads > 1 ? " threads" : " thread") +
                         (share ? ", within three quarters of the time limit" : ""));
      std::optional<Deadline> part;
      if (share)
        part.emplace(std::max(1e-6, options.timeLimitSeconds * 3 / 4 - deadline.elapsed()),
                     deadline.memoryLimit(), deadline.cancel());
      {
        // Set while the relation runs, cleared however it ends.
        struct Running {
          std::atomic<bool>* flag;
          explicit Running(std::atomic<bool>* f) : flag(f) {
            if (flag) flag->store(true);
          }
          ~Running() {
            if (flag) flag->store(false);
          }
        } running(options.relationRunning);
        r = proveFaceRelation(circuit, design, share ? *part : deadline, options.progress,
                              options.relationThreads);
      }
      relationStopped = share && r.status == InductionResult::Status::Limit &&
                        r.limit == Limit::Time && !deadline.expired();
      if (relationStopped && options.progress)
        options.progress("induction: the face relation stopped at its share of the time limit");
    }
    std::optional<Deadline> half;
    if (share)
      half.emplace(std::max(1e-6, options.timeLimitSeconds / 2 - deadline.elapsed()),
                   deadline.memoryLimit(), deadline.cancel());
    if (!circuit.protocol || r.status == InductionResult::Status::NotProved || relationStopped)
      r = proveByInduction(circuit, design, share ? *half : deadline, options.progress);
    out.engine = "induction";
    out.frames = 1;
    if (r.status == InductionResult::Status::Proved) {
      out.verdict = Verdict::Correct;
      out.invariantClauses = r.invariant.clauses.size();
      out.invariant = r.invariant;
    } else if (r.status == InductionResult::Status::Limit && share && r.limit == Limit::Time &&
               !deadline.expired()) {
      out.reason = "induction stopped at half the time limit";
    } else if (r.status == InductionResult::Status::Limit) {
      out.limit = r.limit;
    } else {
      out.reason = "induction could not prove it: " + r.reason;
    }
    if (options.progress && out.verdict != Verdict::Correct && !out.reason.empty())
      options.progress(out.reason);
    if (engine == "induction" || out.verdict == Verdict::Correct || out.limit != Limit::None)
      return out;
  }
  const std::string inductionReason = out.reason;
  portfolio = true;
  out = pdrPortfolio(circuit, design, options, deadline);
  if (!inductionReason.empty() && out.verdict == Verdict::Incomplete)
    out.reason = out.reason.empty() ? inductionReason : inductionReason + "; " + out.reason;
  return out;
}

}  // namespace

namespace {

// Everything after the checks of verifySymbolically, on one deadline; `portfolio` is set when the
// PDR/BMC portfolio starts.
SymbolicOutcome verifyWithin(const geometry::ShapeMap& design, const std::string& rules,
                             const std::string& engine, const SymbolicOptions& options,
                             Deadline& deadline, std::atomic<bool>& portfolio) {
  SymbolicOutcome out;
  out.engine = engine == "pdr" ? "pdr" : "induction";
  const std::uint64_t cap = options.maxMemoryBytes;
  if (const std::uint64_t need = encodingBytesAtLeast(design.size(), rules);
      cap != 0 && residentBytes() + need > cap)
    return refused(out,
                   "the circuit of these " + std::to_string(design.size()) + " cells under " +
                       rules + " and one frame of it in the SAT solver",
                   need, cap, options, deadline);
  try {
    Disposable<Circuit> circuit;
    try {
      circuit = makeDisposable<Circuit>(buildCircuit(design, rules, &deadline));
    } catch (const LimitReached& e) {
      out.limit = e.limit;
      out.reason = "stopped while building the circuit";
      return finished(out, deadline);
    }
    // Now from the gates themselves (2-5 times the lower bound above on a square).
    if (const std::uint64_t need = frameBytesAtLeast(circuit->aig.gateCount());
        cap != 0 && residentBytes() + need > cap)
      return refused(out,
                     "the " + std::to_string(circuit->aig.gateCount()) +
                         " gates of the circuit as one frame in the SAT solver",
                     need, cap, options, deadline);
    SymbolicOutcome answer =
        runEngines(*circuit, design, engine, options, deadline, out, portfolio);
    if (circuit->overApproximate && answer.verdict == Verdict::Counterexample)
      answer = confirmUnderRules(std::move(answer), design, rules);
    return finished(std::move(answer), deadline);
  } catch (const std::bad_alloc&) {
    // The system refused memory before the limit was reached (ulimit -v): still an answer.
    SymbolicOutcome stopped;
    stopped.engine = portfolio.load() ? "pdr" : out.engine;
    stopped.limit = Limit::Memory;
    stopped.reason = "out of memory below the memory limit (the system refused an allocation)";
    return finished(stopped, deadline);
  }
}

// A run on a thread of its own, which the caller may leave behind (keepUntilExit()): what the
// thread reads is here, shared, so that it outlives the caller's objects.
struct DetachableRun {
  DetachableRun(const geometry::ShapeMap& d, const std::string& r, const std::string& e,
                const SymbolicOptions& o)
      : design(d),
        rules(r),
        engine(e),
        options(o),
        deadline(o.timeLimitSeconds, o.maxMemoryBytes, o.cancel) {}
  const geometry::ShapeMap design;
  const std::string rules, engine;
  const SymbolicOptions options;
  Deadline deadline;
  std::atomic<bool> portfolio{false};
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;  // under mutex, as are the two below
  SymbolicOutcome outcome;
  std::exception_ptr failure;
};

}  // namespace

SymbolicOutcome verifySymbolically(const geometry::ShapeMap& design, const std::string& rules,
                                   const std::string& engine, const SymbolicOptions& options) {
  if (engine != "induction" && engine != "pdr" && engine != "symbolic")
    throw std::invalid_argument("unknown symbolic engine '" + engine + "'");
  // A rule set without a circuit: the reason, before anything is measured or built.
  if (!circuitSupports(rules)) (void)buildCircuit(design, rules);
  if (!keepingUntilExit()) {
    Deadline deadline(options.timeLimitSeconds, options.maxMemoryBytes, options.cancel);
    std::atomic<bool> portfolio{false};
    return verifyWithin(design, rules, engine, options, deadline, portfolio);
  }
  // A process that ends after its report: the engines run on a thread that this one watches,
  // and that it leaves to the exit when it has not stopped kAbandonSeconds after a limit.
  // CaDiCaL asks its terminator only between decisions: a run of conflicts and learned units
  // on a large formula can keep it from asking for seconds, and no call can stop it then.
  const auto run = std::make_shared<DetachableRun>(design, rules, engine, options);
  std::thread worker([run] {
    SymbolicOutcome out;
    std::exception_ptr failure;
    try {
      out = verifyWithin(run->design, run->rules, run->engine, run->options, run->deadline,
                         run->portfolio);
    } catch (...) {
      failure = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(run->mutex);
    run->outcome = std::move(out);
    run->failure = failure;
    run->done = true;
    run->finished.notify_all();
  });
  std::optional<double> limitSeen;
  std::unique_lock<std::mutex> lock(run->mutex);
  while (!run->finished.wait_for(lock, std::chrono::milliseconds(10), [&] { return run->done; })) {
    if (!run->deadline.expired()) continue;
    const double now = run->deadline.elapsed();
    if (!limitSeen) limitSeen = now;
    if (now - *limitSeen < kAbandonSeconds) continue;
    lock.unlock();
    worker.detach();
    // ABC, if it runs, and its scratch file go now; the thread and the solvers with the exit.
    endChildProcesses();
    SymbolicOutcome out;
    out.engine = run->portfolio.load() ? "pdr" : engine == "pdr" ? "pdr" : "induction";
    out.limit = run->deadline.limit();
    char why[256];
    std::snprintf(why, sizeof why,
                  "the engine had not stopped %.1f s after the limit (in a step that does not "
                  "poll it: a SAT call, a table that grows) and was left to the exit",
                  kAbandonSeconds);
    out.reason = why;
    return finished(out, run->deadline);
  }
  lock.unlock();
  worker.join();
  if (run->failure) std::rethrow_exception(run->failure);
  return std::move(run->outcome);
}

}  // namespace cairn::verifier::symbolic
