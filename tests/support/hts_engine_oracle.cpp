#include "tests/support/hts_engine_oracle.hpp"

namespace lasyn::testing_support {

HtsEngineOutputs run_hts_engine_into(const std::filesystem::path& dir, const std::string& voice,
                                     const std::filesystem::path& label_file,
                                     const std::string& options) {
  HtsEngineOutputs out{{}, dir / "out.lab", dir / "out.mcp", dir / "out.lf0"};
  out.run = run_command(std::string(kHtsEngine) + " " + options + " -m " + voice + " -od " +
                        out.phones.string() + " -om " + out.spectrum.string() + " -of " +
                        out.lf0.string() + " " + label_file.string());
  return out;
}

}  // namespace lasyn::testing_support
