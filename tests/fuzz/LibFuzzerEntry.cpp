// The libFuzzer entry point of one target, chosen at build time by CAIRN_FUZZ_TARGET (its name in
// FuzzTargets.h). An exception escaping the target ends in std::terminate, which libFuzzer reports
// as a crash and saves the input.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string_view>

#include "tests/fuzz/FuzzTargets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const cairn::fuzz::Target* const target = [] {
    const cairn::fuzz::Target* t = cairn::fuzz::findTarget(CAIRN_FUZZ_TARGET);
    if (t == nullptr) {
      std::cerr << "unknown fuzz target " << CAIRN_FUZZ_TARGET << "\n";
      std::abort();
    }
    return t;
  }();
  target->run(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
