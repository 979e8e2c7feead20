#pragma once

// `lasyn study serve` running beside a test, on a free loopback port: started in the
// constructor (which returns once the server listens), stopped with SIGTERM in the destructor,
// or killed at any moment with kill(SIGKILL) for the fault tests. Its standard output, the
// participants' log, goes to a file.
#include <sys/types.h>

#include <filesystem>
#include <string>

namespace lasyn::testing_support {

class StudyServerProcess {
 public:
  StudyServerProcess(const std::filesystem::path& study, const std::filesystem::path& log,
                     unsigned threads = 0);
  ~StudyServerProcess();
  StudyServerProcess(const StudyServerProcess&) = delete;
  StudyServerProcess& operator=(const StudyServerProcess&) = delete;

  int port() const { return port_; }
  std::string url() const;  // "http://127.0.0.1:PORT"
  // Sends `signal` and waits for the process to end; returns its wait status.
  int kill(int signal);
  std::string log() const;

 private:
  std::filesystem::path log_;
  pid_t pid_ = -1;
  int port_ = 0;
};

}  // namespace lasyn::testing_support
