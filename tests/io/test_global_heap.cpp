// The HDF5 global heap check (analysis/io/detail/global_heap.hpp): damaged collections that make
// HDF5 1.10.8 loop forever or read past a collection are refused before HDF5 opens the file, by
// every reader of run files and state files; the committed seeds of the fuzz harnesses read.
#include "analysis/io/error.hpp"
#include "analysis/io/provenance.hpp"
#include "analysis/io/runfile.hpp"
#include "analysis/io/state_file.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <functional>
#include <string>

namespace {

using fl::InputError;
using fl::io::test::data;

std::uint64_t le64(const std::string& b, std::size_t at) {
  std::uint64_t v = 0;
  for (int k = 7; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(k)]);
  return v;
}
void put_le64(std::string& b, std::size_t at, std::uint64_t v) {
  for (int k = 0; k < 8; ++k) b[at + static_cast<std::size_t>(k)] = static_cast<char>((v >> (8 * k)) & 0xff);
}

/// The byte offset (in the file) of the object header of the collection at `gcol` whose index is
/// `want` (0: the free space at its end), walked by the format's own rule (HDF5 file format
/// specification, "Global Heap": 16-byte collection header; objects of a 16-byte header and data
/// padded to 8 bytes).
std::size_t object_at(const std::string& b, std::size_t gcol, unsigned want) {
  const std::uint64_t size = le64(b, gcol + 8);
  std::size_t p = 16;
  while (p + 16 <= size) {
    const unsigned index = static_cast<unsigned char>(b[gcol + p]) | (static_cast<unsigned char>(b[gcol + p + 1]) << 8);
    if (index == want) return gcol + p;
    p += 16 + (le64(b, gcol + p + 8) + 7) / 8 * 8;
  }
  return std::string::npos;
}

class GlobalHeap : public fl::io::test::TempDir {
 protected:
  /// `seed` with one object's size replaced; the damaged copy's path, and the collection's offset.
  std::filesystem::path damaged(const std::string& seed, unsigned index, std::uint64_t size, std::size_t& gcol) {
    std::string b = read_text(data("hdf5/" + seed));
    gcol = b.find("GCOL");
    EXPECT_NE(gcol, std::string::npos);
    const std::size_t obj = object_at(b, gcol, index);
    EXPECT_NE(obj, std::string::npos) << "object " << index;
    put_le64(b, obj + 8, size);
    const auto p = tmp("damaged_" + seed);
    write_text(p, b);
    return p;
  }
  static void expect_refused(const std::function<void()>& read, std::size_t gcol, const char* what) {
    try {
      read();
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "global heap at byte " + std::to_string(gcol)) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
};

TEST_F(GlobalHeap, TheCommittedSeedsAreValidFiles) {
  auto r = fl::io::open_run_file(data("hdf5/run_one_frame_fields.h5"));
  fl::analysis::Frame f;
  ASSERT_TRUE(r->next(f));
  EXPECT_EQ(f.size(), 19u);  // h5ls: every dataset of /frames/000000 has 19 rows
  EXPECT_TRUE(f.force.has_value());
  EXPECT_EQ(fl::io::open_run_file(data("hdf5/run_two_frames.h5"))->frame_count(), 2);
  EXPECT_EQ(fl::io::read_state_file(data("hdf5/checkpoint_filling.ckpt"), "flowlayer-state").get_text("kind"),
            "checkpoint");
  EXPECT_EQ(fl::io::read_state_file(data("hdf5/bed.h5"), "flowlayer-state").get_text("kind"), "bed");
}

// A free-space object of size 0: HDF5 1.10.8's walk never advances (the process hung).
TEST_F(GlobalHeap, AFreeSpaceObjectOfSizeZeroIsRefusedByEveryReader) {
  std::size_t gcol = 0;
  const auto run = damaged("run_one_frame_fields.h5", 0, 0, gcol);
  expect_refused([&] { (void)fl::io::open_run_file(run); }, gcol, "would never end the walk");
  expect_refused([&] { (void)fl::io::read_provenance(run); }, gcol, "would never end the walk");
  expect_refused([&] { (void)fl::io::RunFileWriter::resume(run, -1); }, gcol, "would never end the walk");
  const auto state = damaged("checkpoint_filling.ckpt", 0, 0, gcol);
  expect_refused([&] { (void)fl::io::read_state_file(state, "flowlayer-state"); }, gcol, "would never end the walk");
}

TEST_F(GlobalHeap, AnObjectLargerThanItsCollectionIsRefused) {
  std::size_t gcol = 0;
  const auto run = damaged("run_one_frame_fields.h5", 1, std::uint64_t{1} << 40, gcol);
  expect_refused([&] { (void)fl::io::open_run_file(run); }, gcol, "runs past its end");
}

// The input of fuzz_runfile that hung HDF5 (a mutated run_one_frame_fields.h5) is refused.
TEST_F(GlobalHeap, TheFuzzInputThatHungTheRunFileReaderIsRefused) {
  try {
    auto r = fl::io::open_run_file(data("hdf5/fuzz_global_heap_loop_run.h5"));
    fl::analysis::Frame f;
    while (r->next(f)) {
    }
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field().rfind("global heap at byte ", 0), 0u) << e.what();
  }
}

}  // namespace
