#pragma once
// How the symbolic engines let go of what they built: the circuit and the SAT solvers. Freeing a
// CaDiCaL solver of a few million clauses takes seconds (the 200 × 200 square's one step, 4.4 M
// clauses, 1-3 s), which a run stopped at its --time-limit does not have. A command that ends
// right after its report calls keepUntilExit() once: from then on the engines' objects are kept,
// and the exit returns their memory to the system at once. Without it (a library caller: the
// Python module, the tests) they are freed as soon as the engine is done with them.

#include <memory>
#include <utility>

namespace cairn::verifier::symbolic {

// For the rest of the process. Thread-safe.
void keepUntilExit();
bool keepingUntilExit();

namespace detail {
// True after keepUntilExit(); then `p` is recorded (reachable, so no leak checker complains).
bool keep(void* p);
}  // namespace detail

// The deleter of Disposable: delete, or keep until the exit.
struct Dispose {
  template <class T>
  void operator()(T* p) const {
    if (!detail::keep(p)) delete p;
  }
};

template <class T>
using Disposable = std::unique_ptr<T, Dispose>;

template <class T, class... Args>
Disposable<T> makeDisposable(Args&&... args) {
  return Disposable<T>(new T(std::forward<Args>(args)...));
}

}  // namespace cairn::verifier::symbolic
