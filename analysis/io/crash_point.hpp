// flowlayer — a test hook for crash safety: the run-file and state-file writers call
// crash_point() at every step whose interruption leaves another state on disk (a file half
// written, written but not synced, synced but not renamed, renamed; each frame copied into the
// final file; each removal). With the environment variable FLOWLAYER_CRASH_AT=N the process
// kills itself with SIGKILL at the N-th call, exactly as `kill -9` would; with
// FLOWLAYER_CRASH_TRACE=1 every call is printed to stderr ("crash point N: WHERE"). Without
// either variable a call costs one branch. A value of FLOWLAYER_CRASH_AT that is not a whole
// number >= 1 ends the process when it starts, with a message naming it and exit status 2.
#pragma once

namespace fl::io {

void crash_point(const char* where);

}  // namespace fl::io
