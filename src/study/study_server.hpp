#pragma once

// lasyn study serve: the participant's page and its API over HTTP (cpp-httplib), on a
// StudyStore. src/study/README.md describes the protocol and the safety model.
#include <functional>
#include <memory>
#include <string>

#include "study/study_store.hpp"

namespace lasyn {

struct StudyServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;       // 0: any free port (tests)
  unsigned threads = 0;  // request threads; 0: 8 per core, for the videos' long transfers
};

class StudyServer {
 public:
  StudyServer(StudyStore& store, const StudyServerOptions& options);
  ~StudyServer();

  // Binds the address; returns the port. Error when it cannot.
  int bind();
  // Serves until stop(), from any thread.
  void run();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lasyn
