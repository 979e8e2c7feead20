#include "tests/support/study_server_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <regex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/files.hpp"
#include "tests/support/lasyn_program.hpp"

namespace lasyn::testing_support {

StudyServerProcess::StudyServerProcess(const std::filesystem::path& study,
                                       const std::filesystem::path& log, unsigned threads)
    : log_(log) {
  const std::string binary = lasyn_binary().string(), dir = study.string(),
                    thread_count = std::to_string(threads);
  std::vector<const char*> argv = {binary.c_str(),       "study",    "serve",       "--study",
                                   dir.c_str(),          "--listen", "127.0.0.1:0", "--threads",
                                   thread_count.c_str(), nullptr};
  const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out < 0) throw std::runtime_error("cannot write " + log.string());
  pid_ = ::fork();
  if (pid_ == 0) {
    ::dup2(out, STDOUT_FILENO);
    ::dup2(out, STDERR_FILENO);
    ::execv(argv[0], const_cast<char* const*>(argv.data()));
    ::_exit(127);
  }
  ::close(out);
  if (pid_ < 0) throw std::runtime_error("cannot fork the study server");
  // The server prints its address once it listens.
  const std::regex address(R"(http://127\.0\.0\.1:(\d+)/)");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    std::smatch match;
    const std::string text = read_file(log);
    if (std::regex_search(text, match, address)) {
      port_ = std::stoi(match[1]);
      return;
    }
    if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
      pid_ = -1;
      throw std::runtime_error("the study server ended at once: " + text);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(SIGKILL);
  throw std::runtime_error("the study server did not start within 60 s");
}

StudyServerProcess::~StudyServerProcess() {
  if (pid_ > 0) kill(SIGTERM);
}

std::string StudyServerProcess::url() const { return "http://127.0.0.1:" + std::to_string(port_); }

int StudyServerProcess::kill(int signal) {
  if (pid_ <= 0) return -1;
  ::kill(pid_, signal);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  return status;
}

std::string StudyServerProcess::log() const { return read_file(log_); }

}  // namespace lasyn::testing_support
