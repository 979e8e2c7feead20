#pragma once

// The corpus a benchmark runs on: LASYN_BENCH_CORPUS if set, otherwise the demo corpus,
// generated once into `scratch`/corpus and kept for later runs.

#include <cstdlib>
#include <filesystem>
#include <string>

#include "corpus/demo/demo_corpus.hpp"

namespace lasyn {

inline std::filesystem::path bench_corpus(const std::filesystem::path& scratch) {
  if (const char* given = std::getenv("LASYN_BENCH_CORPUS")) return given;
  const std::filesystem::path generated = scratch / "corpus";
  if (!std::filesystem::exists(generated / "corpus.json")) write_demo_corpus(generated, {});
  return generated;
}

// How a benchmark's figures name that corpus.
inline std::string bench_corpus_name() {
  if (const char* given = std::getenv("LASYN_BENCH_CORPUS")) return std::string("`") + given + "`";
  return "the demo corpus of 251 utterances (seed 1)";
}

}  // namespace lasyn
