// flowlayer — large arrays on huge pages: the kernel is asked (madvise, Linux with transparent
// huge pages in "madvise" mode) to back a fresh allocation with 2 MiB pages, so that its first
// touch costs one page fault per 2 MiB instead of one per 4 KiB. A hint only: without it, or on
// another system, nothing changes but the time.
#pragma once

#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace fl::analysis {

/// Advise huge pages for the whole 2 MiB pages inside [p, p + bytes). Small ranges are left alone.
void advise_huge_pages(const void* p, std::size_t bytes);

/// An allocator whose resize leaves new elements uninitialised (for work arrays that are
/// written before they are read: no memset of fresh pages).
template <class T>
struct UninitAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitAllocator<U>;
  };
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    if constexpr (sizeof...(Args) == 0) {
      ::new (static_cast<void*>(p)) U;
    } else {
      ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
  }
};
/// A work array of T, its new elements uninitialised.
template <class T>
using WorkArray = std::vector<T, UninitAllocator<T>>;

/// v.resize(n), with the storage advised for huge pages before its first touch when it grows.
template <class T, class A>
void resize_huge(std::vector<T, A>& v, std::size_t n) {
  if (v.capacity() < n) {
    std::vector<T, A> fresh;
    fresh.reserve(n);
    advise_huge_pages(fresh.data(), n * sizeof(T));
    fresh.assign(v.begin(), v.end());
    v.swap(fresh);
  }
  v.resize(n);
}

}  // namespace fl::analysis
