#include "sim/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace fl::sim {

Progress::Progress(std::string label, double total, std::string unit, std::FILE* out)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      out_(out),
      tty_(out != nullptr && isatty(fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_),
      interval_s_(tty_ ? 0.25 : 10.0) {}

void Progress::update(double done, long long steps) {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_s_) return;
  last_ = now;
  print(done, steps, false);
}

void Progress::finish(double done, long long steps) { print(done, steps, true); }

void Progress::print(double done, long long steps, bool final) {
  if (out_ == nullptr) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double frac = total_ > 0.0 ? std::clamp(done / total_, 0.0, 1.0) : 1.0;
  const double rate = elapsed > 0.0 ? static_cast<double>(steps - steps0_) / elapsed : 0.0;
  // ETA from the rate of this process's own work (a resumed run started at done0_).
  const double here = total_ > done0_ ? std::clamp((done - done0_) / (total_ - done0_), 0.0, 1.0) : 1.0;
  const double eta = here > 0.0 ? elapsed * (1.0 - here) / here : 0.0;
  char eta_s[32];
  if (here <= 0.0) {
    std::snprintf(eta_s, sizeof eta_s, "--");
  } else {
    const long e = std::lround(eta);
    std::snprintf(eta_s, sizeof eta_s, "%ld:%02ld:%02ld", e / 3600, (e / 60) % 60, e % 60);
  }
  if (tty_) {
    constexpr int width = 30;
    const int fill = static_cast<int>(frac * width);
    std::string bar(static_cast<std::size_t>(fill), '#');
    bar.resize(width, '.');
    std::fprintf(out_, "\r%s [%s] %5.1f%%  %.4g/%.4g %s  %.0f steps/s  ETA %s   ", label_.c_str(), bar.c_str(),
                 100.0 * frac, done, total_, unit_.c_str(), rate, eta_s);
    if (final) std::fputc('\n', out_);
  } else {
    std::fprintf(out_, "%s: %5.1f%%  %.4g/%.4g %s  %.0f steps/s  elapsed %.0f s  ETA %s\n", label_.c_str(),
                 100.0 * frac, done, total_, unit_.c_str(), rate, elapsed, eta_s);
  }
  std::fflush(out_);
}

}  // namespace fl::sim
