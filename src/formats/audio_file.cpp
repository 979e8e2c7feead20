#include "formats/audio_file.hpp"

#include <fmt/format.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/text_lines.hpp"

namespace lasyn {
namespace {

constexpr sf_count_t kChunkFrames = 4096;
constexpr double kPcm16Scale = 32768.0;  // libsndfile reads 16-bit PCM as value / 32768

struct SndfileCloser {
  void operator()(SNDFILE* file) const { sf_close(file); }
};
using Sndfile = std::unique_ptr<SNDFILE, SndfileCloser>;

// libsndfile keeps the error of a failed open in one global, so opening and reading that error
// happen under one lock: parallel readers must not result each other's failures.
template <typename Open>
Sndfile open_or_throw(const std::string& file, Open open) {
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  Sndfile sndfile(open());
  if (!sndfile) throw Error(file, sf_strerror(nullptr));
  return sndfile;
}

// libsndfile virtual I/O over a byte buffer.
struct MemoryFile {
  std::string_view bytes;
  sf_count_t position = 0;
};

sf_count_t memory_length(void* user) {
  return static_cast<sf_count_t>(static_cast<MemoryFile*>(user)->bytes.size());
}

sf_count_t memory_seek(sf_count_t offset, int whence, void* user) {
  auto* memory = static_cast<MemoryFile*>(user);
  sf_count_t base = 0;
  if (whence == SEEK_CUR) base = memory->position;
  if (whence == SEEK_END) base = static_cast<sf_count_t>(memory->bytes.size());
  // Corrupt headers make libsndfile ask for absurd offsets; refuse rather than overflow.
  if (offset > 0 && offset > std::numeric_limits<sf_count_t>::max() - base) return -1;
  if (base + offset < 0) return -1;
  memory->position = base + offset;
  return memory->position;
}

sf_count_t memory_read(void* destination, sf_count_t count, void* user) {
  auto* memory = static_cast<MemoryFile*>(user);
  const auto size = static_cast<sf_count_t>(memory->bytes.size());
  if (count <= 0 || memory->position >= size) return 0;
  const sf_count_t n = std::min(count, size - memory->position);
  std::memcpy(destination, memory->bytes.data() + memory->position, static_cast<std::size_t>(n));
  memory->position += n;
  return n;
}

sf_count_t memory_write(const void*, sf_count_t, void*) { return 0; }

sf_count_t memory_tell(void* user) { return static_cast<MemoryFile*>(user)->position; }

std::string libsndfile_format_name(int format) {
  SF_FORMAT_INFO info{};
  info.format = format;
  if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &info, sizeof info) != 0 || !info.name) {
    return fmt::format("format {}", format);
  }
  return info.name;
}

std::string subtype_name(int subtype) {
  switch (subtype) {
    case SF_FORMAT_PCM_S8: return "8-bit PCM";
    case SF_FORMAT_PCM_U8: return "unsigned 8-bit PCM";
    case SF_FORMAT_PCM_16: return "16-bit PCM";
    case SF_FORMAT_PCM_24: return "24-bit PCM";
    case SF_FORMAT_PCM_32: return "32-bit PCM";
    case SF_FORMAT_FLOAT: return "32-bit float";
    case SF_FORMAT_DOUBLE: return "64-bit float";
    default: return libsndfile_format_name(subtype);
  }
}

// "WAV 16-bit PCM": the first word of libsndfile's container name ("WAV (Microsoft)") and the
// sample encoding.
std::string format_name(int format) {
  std::string container = libsndfile_format_name(format & SF_FORMAT_TYPEMASK);
  container = container.substr(0, container.find(' '));
  return container + " " + subtype_name(format & SF_FORMAT_SUBMASK);
}

void append_mono(const std::vector<float>& frames, sf_count_t count, int channels,
                 const std::string& file, std::vector<float>& mono) {
  const auto width = static_cast<std::size_t>(channels);
  for (std::size_t frame = 0; frame < static_cast<std::size_t>(count); ++frame) {
    double sum = 0;
    for (std::size_t channel = 0; channel < width; ++channel) {
      const float value = frames[frame * width + channel];
      if (!std::isfinite(value)) {
        throw Error(file, fmt::format("frame {}, channel {} is {}", mono.size(), channel,
                                      std::isnan(value) ? "NaN" : "infinite"));
      }
      sum += value;
    }
    mono.push_back(static_cast<float>(sum / channels));
  }
}

// Reads in fixed chunks, so memory grows with the samples actually decoded, never with a
// frame count claimed by a header.
Audio decode(SNDFILE* sndfile, const SF_INFO& info, const std::string& file,
             std::optional<double> expected_rate, AudioReadResult* result) {
  if (info.channels <= 0) throw Error(file, "no audio channels");
  if (info.samplerate <= 0) {
    throw Error(file, fmt::format("sample rate {} Hz is not positive", info.samplerate));
  }
  if (expected_rate && static_cast<double>(info.samplerate) != *expected_rate) {
    throw Error(file, fmt::format("sample rate {} Hz, expected {} Hz", info.samplerate,
                                  format_double(*expected_rate)));
  }
  Audio audio;
  audio.sample_rate = info.samplerate;
  std::vector<float> buffer(static_cast<std::size_t>(kChunkFrames) *
                            static_cast<std::size_t>(info.channels));
  for (;;) {
    const sf_count_t count = sf_readf_float(sndfile, buffer.data(), kChunkFrames);
    if (count <= 0) break;
    append_mono(buffer, count, info.channels, file, audio.samples);
  }
  if (sf_error(sndfile) != SF_ERR_NO_ERROR) throw Error(file, sf_strerror(sndfile));
  if (audio.samples.empty()) throw Error(file, "no audio samples (0 frames)");
  if (result) {
    result->channels = info.channels;
    result->format = format_name(info.format);
    result->mixed_down = info.channels > 1;
  }
  return audio;
}

std::vector<short> to_pcm16(const std::vector<float>& samples, const std::string& file,
                            std::size_t& clipped) {
  std::vector<short> pcm(samples.size());
  clipped = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double x = samples[i];
    if (!std::isfinite(x)) {
      throw Error(file, fmt::format("sample {} is {}", i, std::isnan(x) ? "NaN" : "infinite"));
    }
    if (x < -1 || x > 1) ++clipped;
    // +1 maps to 32768, one past the largest code; it is the only value that needs the limit.
    const long code = std::lround(std::clamp(x, -1.0, 1.0) * kPcm16Scale);
    pcm[i] = static_cast<short>(std::min(code, 32767L));
  }
  return pcm;
}

void check_writable_rate(double rate, const std::string& file) {
  if (!(rate >= 1 && rate <= std::numeric_limits<int>::max() && rate == std::floor(rate))) {
    throw Error(file, "sample rate " + format_double(rate) + " Hz is not a positive whole number");
  }
}

}  // namespace

double Audio::duration() const { return static_cast<double>(samples.size()) / sample_rate; }

std::string AudioReadResult::describe() const {
  return mixed_down ? fmt::format("{} channels mixed down to mono", channels) : "mono";
}

Audio read_audio(const std::filesystem::path& path, std::optional<double> expected_rate,
                 AudioReadResult* result) {
  SF_INFO info{};
  const Sndfile sndfile =
      open_or_throw(path.string(), [&] { return sf_open(path.c_str(), SFM_READ, &info); });
  return decode(sndfile.get(), info, path.string(), expected_rate, result);
}

double read_audio_duration(const std::filesystem::path& path) {
  SF_INFO info{};
  const Sndfile sndfile =
      open_or_throw(path.string(), [&] { return sf_open(path.c_str(), SFM_READ, &info); });
  if (info.samplerate <= 0) {
    throw Error(path.string(), fmt::format("sample rate {} Hz is not positive", info.samplerate));
  }
  return static_cast<double>(info.frames) / info.samplerate;
}

Audio parse_audio(std::string_view bytes, const std::string& file,
                  std::optional<double> expected_rate, AudioReadResult* result) {
  SF_VIRTUAL_IO io{memory_length, memory_seek, memory_read, memory_write, memory_tell};
  MemoryFile memory{bytes};
  SF_INFO info{};
  const Sndfile sndfile =
      open_or_throw(file, [&] { return sf_open_virtual(&io, SFM_READ, &info, &memory); });
  return decode(sndfile.get(), info, file, expected_rate, result);
}

std::size_t write_wav16(const std::filesystem::path& path, const Audio& audio) {
  const std::string file = path.string();
  check_writable_rate(audio.sample_rate, file);
  if (audio.samples.empty()) throw Error(file, "no samples to write");
  std::size_t clipped = 0;
  const std::vector<short> pcm = to_pcm16(audio.samples, file, clipped);
  write_atomically(path, [&](const std::filesystem::path& temporary) {
    SF_INFO info{};
    info.samplerate = static_cast<int>(audio.sample_rate);
    info.channels = 1;
    info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
    Sndfile sndfile =
        open_or_throw(file, [&] { return sf_open(temporary.c_str(), SFM_WRITE, &info); });
    const auto frames = static_cast<sf_count_t>(pcm.size());
    if (sf_writef_short(sndfile.get(), pcm.data(), frames) != frames) {
      throw Error(file, sf_strerror(sndfile.get()));
    }
    if (sf_close(sndfile.release()) != 0) throw Error(file, "libsndfile could not finish the file");
  });
  return clipped;
}

}  // namespace lasyn
