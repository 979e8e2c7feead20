#pragma once

// Text read aloud by espeak-ng (its library, libespeak-ng, in this process): the spoken
// instruction of the study's trapping video.
#include <string>

#include "formats/audio_file.hpp"

namespace lasyn {

// English, espeak-ng's default voice, at its own 22050 Hz; a short silence is added at each
// end. Throws Error when espeak-ng cannot start (its data missing: install espeak-ng-data).
Audio spoken_text(const std::string& text);

}  // namespace lasyn
