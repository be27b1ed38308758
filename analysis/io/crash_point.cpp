#include "analysis/io/crash_point.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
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
    if (end == a || *end != '\0' || h.at < 1) {
      std::fprintf(stderr, "flowlayer: error: FLOWLAYER_CRASH_AT must be a whole number >= 1, not '%s'\n", a);
      std::_Exit(2);
    }
  }
  return h;
}

// Read when the program starts, so that a bad value ends it before anything is written.
CrashHook hook = read_hook();

}  // namespace

void crash_point(const char* where) {
  if (hook.at == 0 && !hook.trace) return;
  ++hook.calls;
  if (hook.trace) std::fprintf(stderr, "crash point %ld: %s\n", hook.calls, where);
  if (hook.calls == hook.at) std::raise(SIGKILL);
}

}  // namespace fl::io
