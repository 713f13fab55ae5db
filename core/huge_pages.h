#pragma once
/// Transparent huge pages for large arrays: on this kind of virtual machine a 4 KiB page
/// fault costs microseconds, so arrays of tens or hundreds of MB filled once (meshes read
/// from the halo folder, the Eikonal solver's per-tet and per-node arrays) are asked to be
/// backed by 2 MiB pages before they are touched. Advice only: ignored where unsupported.
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace ecgtwin {

/// Asks for transparent huge pages on [p, p + bytes) of an array not yet touched, if
/// bytes >= 2 MiB (the 2 MiB-aligned part of it gets them).
void advise_huge_pages(void* p, std::size_t bytes);

/// A std::allocator that advises huge pages on every allocation of 2 MiB or more.
template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}
  T* allocate(std::size_t n) {
    void* p = std::malloc(n * sizeof(T));
    if (!p) throw std::bad_alloc();
    advise_huge_pages(p, n * sizeof(T));
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) { std::free(p); }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const { return false; }
};

/// A std::vector in huge pages (for per-node and per-tet arrays of large meshes).
template <class T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

} // namespace ecgtwin
