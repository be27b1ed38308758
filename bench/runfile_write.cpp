// bench_runfile_write PARTICLES FRAMES: the run-file writer's cost — append() (one frame file
// built in memory, written, synced, renamed) and close() (the complete file built from the frame
// files in memory, written, synced, renamed) — on frames of uniform random values (deflate gains
// little on them: about the paper drum's file size per frame). Writes bench_runfile.h5 in the
// working directory and removes it. doc/runfile.md, "Crash safety".
#include "analysis/io/runfile.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

namespace {

long positive(const char* text, const char* what) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < 1) {
    std::fprintf(stderr, "bench_runfile_write: %s '%s': must be a whole number >= 1\n", what, text);
    std::exit(2);
  }
  return v;
}

fl::analysis::Frame random_frame(long n) {
  fl::analysis::Frame f;
  f.resize(static_cast<std::size_t>(n), true);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-0.04, 0.04);
  for (Eigen::Index i = 0; i < n; ++i) {
    f.id[static_cast<std::size_t>(i)] = i;
    for (int c = 0; c < 3; ++c) {
      f.position(i, c) = u(rng);
      f.velocity(i, c) = u(rng);
      (*f.angular_velocity)(i, c) = u(rng);
    }
    f.diameter[i] = 1e-3;
    f.mass[i] = 1e-6;
    f.material[static_cast<std::size_t>(i)] = 0;
  }
  return f;
}

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: bench_runfile_write PARTICLES FRAMES\n");
    return 2;
  }
  const long n = positive(argv[1], "PARTICLES"), frames = positive(argv[2], "FRAMES");
  fl::analysis::Frame f = random_frame(n);
  fl::analysis::SetupMeta setup;
  setup.kind = "drum";
  const std::filesystem::path out = "bench_runfile.h5";
  auto t0 = std::chrono::steady_clock::now();
  fl::io::RunFileWriter w(out, setup);
  for (long k = 0; k < frames; ++k) {
    f.time = 0.05 * static_cast<double>(k);
    f.step = k;
    w.append(f);
  }
  const double append_s = since(t0);
  t0 = std::chrono::steady_clock::now();
  w.close();
  const double close_s = since(t0);
  const auto bytes = std::filesystem::file_size(out);
  std::printf("%ld frames of %ld particles: append %.1f ms per frame, close %.2f s, run file %.1f MB\n", frames, n,
              1e3 * append_s / static_cast<double>(frames), close_s, static_cast<double>(bytes) / 1e6);
  std::filesystem::remove(out);
  std::filesystem::remove(fl::io::xdmf_sidecar_path(out));
  return 0;
}
