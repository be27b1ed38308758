// flowlayer sim — progress on long work: a bar on a terminal, periodic lines otherwise.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace fl::sim {

class Progress {
 public:
  /// total: the amount of work (e.g. simulated seconds); unit: how it is printed ("s");
  /// out: where it is printed, nullptr for nowhere.
  Progress(std::string label, double total, std::string unit, std::FILE* out = stderr);
  /// Report that `done` of `total` is complete after `steps` integration steps (or items).
  void update(double done, long long steps);
  /// Print the final line.
  void finish(double done, long long steps);
  /// Work already done before this process started (a resumed run): rate and ETA count
  /// only what is done from here on.
  void resume_from(double done, long long steps) {
    done0_ = done;
    steps0_ = steps;
  }

 private:
  void print(double done, long long steps, bool final);
  std::string label_, unit_;
  double total_;
  std::FILE* out_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
  double interval_s_;
  double done0_ = 0.0;
  long long steps0_ = 0;
};

}  // namespace fl::sim
