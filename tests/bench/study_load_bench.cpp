// 50 participants at once through the whole study over loopback, each fetching every video in
// 256 KiB Range requests as a browser streams it, against `lasyn study serve`'s server in this
// process: requests per second, video throughput, and the latency of an acknowledged rating
// (each one committed to disk before its answer). Two runs: flat out (no time between
// requests: the server, the 50 clients and the disk share the 2 cores), and paced (each
// participant watches every video for 0.3 s, a 9 s video at 30 times real speed). Checks that
// every rating arrived exactly once. The videos are stand-ins of the paper's size (450 KB),
// never decoded.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include "study/sqlite_database.hpp"
#include "study/study_init.hpp"
#include "study/study_schema.hpp"
#include "study/study_server.hpp"
#include "tests/bench/bench_markdown.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/study_client.hpp"
#include "tests/support/test_stimuli.hpp"

namespace {

using namespace lasyn;
using namespace lasyn::testing_support;

constexpr int kParticipants = 50, kLaughs = 40;
constexpr std::size_t kVideoBytes = 450 * 1024;

double percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1,
                         static_cast<std::size_t>(p * static_cast<double>(values.size())))];
}

struct LoadResult {
  std::vector<double> latencies;
  std::size_t requests = 0, failures = 0;
  double seconds = 0;
  std::int64_t stored = 0, twice = 0;
};

LoadResult drive(const ScratchDir& dir, const std::string& name, double watch_seconds) {
  init_study({dir / "stimuli", dir / name, default_study_design()});
  StudyStore store(dir / name);
  StudyServer server(store, {"127.0.0.1", 0, 0});
  const int port = server.bind();
  std::thread serving([&] { server.run(); });
  std::mutex mutex;
  LoadResult result;
  const auto began = std::chrono::steady_clock::now();
  std::vector<std::thread> participants;
  for (int p = 0; p < kParticipants; ++p) {
    participants.emplace_back([&] {
      StudyClient client(port);
      ParticipantRun run;
      run.watch_seconds = watch_seconds;
      std::vector<double> mine;
      run.on_rating = [&](const std::string&, double seconds) { mine.push_back(seconds); };
      bool done = false;
      try {
        const HttpReply start = client.start();
        if (start.status != 200)
          throw std::runtime_error(fmt::format("start: {} {}", start.status, start.body));
        done = run_participant(client, run)["step"] == "done";
      } catch (const std::exception& e) {
        std::fprintf(stderr, "participant failed: %s\n", e.what());
      }
      std::lock_guard lock(mutex);
      result.latencies.insert(result.latencies.end(), mine.begin(), mine.end());
      result.requests += client.requests;
      result.failures += !done;
    });
  }
  for (std::thread& t : participants) t.join();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  server.stop();
  serving.join();
  SqliteDatabase db = open_study_database(dir / name);
  result.stored = db.single_integer("SELECT COUNT(*) FROM ratings");
  result.twice = db.single_integer(
      "SELECT COUNT(*) FROM (SELECT 1 FROM ratings GROUP BY participant, video, question HAVING "
      "COUNT(*) > 1)");
  return result;
}

}  // namespace

int main() {
  ScratchDir dir("study_load");
  std::printf("writing %d stand-in videos of %zu KB...\n", kLaughs * 4, kVideoBytes / 1024);
  write_test_stimuli(dir / "stimuli", kLaughs, kVideoBytes);
  bench::MarkdownTable table({"run", "seconds", "ratings acknowledged", "score rows stored",
                              "requests/s", "video MB/s", "rating p50 ms", "rating p99 ms",
                              "rating max ms"});
  bool exact = true;
  std::size_t per_participant = 0;
  for (const auto& [name, watch] :
       {std::pair("flat out", 0.0), std::pair("paced, 0.3 s per video", 0.3)}) {
    const LoadResult r = drive(dir, name == std::string("flat out") ? "flat" : "paced", watch);
    const double megabytes = static_cast<double>(kParticipants) * 27 * kVideoBytes / 1e6;
    const double p50 = 1e3 * percentile(r.latencies, 0.5),
                 p99 = 1e3 * percentile(r.latencies, 0.99),
                 max = 1e3 * percentile(r.latencies, 1.0);
    std::printf(
        "%s: %d participants, %zu failed; %zu ratings acknowledged, %lld score rows stored (%lld "
        "twice)\n",
        name, kParticipants, r.failures, r.latencies.size(), static_cast<long long>(r.stored),
        static_cast<long long>(r.twice));
    std::printf(
        "%s: %zu requests in %.2f s: %.0f requests/s, %.0f MB/s of video; rating latency p50 %.1f "
        "ms, "
        "p99 %.1f ms, max %.1f ms\n",
        name, r.requests, r.seconds, static_cast<double>(r.requests) / r.seconds,
        megabytes / r.seconds, p50, p99, max);
    table.row({name, fmt::format("{:.1f}", r.seconds), std::to_string(r.latencies.size()),
               std::to_string(r.stored),
               fmt::format("{:.0f}", static_cast<double>(r.requests) / r.seconds),
               fmt::format("{:.0f}", megabytes / r.seconds), fmt::format("{:.1f}", p50),
               fmt::format("{:.1f}", p99), fmt::format("{:.1f}", max)});
    per_participant = r.requests / kParticipants;
    exact = exact && r.failures == 0 && r.twice == 0 && r.stored == kParticipants * 27 * 3;
  }
  bench::write_markdown_section(
      "## study_load_bench: 50 participants at once\n\n" +
      fmt::format(
          "Each runs the default design's whole path (27 videos, {} requests) over loopback "
          "against the "
          "study server in the same process, fetching every {} KB video in 256 KiB Range requests; "
          "a "
          "rating's latency runs from sending it to its acknowledgement, after the commit (WAL, "
          "synchronous=FULL). Flat out, the 50 clients leave the server no idle time; paced, each "
          "watches every video for 0.3 s.\n\n",
          per_participant, kVideoBytes / 1024) +
      table.str());
  return exact ? 0 : 1;
}
