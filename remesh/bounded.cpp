#include "remesh/bounded.h"

#include "core/errors.h"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

namespace ecgtwin::remesh {

namespace {
void write_all(int fd, const std::string& s) {
  size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += size_t(n);
  }
}
} // namespace

std::string run_bounded(const std::string& what, double seconds,
                        const std::function<std::string()>& work) {
  int fd[2];
  if (::pipe(fd) != 0) throw AlgorithmError(what + ": cannot create a pipe: " + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd[0]), ::close(fd[1]);
    throw AlgorithmError(what + ": cannot fork: " + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fd[0]);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 1), ::dup2(null, 2);
    std::string out;
    char status = 0;
    try {
      out = work();
    } catch (const std::exception& e) {
      status = 1, out = e.what();
    } catch (...) {
      status = 1, out = "unknown exception";
    }
    write_all(fd[1], std::string(1, status) + out);
    ::close(fd[1]);
    ::_exit(0);
  }
  ::close(fd[1]);
  std::string data;
  const auto start = std::chrono::steady_clock::now();
  bool timed_out = false;
  char buf[1 << 16];
  for (;;) {
    int wait_ms = -1;
    if (seconds > 0) {
      const double left = seconds - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (left <= 0) { timed_out = true; break; }
      wait_ms = int(left * 1000) + 1;
    }
    pollfd p{fd[0], POLLIN, 0};
    const int r = ::poll(&p, 1, wait_ms);
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) continue; // re-check the time
    const ssize_t n = ::read(fd[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    data.append(buf, size_t(n));
  }
  ::close(fd[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {}
  char line[160];
  if (timed_out) {
    std::snprintf(line, sizeof line, "%s: timed out after %.0f s", what.c_str(), seconds);
    throw AlgorithmError(line);
  }
  if (WIFSIGNALED(st)) throw AlgorithmError(what + ": crashed (signal " + std::to_string(WTERMSIG(st)) + ", " + strsignal(WTERMSIG(st)) + ")");
  if (data.empty()) throw AlgorithmError(what + ": the worker ended without a result");
  if (data[0] != 0) throw AlgorithmError(what + ": " + data.substr(1));
  return data.substr(1);
}

} // namespace ecgtwin::remesh
