#pragma once

// hts_engine 1.10 as the independent reference for the HSMM engine: where it and Debian's
// festvox slt voice are, and one run of it.
#include <filesystem>
#include <string>

#include "tests/support/command.hpp"

namespace lasyn::testing_support {

inline const char* const kHtsEngine = "/usr/bin/hts_engine";
inline const char* const kSlt =
    "/usr/share/festival/voices/us/cmu_us_slt_arctic_hts/hts/cmu_us_slt_arctic_hts.htsvoice";

// One hts_engine run: its exit status and where it wrote its -od phone labels, -om spectrum and
// -of log F0 (raw float32, see float32_file.hpp).
struct HtsEngineOutputs {
  CommandResult run;
  std::filesystem::path phones, spectrum, lf0;
};

// Runs hts_engine with `voice` on `label_file`, writing into `dir`. `options` carries the
// switches that differ between tests (-vp, -ot FILE, -ow FILE, ...).
HtsEngineOutputs run_hts_engine_into(const std::filesystem::path& dir, const std::string& voice,
                                     const std::filesystem::path& label_file,
                                     const std::string& options = "");

}  // namespace lasyn::testing_support
