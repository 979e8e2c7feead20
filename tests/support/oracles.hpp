#pragma once

// The outside tools and data a test checks lasyn against (its oracles: SPTK, hts_engine,
// ffmpeg, chromium, Slurm, Python modules, the ICT FaceKit head in ../shared, ...) and what a
// test does when one is absent. A developer without them gets skipped tests and a green run;
// ci/test sets LASYN_REQUIRE_ORACLES=1, and there a missing oracle fails the test, so that CI
// cannot turn green by quietly losing one. Every test that needs an oracle asks here:
//
//   if (oracle_missing(missing_programs({"sptk", "sox"}))) return;
//
// The ../shared assets are the one exception: they are not part of the repository, so a clone
// with no ../shared beside it skips their tests even under LASYN_REQUIRE_ORACLES=1 (ci/test
// says so); a ../shared that is there but lacks a file fails them.
#include <filesystem>
#include <initializer_list>
#include <string>

namespace lasyn::testing_support {

// Whether LASYN_REQUIRE_ORACLES=1 is set.
bool oracles_required();

// False when `why` is empty. Otherwise records that the current test cannot run, as a skip or,
// when oracles are required, as a fatal failure (so that a fixture's SetUp stops the test
// body), and returns true: the caller returns at once.
bool oracle_missing(const std::string& why);

// Why the oracles are absent, or "" when all are present: programs by name on PATH or by
// absolute path, files and directories, modules of /usr/bin/python3.
std::string missing_programs(std::initializer_list<std::string> programs);
std::string missing_files(std::initializer_list<std::filesystem::path> files);
std::string missing_python_modules(std::initializer_list<std::string> modules);

// Files under ../shared: like oracle_missing(missing_files(files)), except that the test is
// skipped whenever ../shared itself is absent.
bool shared_assets_missing(std::initializer_list<std::filesystem::path> files);

}  // namespace lasyn::testing_support
