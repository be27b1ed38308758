// Fuzz harness: the gzip path of the LIGGGHTS/LAMMPS dump reader. The first byte chooses how
// the rest reaches the reader as a .gz file: odd, compressed here by zlib (a valid gzip stream
// of fuzzed dump text, so the parser behind zlib is explored); even, as they are (damaged gzip
// streams, truncations, the seeds' own .gz files). Every frame returned must be valid; the only
// acceptable refusal is fl::InputError.
#include "analysis/io/error.hpp"
#include "analysis/io/liggghts.hpp"
#include "fuzz_input.hpp"

#include <zlib.h>

#include <vector>

namespace {

/// `size` bytes as one gzip member (deflateInit2 with windowBits 15 + 16 writes gzip's framing).
std::vector<std::uint8_t> gzip(const std::uint8_t* data, std::size_t size) {
  z_stream z{};
  if (deflateInit2(&z, 1, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) __builtin_trap();
  std::vector<std::uint8_t> out(deflateBound(&z, static_cast<uLong>(size)) + 32);
  z.next_in = const_cast<Bytef*>(data);
  z.avail_in = static_cast<uInt>(size);
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  if (deflate(&z, Z_FINISH) != Z_STREAM_END) __builtin_trap();
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool compress = (data[0] & 1U) != 0;
  const std::vector<std::uint8_t> bytes = compress ? gzip(data + 1, size - 1) : std::vector(data + 1, data + size);
  const auto path = fl::fuzz::as_file(bytes.data(), bytes.size(), ".liggghts.gz");
  fl::io::ReadOptions options;
  options.density = 2500.0;  // so that dumps without a mass column are read too
  try {
    auto reader = fl::io::open_liggghts_dump(path, options);
    fl::analysis::Frame frame;
    while (reader->next(frame)) frame.validate("fuzz");
  } catch (const fl::InputError&) {
  }
  return 0;
}
