#pragma once

// The corpus a benchmark runs on: LASYN_BENCH_CORPUS if set, otherwise the demo corpus,
// generated into `scratch`/corpus and kept for later runs of the same build.

#include <cstdlib>
#include <filesystem>
#include <string>

#include "corpus/demo/demo_corpus.hpp"

namespace lasyn {

// Writes the demo corpus into `dir` unless the one there is newer than this benchmark's program:
// a corpus kept from an older build may not be the one this build writes.
inline void ensure_demo_corpus(const std::filesystem::path& dir, const DemoCorpusOptions& options) {
  const std::filesystem::path manifest = dir / "corpus.json";
  if (std::filesystem::exists(manifest) &&
      std::filesystem::last_write_time(manifest) >
          std::filesystem::last_write_time(std::filesystem::read_symlink("/proc/self/exe"))) {
    return;
  }
  std::filesystem::remove_all(dir);
  write_demo_corpus(dir, options);
}

inline std::filesystem::path bench_corpus(const std::filesystem::path& scratch) {
  if (const char* given = std::getenv("LASYN_BENCH_CORPUS")) return given;
  const std::filesystem::path generated = scratch / "corpus";
  ensure_demo_corpus(generated, {});
  return generated;
}

// How a benchmark's figures name that corpus.
inline std::string bench_corpus_name() {
  if (const char* given = std::getenv("LASYN_BENCH_CORPUS")) return std::string("`") + given + "`";
  return "the demo corpus of 251 utterances (seed 1)";
}

}  // namespace lasyn
