#include "verifier/symbolic/Engine.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <stdexcept>
#include <thread>

#include "verifier/ChildProcesses.h"
#include "verifier/Interrupt.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Induction.h"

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

Limit limitNow() { return interruptRequested() ? Limit::Interrupted : Limit::Time; }

}  // namespace

bool autoChoosesExplicit(const geometry::ShapeMap& design, const std::string& rules) {
  return !circuitSupports(rules) || design.size() <= kAutoExplicitCells;
}

SymbolicOutcome bmc(const Circuit& circuit, const geometry::ShapeMap& design, Deadline& deadline,
                    std::size_t maxDepth, const std::function<void(const std::string&)>& progress,
                    const std::atomic<bool>* cancel) {
  SymbolicOutcome out;
  out.engine = "bmc";
  CaDiCaL::Solver solver;
  Cancellable stop(deadline, cancel);
  solver.connect_terminator(&stop);
  Cnf cnf(solver);
  std::vector<std::vector<int>> frames{cnf.frame(circuit.aig, cnf.initialLatches(circuit.aig))};
  for (std::size_t depth = 0;; ++depth) {
    const std::vector<int>& f = frames.back();
    solver.assume(Cnf::lit(f, circuit.bad));
    const int res = solver.solve();
    if (res == 0) {
      out.limit = cancel && cancel->load() ? Limit::None : limitNow();
      out.reason = "bounded model checking found no counterexample within " +
                   std::to_string(depth) + " steps";
      out.frames = depth;
      return out;
    }
    if (res == 10) {
      out.verdict = Verdict::Counterexample;
      out.frames = depth;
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
      out.frames = depth;
      out.reason = "no counterexample within " + std::to_string(depth) + " steps";
      return out;
    }
    // The next frame's latches are this frame's next-state functions.
    std::vector<int> latches(circuit.aig.latchCount());
    for (std::size_t l = 0; l < latches.size(); ++l)
      latches[l] = Cnf::lit(f, circuit.aig.latch(l).next);
    frames.push_back(cnf.frame(circuit.aig, latches));
  }
}

namespace {

struct AbcAnswer {
  enum class Kind { Proved, Falsified, Unknown } kind = Kind::Unknown;
  std::optional<std::size_t> frames;
  std::string log;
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

// Runs `abc -c "read_aiger F; pdr -T S"` and reads its verdict; kills it when `cancel` is set,
// the deadline passes or an interruption is requested (Deadline::expired). The child asks the
// kernel for SIGKILL when the thread that started it ends (PR_SET_PDEATHSIG), so not even a
// crash or SIGKILL of cairn leaves ABC running.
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
  if (std::isfinite(remaining)) script += " -T " + std::to_string(std::max(1, int(remaining)));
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
    ::dup2(pipefd[1], 1);
    ::dup2(pipefd[1], 2);
    ::execve(exe.c_str(), argv.data(), environ);
    ::_exit(127);
  }
  scratch.registration().setPid(pid);
  ::close(pipefd[1]);
  AbcAnswer answer;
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
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
    throw std::runtime_error("cannot run ABC ('" + exe + "')");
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
  std::thread bmcThread([&] {
    fromBmc = bmc(circuit, design, deadline, 0, options.progress, &cancelBmc);
    if (fromBmc.verdict == Verdict::Counterexample) cancelAbc = true;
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
  if (abc.kind == AbcAnswer::Kind::Unknown && fromBmc.verdict != Verdict::Counterexample &&
      !cancelAbc.load())
    cancelBmc = true;  // ABC stopped at its time limit: so does the portfolio
  bmcThread.join();
  if (fromBmc.verdict == Verdict::Counterexample) return fromBmc;
  SymbolicOutcome out;
  out.engine = "pdr";
  if (abc.kind == AbcAnswer::Kind::Proved) {
    out.verdict = Verdict::Correct;
    out.frames = abc.frames;
    return out;
  }
  out.limit = deadline.expired() ? limitNow() : Limit::None;
  if (out.limit == Limit::None)
    out.reason = abc.kind == AbcAnswer::Kind::Falsified
                     ? "ABC's PDR reported a counterexample that BMC did not confirm"
                     : "ABC's PDR gave no answer";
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

SymbolicOutcome verifySymbolically(const geometry::ShapeMap& design, const std::string& rules,
                                   const std::string& engine, const SymbolicOptions& options) {
  Deadline deadline(options.timeLimitSeconds);
  const Circuit circuit = buildCircuit(design, rules);
  SymbolicOutcome out;
  if (engine == "induction" || engine == "symbolic") {
    // The protocols' face candidates can take induction past any time limit while BMC would
    // find a counterexample in seconds: under `auto` with a time limit, induction gets half of
    // it and the PDR/BMC portfolio the rest.
    const bool share = engine == "symbolic" && circuit.protocol && options.timeLimitSeconds > 0;
    Deadline inductionDeadline(share ? options.timeLimitSeconds / 2 : options.timeLimitSeconds);
    const InductionResult r =
        proveByInduction(circuit, design, inductionDeadline, options.progress);
    out.engine = "induction";
    out.frames = 1;
    if (r.status == InductionResult::Status::Proved) {
      out.verdict = Verdict::Correct;
      out.invariantClauses = r.invariant.clauses.size();
      out.invariant = r.invariant;
    } else if (r.status == InductionResult::Status::Limit && share && !deadline.expired()) {
      out.reason = "induction stopped at half the time limit";
    } else if (r.status == InductionResult::Status::Limit) {
      out.limit = r.limit;
    } else {
      out.reason = "induction could not prove it: " + r.reason;
    }
    if (options.progress && out.verdict != Verdict::Correct && !out.reason.empty())
      options.progress(out.reason);
    if (engine == "induction" || out.verdict == Verdict::Correct || out.limit != Limit::None)
      return finished(out, deadline);
  }
  if (engine == "pdr" || engine == "symbolic") {
    const std::string inductionReason = out.reason;
    out = pdrPortfolio(circuit, design, options, deadline);
    if (!inductionReason.empty() && out.verdict == Verdict::Incomplete)
      out.reason = out.reason.empty() ? inductionReason : inductionReason + "; " + out.reason;
    return finished(out, deadline);
  }
  throw std::invalid_argument("unknown symbolic engine '" + engine + "'");
}

}  // namespace cairn::verifier::symbolic
