// flowlayer — large arrays on huge pages: the kernel is asked (madvise, Linux with transparent
// huge pages in "madvise" mode) to back a fresh allocation with 2 MiB pages, so that its first
// touch costs one page fault per 2 MiB instead of one per 4 KiB. A hint only: without it, or on
// another system, nothing changes but the time.
#pragma once

#include <cstddef>
#include <vector>

namespace fl::analysis {

/// Advise huge pages for the whole 2 MiB pages inside [p, p + bytes). Small ranges are left alone.
void advise_huge_pages(const void* p, std::size_t bytes);

/// v.resize(n), with the storage advised for huge pages before its first touch when it grows.
template <class T>
void resize_huge(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) {
    std::vector<T> fresh;
    fresh.reserve(n);
    advise_huge_pages(fresh.data(), n * sizeof(T));
    fresh.assign(v.begin(), v.end());
    v.swap(fresh);
  }
  v.resize(n);
}

}  // namespace fl::analysis
