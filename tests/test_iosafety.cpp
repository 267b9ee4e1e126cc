// What no file name, thread count, blocked file, signal pattern or typed number may do: become a
// link to a script, hang the process, ignore SIGINT/SIGTERM, lose the interrupted answer, or be
// taken for another number.

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "geometry/ShapeMap.h"
#include "tests/CliDocument.h"
#include "tests/CliRunner.h"
#include "tests/TempDir.h"
#include "verifier/ThreadTeam.h"

using cairn::test::document;
using cairn::test::q;
using cairn::test::runCairn;
using cairn::test::slurp;
using cairn::test::sourcePath;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

struct TempDir : cairn::test::TempDir {
  TempDir() : cairn::test::TempDir("cairn_iosafe") {}
};

const std::string kTee = "#####\n..M..\n..#..\n";

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A cairn run in a child process: its stdout and stderr go to files of `dir`, stdin is `in`.
struct Child {
  pid_t pid = -1;
  std::string outPath, errPath;
  Child(const TempDir& dir, const std::vector<std::string>& args,
        const std::string& in = "/dev/null") {
    static int n = 0;
    outPath = dir / ("child" + std::to_string(n) + ".out");
    errPath = dir / ("child" + std::to_string(n++) + ".err");
    pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      std::freopen(outPath.c_str(), "w", stdout);
      std::freopen(errPath.c_str(), "w", stderr);
      // A FIFO as stdin: opened here, so with O_NONBLOCK (no writer is coming) and then made
      // blocking, as a shell's `< fifo` would leave it once a writer had come.
      const int fd = ::open(in.c_str(), O_RDONLY | O_NONBLOCK);
      if (fd >= 0) {
        ::fcntl(fd, F_SETFL, 0);
        ::dup2(fd, 0);
        ::close(fd);
      }
      std::vector<char*> argv{const_cast<char*>(CAIRN_BINARY)};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(CAIRN_BINARY, argv.data());
      std::_Exit(127);
    }
  }
  // Waits at most `limit` seconds (then kills the child and fails); the exit code.
  int wait(double limit) {
    const auto start = Clock::now();
    int status = 0;
    while (::waitpid(pid, &status, WNOHANG) == 0) {
      if (secondsSince(start) > limit) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
        FAIL("cairn did not end within " << limit << " s; stderr: " << slurp(errPath));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string out() const { return slurp(outPath); }
  std::string err() const { return slurp(errPath); }
  // Waits until stderr holds `text` (at most 20 s).
  void awaitStderr(const std::string& text) const {
    for (int i = 0; i < 2000 && err().find(text) == std::string::npos; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    REQUIRE(err().find(text) != std::string::npos);
  }
};

void sleepMs(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

// Waits until `pid` sleeps in poll(2) (its wait for the FIFO), as /proc/PID/wchan tells; where
// the kernel does not say, a second.
void awaitPolling(pid_t pid) {
  const std::string path = "/proc/" + std::to_string(pid) + "/wchan";
  for (int i = 0; i < 2000; ++i) {
    const std::string wchan = slurp(path);
    if (wchan.empty() || wchan == "0") {
      sleepMs(1000);
      return;
    }
    if (wchan.find("poll") != std::string::npos) return;
    sleepMs(10);
  }
  FAIL("cairn never waited in poll(2)");
}

const char* kStopping = "stopping at the next safe point";
const char* kStoppedAtOnce = "stopped at once, no result";

}  // namespace

// ---- names in pages --------------------------------------------------------------------------

TEST_CASE("report pages are named from sanitised file names, and every link names a page written") {
  TempDir d;
  fs::create_directories(d.path / "designs");
  const std::vector<std::string> hostile = {"javascript:alert(6)",
                                            "data:text,x",
                                            std::string("ctl\x01\x1f") + "name\x7f",
                                            "a#b",
                                            "q?x=1",
                                            "pct%41",
                                            "quo\"te'<b>",
                                            "sp ace",
                                            "\xc3\xbcn\xc3\xaf",
                                            ".hidden",
                                            "-dash",
                                            "back\\slash",
                                            "index",
                                            "INDEX",
                                            "plain"};
  for (const auto& name : hostile)
    std::ofstream(d.path / "designs" / (name + ".shape"), std::ios::binary) << "##\nM#\n";
  const auto r = runCairn("report " + q(d / "designs") + " --rules row --no-simulate -o " +
                          q(d / "out") + "/");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  std::set<std::string> written;
  for (const auto& e : fs::directory_iterator(d.path / "out"))
    written.insert(e.path().filename().string());
  CHECK(written.size() == hostile.size() + 1);  // one page each and index.html
  const std::string index = slurp(d / "out/index.html");
  const std::regex link("(href|src)=\"([^\"]*)\"");
  const std::regex safe("[A-Za-z0-9_][A-Za-z0-9._-]*\\.html");
  std::set<std::string> linked;
  for (auto it = std::sregex_iterator(index.begin(), index.end(), link);
       it != std::sregex_iterator(); ++it) {
    const std::string target = (*it)[2];
    INFO(target);
    // A relative path of safe characters: no scheme, no control character, nothing a URL reads
    // as a query, fragment, escape or folder; and it names a page that was written.
    CHECK(std::regex_match(target, safe));
    CHECK(target.find(':') == std::string::npos);
    CHECK(written.count(target) == 1);
    linked.insert(target);
  }
  CHECK(linked.size() == hostile.size());
  CHECK(linked.count("javascript_alert_6_.html") == 1);
  CHECK(linked.count("_.hidden.html") == 1);
  CHECK(linked.count("_-dash.html") == 1);
  CHECK(linked.count("plain.html") == 1);
  // Links and pages differ in case, so a case-insensitive file system keeps them apart.
  std::set<std::string> folded;
  for (std::string n : written) {
    for (char& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    folded.insert(n);
  }
  CHECK(folded.size() == written.size());
}

// ---- threads ---------------------------------------------------------------------------------

TEST_CASE("thread counts have one upper bound, the same for verify and sweep") {
  TempDir d;
  const std::string shape = q(d.write("t.shape", kTee));
  for (const std::string& args : {"verify " + shape + " --rules row --threads 257",
                                  std::string("sweep --max-cells 3 --rules row --threads 257"),
                                  std::string("sweep --max-cells 3 --rules row --threads 100000"),
                                  "verify " + shape + " --rules row --threads -1"}) {
    const auto r = runCairn(args);
    INFO(args << "\n" << r.err);
    CHECK(r.exitCode == 2);
    CHECK(r.err.find("--threads: expected 0 to 256, not ") != std::string::npos);
  }
  const auto most = runCairn("sweep --max-cells 3 --rules row --threads 256 --json");
  INFO(most.err);
  CHECK(most.exitCode == 0);
}

TEST_CASE("a thread team the system cannot start is an error, never a hang") {
  // In a child under a small address space, so that thread stacks (8 MiB each) run out.
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::alarm(20);  // a hang ends the child by SIGALRM, which the parent reports
    rlimit stack{8 << 20, 8 << 20};
    ::setrlimit(RLIMIT_STACK, &stack);
    // What the process maps now, and room for a few stacks more: not for 256.
    std::ifstream statm("/proc/self/statm");
    unsigned long long pages = 0;
    statm >> pages;
    rlimit as{};
    ::getrlimit(RLIMIT_AS, &as);
    as.rlim_cur = pages * static_cast<unsigned long long>(::sysconf(_SC_PAGESIZE)) + (64ull << 20);
    ::setrlimit(RLIMIT_AS, &as);
    try {
      cairn::verifier::ThreadTeam team(256);
      std::_Exit(10);  // every thread started: the limit did not bite
    } catch (const cairn::verifier::ThreadStartError& e) {
      const bool told =
          std::string(e.what()).find("could not start 256 threads") != std::string::npos;
      std::_Exit(e.started() >= 1 && e.started() < 256 && told ? 0 : 11);
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  INFO("status " << status);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
}

TEST_CASE(
    "verify and sweep under an address-space limit too small for their threads end with exit 2") {
  TempDir d;
  const std::string square = q(sourcePath("shapes/paper/square-10.shape"));
  for (const std::string& args :
       {"verify " + square + " --rules row --engine explicit --threads 256 --json",
        std::string("sweep --max-cells 5 --rules row --threads 256 --json")}) {
    const auto start = Clock::now();
    const auto r =
        runCairn("--version >/dev/null; ulimit -s 8192; ulimit -v 1000000; exec timeout -k 5 60 '" +
                 std::string(CAIRN_BINARY) + "' " + args);
    INFO(args << "\n" << r.err);
    CHECK(secondsSince(start) < 30);
    CHECK(r.exitCode == 2);
    CHECK(r.err.find("--threads: could not start 256 threads") != std::string::npos);
    const auto doc = document(r);
    CHECK(doc["error"]["kind"] == "input");
    CHECK(doc["error"]["file"] == "--threads");
  }
}

// ---- blocked files ---------------------------------------------------------------------------

TEST_CASE("a FIFO with no reader or writer does not hold off SIGINT or SIGTERM") {
  TempDir d;
  const std::string shape = d.write("t.shape", kTee);
  const std::string fifo = d / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  struct Case {
    std::vector<std::string> args;
    std::string in;
    int signal;
    bool json = true;
  };
  const std::vector<Case> cases = {
      {{"export-promela", shape, "--rules", "row", "-o", fifo, "--json"}, "/dev/null", SIGTERM},
      {{"export-aiger", shape, "--rules", "row", "-o", fifo}, "/dev/null", SIGINT, false},
      {{"verify", shape, "--rules", "row", "--certificate", fifo, "--json"}, "/dev/null", SIGTERM},
      {{"check-certificate", shape, "--rules", "row", fifo, "--json"}, "/dev/null", SIGTERM},
      {{"plan", shape, "--robot", fifo, "--json"}, "/dev/null", SIGINT},
      {{"validate", "-", "--json"}, fifo, SIGINT}};
  for (const auto& c : cases) {
    INFO(c.args[0] << " " << c.args.back());
    Child child(d, c.args, c.in);
    awaitPolling(child.pid);
    ::kill(child.pid, c.signal);
    const auto signalled = Clock::now();
    const int code = child.wait(10);
    INFO(child.err());
    CHECK(secondsSince(signalled) < 2);
    CHECK(code == 3);
    if (c.json) {
      const auto doc = document({code, child.out(), child.err()});
      CHECK(doc["limit"] == "interrupted");
      CHECK(doc["verdict"] == "incomplete");
    }
    CHECK(child.err().find("interrupted while waiting for") != std::string::npos);
    CHECK(child.err().find(kStoppedAtOnce) == std::string::npos);
  }
  // A FIFO that does get a reader is still written through.
  Child writer(d, {"export-promela", shape, "--rules", "row", "-o", fifo});
  sleepMs(200);
  std::ifstream reader(fifo);
  std::string text((std::istreambuf_iterator<char>(reader)), std::istreambuf_iterator<char>());
  CHECK(writer.wait(20) == 0);
  CHECK(text.find("active proctype") != std::string::npos);
}

// ---- signals twice ---------------------------------------------------------------------------

TEST_CASE("two signals a few ms apart (as GNU timeout sends them) are one request to stop") {
  TempDir d;
  const std::string square = sourcePath("shapes/paper/square-10.shape");
  for (const int sig : {SIGINT, SIGTERM}) {
    for (const bool json : {true, false}) {
      std::vector<std::string> args{"verify", square, "--rules", "row", "--engine", "explicit"};
      if (json) args.push_back("--json");
      Child child(d, args);
      sleepMs(700);
      ::kill(child.pid, sig);
      sleepMs(3);
      ::kill(child.pid, sig);
      const int code = child.wait(20);
      INFO(child.err());
      CHECK(code == 3);
      CHECK(child.err().find(kStoppedAtOnce) == std::string::npos);
      if (json) {
        const auto doc = document({code, child.out(), child.err()});
        CHECK(doc["verdict"] == "incomplete");
        CHECK(doc["limit"] == "interrupted");
        CHECK(doc["states"].get<std::uint64_t>() > 0);
      } else {
        CHECK(child.out().find("incomplete") != std::string::npos);
        CHECK(child.out().find("interrupt") != std::string::npos);
      }
    }
  }
  // GNU timeout itself: its signal to the child and then to the process group.
  for (const std::string& how : {std::string("-s INT 1"), std::string("1")}) {
    const auto r = runCairn("--version >/dev/null; exec timeout --preserve-status " + how + " '" +
                            std::string(CAIRN_BINARY) + "' verify " + q(square) +
                            " --rules row --engine explicit --json");
    INFO(how << "\n" << r.err);
    CHECK(r.exitCode == 3);
    CHECK(r.err.find(kStoppedAtOnce) == std::string::npos);
    const auto doc = document(r);
    CHECK(doc["limit"] == "interrupted");
  }
}

TEST_CASE("a signal sent again after cairn said it is stopping stops it at once") {
  TempDir d;
  // The circuit (far over a pipe's 64 KiB) goes to a FIFO whose reader never reads: cairn is
  // blocked delivering its answer, which the first signal does not cut short.
  const std::string fifo = d / "stdout";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  const std::string err = d / "stderr";
  if (pid == 0) {
    const int out = ::open(fifo.c_str(), O_WRONLY);
    ::dup2(out, 1);
    std::freopen(err.c_str(), "w", stderr);
    const std::string square = sourcePath("shapes/paper/square-20.shape");
    ::execl(CAIRN_BINARY, CAIRN_BINARY, "export-aiger", square.c_str(), "--rules", "row",
            static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  const int reader = ::open(fifo.c_str(), O_RDONLY);
  REQUIRE(reader >= 0);
  char first[16];
  REQUIRE(::read(reader, first, sizeof first) > 0);  // it has started writing
  sleepMs(300);
  ::kill(pid, SIGINT);
  for (int i = 0; i < 200 && slurp(err).find(kStopping) == std::string::npos; ++i) sleepMs(10);
  REQUIRE(slurp(err).find(kStopping) != std::string::npos);
  sleepMs(1200);  // past the second in which a repeat is the same request
  int status = 0;
  CHECK(::waitpid(pid, &status, WNOHANG) == 0);  // still blocked
  ::kill(pid, SIGINT);
  const auto signalled = Clock::now();
  while (::waitpid(pid, &status, WNOHANG) == 0 && secondsSince(signalled) < 10) sleepMs(10);
  ::close(reader);
  if (secondsSince(signalled) >= 10) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    FAIL("the second signal did not end cairn");
  }
  CHECK(secondsSince(signalled) < 2);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 3);
  CHECK(slurp(err).find(kStoppedAtOnce) != std::string::npos);
}

// ---- numbers ---------------------------------------------------------------------------------

TEST_CASE("every integer option refuses a negative, an overflowing or a non-decimal number") {
  TempDir d;
  const std::string shape = q(d.write("t.shape", kTee));
  // Every integer option of every command (tools/Cmd*.cpp), with its stated range.
  const std::vector<std::pair<std::string, std::string>> options = {
      {"fig7", "--runs 1 to 1000"},
      {"fig7", "--robots 1 to 1000"},
      {"fig7", "--seed 0 to 18446744073709551615"},
      {"fig7", "--max-ticks 0 to 1000000000000"},
      {"plan " + shape, "--robots 1 to 10000"},
      {"plan " + shape, "--seed 0 to 4294967295"},
      {"plan " + shape, "--max-states 0 to 18446744073709551615"},
      {"plan " + shape, "--order-max-states 0 to 18446744073709551615"},
      {"report " + shape, "--robots 1 to 1000"},
      {"report " + shape, "--runs 1 to 100"},
      {"report " + shape, "--max-states 0 to 18446744073709551615"},
      {"simulate " + shape + " --algorithm 1B", "--robots 1 to 10000"},
      {"simulate " + shape + " --algorithm 1B", "--runs 1 to 1000000"},
      {"simulate " + shape + " --algorithm 1B", "--seed 0 to 18446744073709551615"},
      {"simulate " + shape + " --algorithm 1B", "--max-ticks 0 to 1000000000000"},
      {"simulate " + shape + " --algorithm 1B", "--travel-ticks 1 to 60000"},
      {"simulate " + shape + " --algorithm 1B", "--snapshot-every 1 to 1000000000000"},
      {"sweep --rules row", "--max-cells 1 to 30"},
      {"sweep --rules row --max-cells 3", "--min-cells 1 to 30"},
      {"sweep --rules row --max-cells 3", "--max-files 0 to 18446744073709551615"},
      {"sweep --rules row --max-cells 3", "--threads 0 to 256"},
      {"verify " + shape + " --rules row", "--max-states 0 to 18446744073709551615"},
      {"verify " + shape + " --rules row", "--threads 0 to 256"},
      {"verify " + shape, "--robots 1 to 64"}};
  for (const auto& [command, optionAndRange] : options) {
    const std::string option = optionAndRange.substr(0, optionAndRange.find(' '));
    const std::string range = optionAndRange.substr(option.size() + 1);
    for (const char* value : {"-1", "99999999999999999999999", "18446744073709551616"}) {
      const auto r = runCairn(command + " " + option + " " + value + " --json");
      INFO(command << " " << option << " " << value << "\n" << r.err);
      CHECK(r.exitCode == 2);
      CHECK(r.err.find(option + ": expected " + range + ", not " + std::string(value)) !=
            std::string::npos);
      CHECK(document(r)["error"]["kind"] == "usage");
    }
    for (const char* value : {"0x10", "2.5", "1e3", "+"}) {
      const auto r = runCairn(command + " " + option + " " + value);
      INFO(command << " " << option << " " << value << "\n" << r.err);
      CHECK(r.exitCode == 2);
      CHECK(r.err.find(option + ": expected a whole number from " + range + ", not '" + value +
                       "'") != std::string::npos);
    }
  }
}

TEST_CASE("a bounding box spanning int's range is refused by its size, not wrapped") {
  using cairn::geometry::Cell;
  using cairn::geometry::ShapeMap;
  const int most = std::numeric_limits<int>::max(), least = std::numeric_limits<int>::min();
  for (const auto& [cells, box] : std::vector<std::pair<std::vector<Cell>, std::string>>{
           {{{0, 0}, {most, 0}}, "2147483648 x 1"},
           {{{0, 0}, {most, most}}, "2147483648 x 2147483648"},
           {{{least, 0}, {most, 0}}, "4294967296 x 1"},
           {{{0, least}, {0, most}}, "1 x 4294967296"}}) {
    INFO(box);
    try {
      ShapeMap map(cells, {});
      FAIL("accepted");
    } catch (const std::length_error& e) {
      CHECK(std::string(e.what()) ==
            "design bounding box of " + box + " sites exceeds the limit of 5000 x 5000");
    }
  }
}
