#pragma once

#include <filesystem>

namespace lasyn::testing_support {

// `lasyn run --quick --study --out DIR/out`, made once per build and shared (shared_fixture):
// every stage on an 8-laugh demo corpus, with its stimuli (7 laughs x 4 conditions, 64 x 48
// pixels) in DIR/out/stimuli, their study in DIR/out/study, and what the run printed in
// DIR/run.out.
const std::filesystem::path& run_quick_fixture();

}  // namespace lasyn::testing_support
