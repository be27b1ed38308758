#include "sim/campaign/runner.hpp"

#include "analysis/io/error.hpp"
#include "sim/campaign/json_file.hpp"
#include "sim/campaign/record.hpp"
#include "sim/setup_io.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <stdexcept>
#include <thread>

namespace fl::sim::campaign {

namespace fs = std::filesystem;

namespace {

std::atomic<int> g_stop{0};
extern "C" void on_runner_signal(int sig) { g_stop = sig; }

/// SIGINT and SIGTERM set g_stop without SA_RESTART, so the runner's wait returns and it can stop
/// its workers; the old handlers come back on destruction.
class StopHandlers {
 public:
  StopHandlers() {
    struct sigaction sa {};
    sa.sa_handler = on_runner_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopHandlers() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopHandlers(const StopHandlers&) = delete;
  StopHandlers& operator=(const StopHandlers&) = delete;
  StopHandlers(StopHandlers&&) = delete;
  StopHandlers& operator=(StopHandlers&&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

/// The directory lock: one runner per campaign directory (released when the process ends).
class DirLock {
 public:
  explicit DirLock(const fs::path& dir) {
    const fs::path file = dir / ".runner.lock";
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT, 0644);
    if (fd_ < 0) throw std::runtime_error(file.string() + ": cannot open: " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError(dir.string(), 0, "--dir", "another campaign runner is working in this directory");
    }
  }
  ~DirLock() { ::close(fd_); }
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  DirLock(DirLock&&) = delete;
  DirLock& operator=(DirLock&&) = delete;

 private:
  int fd_ = -1;
};

/// fork + exec `exe campaign exec DIR ID`, output appended to runs/ID/log.txt; the worker gets
/// SIGTERM when the runner dies (so a SIGKILLed runner leaves checkpoints, not orphans).
pid_t spawn_worker(const fs::path& exe, const fs::path& dir, const std::string& id) {
  const std::string e = exe.string(), d = dir.string(), log = (dir / "runs" / id / "log.txt").string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("cannot start a worker: ") + std::strerror(errno));
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(143);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    std::signal(SIGINT, SIG_IGN);  // Ctrl-C reaches the runner, which stops the workers itself
    std::signal(SIGTERM, SIG_DFL);
    ::execl(e.c_str(), e.c_str(), "campaign", "exec", d.c_str(), id.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

bool is_done(const fs::path& run_dir, bool retry_failed) {
  const auto r = read_record(run_dir);
  return r && (r->status == "done" || !retry_failed);
}

/// The same setup under this build's binding: both texts read back and written again, so a run
/// prepared before a setup key existed (its text lacks the key: the default) is the same run.
bool same_setup(const std::string& a, const std::string& b, const std::string& where) {
  if (text_hash(a) == text_hash(b)) return true;
  try {
    return to_toml(read_setup(a, where)) == to_toml(read_setup(b, where));
  } catch (const InputError&) {
    return false;
  }
}

int default_workers() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

}  // namespace

std::vector<std::string> check_prepared(const fs::path& dir, const std::vector<Task>& tasks) {
  std::vector<std::string> missing;
  for (const Task& t : tasks) {
    const fs::path rd = dir / "runs" / t.id;
    if (!fs::exists(rd / "task.json")) {
      missing.push_back(t.id);
      continue;
    }
    const Task old = read_task(rd);
    if (!same_setup(old.setup_toml, t.setup_toml, (rd / "setup.toml").string()) || old.factors != t.factors ||
        old.seed != t.seed)
      throw InputError((rd / "task.json").string(), 0, "run_id",
                       "holds another campaign's run of this id (its setup or factors differ): use another --dir",
                       t.id);
  }
  return missing;
}

void prepare(const fs::path& dir, const std::vector<Task>& tasks) {
  fs::create_directories(dir / "runs");
  const std::vector<std::string> missing = check_prepared(dir, tasks);
  std::string ids;
  for (const Task& t : tasks) {
    if (std::find(missing.begin(), missing.end(), t.id) != missing.end()) write_task(dir / "runs" / t.id, t);
    ids += t.id + "\n";
  }
  write_text_atomic(dir / "ids.txt", ids);
}

std::vector<std::string> run_ids(const fs::path& dir) {
  std::ifstream in(dir / "ids.txt");
  if (!in) throw InputError((dir / "ids.txt").string(), 0, "--dir", "is not a prepared campaign directory");
  std::vector<std::string> ids;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) ids.push_back(line);
  return ids;
}

RunnerResult run_campaign(const fs::path& dir, const RunnerOptions& o) {
  const DirLock lock(dir);
  const fs::path exe = o.exe.empty() ? fs::read_symlink("/proc/self/exe") : o.exe;
  const int workers = o.workers > 0 ? o.workers : default_workers();
  std::deque<std::string> queue;
  for (const auto& id : run_ids(dir))
    if (!is_done(dir / "runs" / id, o.retry_failed)) queue.push_back(id);
  if (o.retry_failed)
    for (const auto& id : queue) fs::remove(dir / "runs" / id / "record.json");
  g_stop = 0;
  const StopHandlers handlers;
  std::map<pid_t, std::string> running;
  std::map<std::string, int> interruptions;
  RunnerResult res;
  const auto start_more = [&] {
    while (g_stop == 0 && static_cast<int>(running.size()) < workers && !queue.empty()) {
      const std::string id = queue.front();
      queue.pop_front();
      running[spawn_worker(exe, dir, id)] = id;
      if (!o.quiet) fmt::print("campaign: started {}\n", id);
    }
  };
  start_more();
  bool forwarded = false;
  while (!running.empty()) {
    if (g_stop != 0 && !forwarded) {
      for (const auto& [pid, id] : running) ::kill(pid, SIGTERM);
      forwarded = true;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::string id = it->second;
    running.erase(it);
    const auto rec = read_record(dir / "runs" / id);
    if (rec && rec->status == "done") {
      if (!o.quiet) fmt::print("campaign: done {}\n", id);
    } else if (rec) {
      if (!o.quiet) fmt::print("campaign: FAILED {}: {}\n", id, rec->error);
    } else if (g_stop == 0 && ++interruptions[id] < o.max_interruptions_per_run) {
      queue.push_back(id);  // stopped by someone else: continue it from its checkpoint
    }
    start_more();
  }
  const Status s = campaign_status(dir);
  res.done = s.done;
  res.failed = s.failed;
  res.pending = s.resumable + s.not_started;
  res.interrupted = g_stop != 0;
  return res;
}

Status campaign_status(const fs::path& dir) {
  Status s;
  for (const auto& id : run_ids(dir)) {
    const fs::path rd = dir / "runs" / id;
    ++s.total;
    const auto r = read_record(rd);
    if (r && r->status == "done") {
      ++s.done;
    } else if (r) {
      ++s.failed;
    } else if (fs::exists(rd / "run.h5.ckpt")) {
      ++s.resumable;
    } else {
      ++s.not_started;
    }
  }
  return s;
}

}  // namespace fl::sim::campaign
