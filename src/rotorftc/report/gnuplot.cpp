#include "rotorftc/report/gnuplot.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string_view>

extern char** environ;

namespace rotorftc::report {
namespace {

bool is_executable_file(const std::filesystem::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

std::string gnuplot_command(const std::string& requested) {
  if (!requested.empty()) return requested;
  if (const char* env = std::getenv(kGnuplotEnvVar); env != nullptr && *env != '\0') return env;
  return "gnuplot";
}

std::optional<std::filesystem::path> find_executable(const std::string& command) {
  if (command.empty()) return std::nullopt;
  if (command.find('/') != std::string::npos) {
    if (is_executable_file(command)) return std::filesystem::path(command);
    return std::nullopt;
  }
  const char* path_env = std::getenv("PATH");
  const std::string_view path = path_env != nullptr ? path_env : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  for (;;) {
    const auto colon = path.find(':', start);
    const auto dir = path.substr(start, colon == std::string_view::npos ? colon : colon - start);
    const auto candidate =
        (dir.empty() ? std::filesystem::path(".") : std::filesystem::path(dir)) / command;
    if (is_executable_file(candidate)) return candidate;
    if (colon == std::string_view::npos) break;
    start = colon + 1;
  }
  return std::nullopt;
}

namespace {

// The gnuplot processes this process is running, for the termination handler: a slot holds a
// pid or 0. Lock-free atomics, so the handler may read and clear them.
constexpr int kMaxChildren = 128;
std::atomic<pid_t> g_children[kMaxChildren];
static_assert(std::atomic<pid_t>::is_always_lock_free);

int register_child(pid_t pid) {
  for (int i = 0; i < kMaxChildren; ++i) {
    pid_t free_slot = 0;
    if (g_children[i].compare_exchange_strong(free_slot, pid)) return i;
  }
  return -1;  // more than kMaxChildren at once: only PR_SET_PDEATHSIG covers this one
}

// SIGTERM, SIGINT, SIGHUP: every child is killed and reaped, then the process ends by the same
// signal (its default action), so that nothing it started outlives it.
void kill_children_and_exit(int sig) {
  const int saved = errno;
  for (auto& slot : g_children) {
    const pid_t pid = slot.exchange(0);
    if (pid <= 0) continue;
    ::kill(pid, SIGKILL);
    while (::waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
  errno = saved;
}

constexpr int kTerminationSignals[] = {SIGTERM, SIGINT, SIGHUP};

// In the child between fork and exec (async-signal-safe calls only): die with the parent, the
// default signal dispositions and the parent's mask, stdin and stdout on /dev/null, stderr into
// the pipe; on a failed exec its errno goes to `status_fd`.
[[noreturn]] void exec_child(pid_t parent, const sigset_t& mask, int err_fd, int status_fd,
                             const char* exe, char* const argv[]) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);  // the parent died before the prctl
  for (const int sig : kTerminationSignals) ::signal(sig, SIG_DFL);
  ::pthread_sigmask(SIG_SETMASK, &mask, nullptr);
  const int null_in = ::open("/dev/null", O_RDONLY);
  const int null_out = ::open("/dev/null", O_WRONLY);
  int err = 0;
  if (null_in < 0 || null_out < 0 || ::dup2(null_in, 0) < 0 || ::dup2(null_out, 1) < 0 ||
      ::dup2(err_fd, 2) < 0)
    err = errno;
  if (err == 0) {
    ::execve(exe, argv, environ);
    err = errno;
  }
  [[maybe_unused]] const ssize_t n = ::write(status_fd, &err, sizeof err);
  ::_exit(127);
}

// Waits for the child without reaping it, then reaps it unless the termination handler took it.
int wait_child(pid_t pid, int slot) {
  siginfo_t info{};
  while (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) < 0 && errno == EINTR) {
  }
  if (slot >= 0 && g_children[slot].exchange(0) != pid) return -1;  // reaped by the handler
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return status;
}

std::string read_all(int fd) {
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      out.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      return out;
    }
  }
}

}  // namespace

void kill_children_on_termination_signals() {
  struct sigaction sa {};
  sa.sa_handler = kill_children_and_exit;
  sigemptyset(&sa.sa_mask);
  for (const int sig : kTerminationSignals) sigaddset(&sa.sa_mask, sig);
  for (const int sig : kTerminationSignals) ::sigaction(sig, &sa, nullptr);
}

GnuplotRun run_gnuplot(const std::filesystem::path& executable,
                       const std::filesystem::path& script) {
  GnuplotRun run;
  int err_pipe[2] = {-1, -1}, status_pipe[2] = {-1, -1};
  if (::pipe2(err_pipe, O_CLOEXEC) != 0 || ::pipe2(status_pipe, O_CLOEXEC) != 0) {
    run.stderr_text = std::string("cannot create a pipe: ") + std::strerror(errno);
    for (const int fd : {err_pipe[0], err_pipe[1], status_pipe[0], status_pipe[1]})
      if (fd >= 0) ::close(fd);
    return run;
  }
  std::string exe = executable.string();
  std::string arg = script.string();
  char* argv[] = {exe.data(), arg.data(), nullptr};
  // Signals are blocked from the fork until the child is registered (and, in the child, until
  // its handlers are reset): a termination signal never misses a child nor runs in one.
  sigset_t all, old;
  sigfillset(&all);
  ::pthread_sigmask(SIG_SETMASK, &all, &old);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) exec_child(parent, old, err_pipe[1], status_pipe[1], exe.c_str(), argv);
  const int fork_errno = errno;
  const int slot = pid > 0 ? register_child(pid) : -1;
  ::pthread_sigmask(SIG_SETMASK, &old, nullptr);
  ::close(err_pipe[1]);
  ::close(status_pipe[1]);
  if (pid < 0) {
    ::close(err_pipe[0]);
    ::close(status_pipe[0]);
    run.stderr_text = "cannot start " + exe + ": " + std::strerror(fork_errno);
    return run;
  }
  run.stderr_text = read_all(err_pipe[0]);
  ::close(err_pipe[0]);
  const std::string exec_status = read_all(status_pipe[0]);
  ::close(status_pipe[0]);
  const int status = wait_child(pid, slot);
  if (exec_status.size() == sizeof(int)) {
    int err = 0;
    std::memcpy(&err, exec_status.data(), sizeof err);
    run.stderr_text = "cannot start " + exe + ": " + std::strerror(err);
    return run;
  }
  run.started = true;
  if (status < 0) return run;
  if (WIFEXITED(status))
    run.exit_code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status))
    run.stderr_text += "\nkilled by signal " + std::to_string(WTERMSIG(status));
  return run;
}

}  // namespace rotorftc::report
