#include "sim/provenance.hpp"

#include "sim/build_info.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <ctime>

namespace fl::sim {

io::Provenance run_provenance(const dem::System& sys, const std::string& command) {
  io::Provenance p;
  p.version = std::string(build::version());
  p.commit = std::string(build::commit());
  p.command = command;
  p.threads = sys.config().threads > 0 ? sys.config().threads : omp_get_max_threads();
  p.simd_kernel = sys.pair_kernel();
  p.simd_lanes = std::strcmp(sys.pair_kernel(), "avx2") == 0 ? 4 : 1;
  p.native_build = build::native();
  p.compile_flags = std::string(build::compile_flags());
  p.avx2_kernel_flags = std::string(build::avx2_kernel_flags());
  p.compiler = std::string(build::compiler());
  p.dt = sys.dt();
  p.host = host_name();
  p.date_utc = utc_now_iso8601();
  return p;
}

std::string utc_now_iso8601() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  return fmt::format("{:%Y-%m-%dT%H:%M:%SZ}", tm);
}

std::string host_name() {
  std::array<char, 256> buf{};
  if (gethostname(buf.data(), buf.size() - 1) != 0 || buf[0] == '\0') return "unknown";
  return buf.data();
}

}  // namespace fl::sim
