#include "cli/study_command.hpp"

#include <fmt/format.h>
#include <pthread.h>

#include <csignal>
#include <cstdio>
#include <ctime>
#include <memory>
#include <thread>

#include "cli/study_analyse_command.hpp"
#include "cli/study_power_command.hpp"
#include "cli/study_simulate_command.hpp"
#include "cli/threads_flag.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"
#include "study/study_export.hpp"
#include "study/study_init.hpp"
#include "study/study_server.hpp"
#include "study/study_status.hpp"

namespace lasyn {
namespace {

struct StudyArguments {
  std::string stimuli, study, design, out, listen = "127.0.0.1:8080";
  unsigned threads = 0;
};

void init(const StudyArguments& a) {
  StudyInitOptions options{a.stimuli, a.study};
  if (!a.design.empty()) options.design = parse_study_design(read_file(a.design), a.design);
  const ThreadLimit limit(a.threads);
  std::fputs(format_study_init_summary(init_study(options)).c_str(), stdout);
}

StudyServerOptions listen_address(const std::string& listen) {
  const std::size_t colon = listen.rfind(':');
  StudyServerOptions options;
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no port");
    std::size_t used = 0;
    options.port = std::stoi(listen.substr(colon + 1), &used);
    if (used != listen.size() - colon - 1 || options.port < 0 || options.port > 65535)
      throw std::invalid_argument("bad port");
  } catch (const std::exception&) {
    throw Error(fmt::format("--listen {}: expected HOST:PORT, e.g. 127.0.0.1:8080", listen));
  }
  options.host = listen.substr(0, colon);
  if (options.host.size() > 2 && options.host.front() == '[')
    options.host = options.host.substr(1, options.host.size() - 2);
  return options;
}

// One line per participant event, stamped, on standard output (a log a researcher can keep).
void log_event(const ParticipantEvent& event) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  fmt::print("{:04}-{:02}-{:02} {:02}:{:02}:{:02} participant {}: {}\n", utc.tm_year + 1900,
             utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, event.participant,
             event.what);
  std::fflush(stdout);
}

void serve(const StudyArguments& a) {
  StudyServerOptions options = listen_address(a.listen);
  options.threads = a.threads;
  StudyStore store(a.study);
  store.on_event(log_event);
  StudyServer server(store, options);
  const int port = server.bind();
  // SIGINT and SIGTERM stop the server cleanly: a thread waits for them, the others never see them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::thread stopper([&] {
    int received = 0;
    sigwait(&signals, &received);
    server.stop();
  });
  const std::string host =
      options.host.find(':') != std::string::npos ? "[" + options.host + "]" : options.host;
  fmt::print("lasyn study serve: give participants http://{}:{}/ (Ctrl-C stops)\n", host, port);
  std::fflush(stdout);
  server.run();
  pthread_kill(stopper.native_handle(), SIGTERM);
  stopper.join();
}

}  // namespace

void add_study_command(CLI::App& app) {
  auto args = std::make_shared<StudyArguments>();
  CLI::App* study = app.add_subcommand(
      "study", "The online perception test (MOS): make, serve, export, watch a study");
  study->require_subcommand(1);

  CLI::App* init_command = study->add_subcommand(
      "init",
      "Make a study from lasyn stimuli's videos (checked against their manifest) and a design");
  init_command->add_option("--stimuli", args->stimuli, "Stimuli directory (lasyn stimuli --out)")
      ->required();
  init_command->add_option("--out", args->study, "Study directory to make")->required();
  init_command->add_option("--design", args->design,
                           "Design file (default: the paper's; see scenes/study-design.json)");
  add_threads_option(*init_command, args->threads);
  init_command->callback([args] { init(*args); });

  CLI::App* serve_command =
      study->add_subcommand("serve", "Serve the study to participants over HTTP");
  serve_command->add_option("--study", args->study, "Study directory (lasyn study init)")
      ->required();
  serve_command
      ->add_option("--listen", args->listen, "Address and port (0.0.0.0:PORT for every interface)")
      ->capture_default_str();
  serve_command->add_option("--threads", args->threads, "Request threads (0: 8 per core)")
      ->capture_default_str();
  serve_command->callback([args] { serve(*args); });

  CLI::App* export_command =
      study->add_subcommand("export", "Write the study's results as CSV files");
  export_command->add_option("--study", args->study, "Study directory")->required();
  export_command->add_option("--out", args->out, "Directory for ratings.csv, participants.csv, ...")
      ->required();
  export_command->callback([args] {
    std::fputs(format_study_export_summary(export_study(args->study, args->out)).c_str(), stdout);
  });

  CLI::App* status_command = study->add_subcommand("status", "Show how far the study has come");
  status_command->add_option("--study", args->study, "Study directory")->required();
  status_command->callback([args] { std::fputs(study_status(args->study).c_str(), stdout); });

  add_study_analyse_command(*study);
  add_study_simulate_command(*study);
  add_study_power_command(*study);
}

}  // namespace lasyn
