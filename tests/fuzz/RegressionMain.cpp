// `cairn_fuzz_regress TARGET PATH...`: feeds every file under the PATHs (files or folders,
// recursively) to the fuzz target TARGET, as libFuzzer would, in an ordinary build. Exit 0 when
// every file gives a documented answer, 1 when any file is a finding (each is named with the
// exception), 2 on a usage error or when the PATHs hold no file at all (a test that checks
// nothing must not pass).

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/fuzz/FuzzTargets.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: cairn_fuzz_regress TARGET PATH...\n";
    return 2;
  }
  const cairn::fuzz::Target* target = cairn::fuzz::findTarget(argv[1]);
  if (target == nullptr) {
    std::cerr << "unknown target '" << argv[1] << "'; the targets are:";
    for (const auto& t : cairn::fuzz::targets()) std::cerr << " " << t.name;
    std::cerr << "\n";
    return 2;
  }
  std::vector<fs::path> files;
  for (int i = 2; i < argc; ++i) {
    const fs::path p = argv[i];
    if (fs::is_directory(p)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (fs::is_regular_file(p)) {
      files.push_back(p);
    } else {
      std::cerr << p.string() << ": no such file or folder\n";
      return 2;
    }
  }
  if (files.empty()) {
    std::cerr << "no input files\n";
    return 2;
  }
  std::sort(files.begin(), files.end());
  int findings = 0;
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    try {
      target->run(bytes.str());
    } catch (const std::exception& e) {
      ++findings;
      std::cerr << f.string() << ": FINDING: " << e.what() << "\n";
    } catch (...) {
      ++findings;
      std::cerr << f.string() << ": FINDING: a non-standard exception\n";
    }
  }
  std::cout << target->name << ": " << files.size() << " files, " << findings << " findings\n";
  return findings == 0 ? 0 : 1;
}
