#pragma once
// A std::vector for scratch buffers that are written before they are read: resize() leaves new
// elements of a trivially constructible type unwritten (default- instead of value-initialised).
// Zeroing them would write every byte one more time, and on memory the process has not touched
// yet make the kernel clear each page and the program then write it again.
//
// Only the growth differs from std::vector: insert(), assign(), push_back() and resize(n, value)
// initialise what they add as usual.

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace cairn::verifier::search {

template <class T>
struct DefaultInitAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <class U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}

  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    std::construct_at(p, std::forward<Args>(args)...);
  }
};

template <class T>
using ScratchVector = std::vector<T, DefaultInitAllocator<T>>;

}  // namespace cairn::verifier::search
