#include "analysis/io/detail/global_heap.hpp"

#include "analysis/io/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <vector>

namespace fl::io::detail {

namespace {

// The layout with 8-byte lengths (every file flowlayer writes or reads: HDF5's default).
constexpr std::uint64_t kHeaderBytes = 16;   // "GCOL", version, 3 reserved, collection size
constexpr std::uint64_t kObjectHeader = 16;  // index (2), references (2), reserved (4), size (8)

std::uint64_t little_endian(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int k = bytes - 1; k >= 0; --k) v = (v << 8) | p[k];
  return v;
}

/// Walk one collection's objects (`heap`: its bytes, header included) as HDF5 1.10's
/// H5HG__cache_heap_deserialize does; throws where HDF5 would loop or run past the end.
void walk_collection(const std::vector<unsigned char>& heap, std::uint64_t at, const std::string& file) {
  const std::uint64_t end = heap.size();
  std::uint64_t p = kHeaderBytes;
  while (p < end) {
    if (p + kObjectHeader > end) return;  // too small for an object: free space
    const std::uint64_t index = little_endian(&heap[p], 2), size = little_endian(&heap[p + 8], 8);
    const std::uint64_t aligned = size > end ? end + 1 : (size + 7) / 8 * 8;
    const std::uint64_t need = index > 0 ? kObjectHeader + aligned : size;
    if (need == 0 || need > end - p)
      throw InputError(file, 0, fmt::format("global heap at byte {}", at),
                       fmt::format("object {} at byte {} of the collection states a size that {} (collection of {} "
                                   "bytes): the file is damaged",
                                   index, p, need == 0 ? "would never end the walk" : "runs past its end", end),
                       std::to_string(size));
    p += need;
  }
}

/// The collection whose signature is at byte `at`, when it is one: version 1, a size of at least
/// a header, within the file. Empty otherwise.
std::vector<unsigned char> collection_at(std::ifstream& in, std::uint64_t at, std::uint64_t file_size) {
  unsigned char head[kHeaderBytes];
  in.clear();
  in.seekg(static_cast<std::streamoff>(at));
  if (!in.read(reinterpret_cast<char*>(head), sizeof head) || head[4] != 1) return {};
  const std::uint64_t size = little_endian(head + 8, 8);
  if (size < kHeaderBytes || size > file_size - at) return {};
  std::vector<unsigned char> heap(size);
  in.seekg(static_cast<std::streamoff>(at));
  if (!in.read(reinterpret_cast<char*>(heap.data()), static_cast<std::streamsize>(size))) return {};
  return heap;
}

}  // namespace

void check_global_heaps(const std::string& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) return;
  const auto file_size = static_cast<std::uint64_t>(in.tellg());
  constexpr std::uint64_t kBlock = std::uint64_t{1} << 20;
  std::vector<char> block(kBlock + 3);
  std::vector<std::uint64_t> found;
  for (std::uint64_t start = 0; start < file_size; start += kBlock) {
    const std::uint64_t n = std::min<std::uint64_t>(kBlock + 3, file_size - start);  // 3: a signature across blocks
    in.clear();
    in.seekg(static_cast<std::streamoff>(start));
    if (!in.read(block.data(), static_cast<std::streamsize>(n))) return;
    for (const char* p = block.data(); (p = static_cast<const char*>(std::memchr(p, 'G', block.data() + n - p))); ++p)
      if (p + 4 <= block.data() + n && std::memcmp(p, "GCOL", 4) == 0)
        found.push_back(start + static_cast<std::uint64_t>(p - block.data()));
  }
  for (const std::uint64_t at : found) {
    const std::vector<unsigned char> heap = collection_at(in, at, file_size);
    if (!heap.empty()) walk_collection(heap, at, file);
  }
}

}  // namespace fl::io::detail
