#include "analysis/io/crash_point.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace fl::io {

namespace {

struct CrashHook {
  long at = 0;  // 0: never
  bool trace = false;
  long calls = 0;
};

CrashHook read_hook() {
  CrashHook h;
  if (const char* t = std::getenv("FLOWLAYER_CRASH_TRACE")) h.trace = std::string(t) == "1";
  if (const char* a = std::getenv("FLOWLAYER_CRASH_AT")) {
    char* end = nullptr;
    h.at = std::strtol(a, &end, 10);
    if (end == a || *end != '\0' || h.at < 1)
      throw std::invalid_argument(std::string("FLOWLAYER_CRASH_AT must be a whole number >= 1, not '") + a + "'");
  }
  return h;
}

}  // namespace

void crash_point(const char* where) {
  static CrashHook hook = read_hook();
  if (hook.at == 0 && !hook.trace) return;
  ++hook.calls;
  if (hook.trace) std::fprintf(stderr, "crash point %ld: %s\n", hook.calls, where);
  if (hook.calls == hook.at) std::raise(SIGKILL);
}

}  // namespace fl::io
