#include "verifier/symbolic/Disposal.h"

#include <atomic>
#include <mutex>
#include <new>
#include <vector>

namespace cairn::verifier::symbolic {

namespace {

std::atomic<bool> keeping{false};

// Never destroyed, so that the exit does not free what it holds one object at a time.
std::vector<void*>& kept() {
  static auto* objects = new std::vector<void*>;
  return *objects;
}

std::mutex keptMutex;

}  // namespace

void keepUntilExit() { keeping.store(true); }

bool keepingUntilExit() { return keeping.load(); }

bool detail::keep(void* p) {
  if (!keeping.load()) return false;
  const std::lock_guard<std::mutex> lock(keptMutex);
  try {
    kept().push_back(p);
  } catch (const std::bad_alloc&) {
    // Unrecorded, and still never freed: the process is about to end.
  }
  return true;
}

}  // namespace cairn::verifier::symbolic
