#include "tests/support/command.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <stdexcept>

#include "core/files.hpp"

namespace lasyn::testing_support {
namespace {

// Reads both pipes until each reaches its end, whichever the program fills first, so that a
// program writing much to one of them never blocks on the other.
void read_until_closed(int out_fd, int err_fd, std::string& out, std::string& err) {
  std::array<pollfd, 2> fds{{{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}}};
  const std::array<std::string*, 2> sinks{&out, &err};
  std::array<char, 65536> buffer;
  for (int open = 2; open > 0;) {
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("poll failed while reading a command's output");
    }
    for (std::size_t k = 0; k < fds.size(); ++k) {
      if (fds[k].fd < 0 || fds[k].revents == 0) continue;
      const ssize_t n = ::read(fds[k].fd, buffer.data(), buffer.size());
      if (n > 0) {
        sinks[k]->append(buffer.data(), static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[k].fd);
        fds[k].fd = -1;  // poll skips it from now on
        --open;
      }
    }
  }
}

int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

CommandResult run_command(const std::string& command) {
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) throw std::runtime_error("no pipe for " + command);
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(out_pipe[0]), ::close(out_pipe[1]);
    throw std::runtime_error("no pipe for " + command);
  }
  const char* line = command.c_str();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec: the test process has threads.
    ::dup2(out_pipe[1], STDOUT_FILENO);
    ::dup2(err_pipe[1], STDERR_FILENO);
    ::execl("/bin/sh", "sh", "-c", line, static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(out_pipe[1]), ::close(err_pipe[1]);
  if (pid < 0) {
    ::close(out_pipe[0]), ::close(err_pipe[0]);
    throw std::runtime_error("cannot fork for " + command);
  }
  CommandResult result;
  read_until_closed(out_pipe[0], err_pipe[0], result.out, result.err);
  result.exit_code = wait_for(pid);
  return result;
}

std::string run_checked(const std::string& command) {
  CommandResult r = run_command(command);
  if (r.exit_code != 0) {
    // Some tools report on stdout; a binary stdout is cut short.
    const std::string why = r.err.empty() ? r.out.substr(0, 2000) : r.err;
    throw std::runtime_error(command + " failed (status " + std::to_string(r.exit_code) +
                             "): " + why);
  }
  return std::move(r.out);
}

std::string shell_quoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

CommandResult run_python_script(const std::filesystem::path& file, const std::string& script,
                                const std::vector<std::filesystem::path>& arguments) {
  write_file(file, script);
  std::string command = "/usr/bin/python3 " + shell_quoted(file.string());
  for (const auto& argument : arguments) command += " " + shell_quoted(argument.string());
  return run_command(command);
}

}  // namespace lasyn::testing_support
