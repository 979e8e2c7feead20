#include "report/run_report_trajectories.hpp"

#include "core/error.hpp"
#include "core/svg_plot.hpp"
#include "face/face_bvh.hpp"
#include "face/lip_opening.hpp"
#include "formats/corpus_manifest.hpp"
#include "report/run_report_html.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;

constexpr const char* kOriginalColour = "#1f4e9c";
constexpr const char* kSynthesizedColour = "#d0542a";

FaceMotion read_motion(const fs::path& bvh) {
  if (!fs::is_regular_file(bvh))
    throw Error(bvh.string(), "missing: the run report draws its trajectory");
  return read_face_motion(bvh);
}

const std::string& corpus_bvh(const fs::path& corpus, const CorpusManifest& manifest,
                              const std::string& name) {
  for (const CorpusUtterance& u : manifest.utterances)
    if (u.name == name) return u.bvh;
  throw Error((corpus / kCorpusManifestName).string(),
              "no utterance '" + name + "' to draw the trajectory of");
}

std::vector<double> head_pitch(const FaceMotion& motion) {
  std::vector<double> pitch;
  for (const HeadPose& pose : motion.head) pitch.push_back(pose.rotation_deg.x());
  return pitch;
}

std::vector<double> seconds(const FaceMotion& motion) {
  std::vector<double> t(motion.frames());
  for (std::size_t f = 0; f < t.size(); ++f) t[f] = static_cast<double>(f) / motion.frame_rate;
  return t;
}

PlotSeries line(const std::string& label, const FaceMotion& motion, std::vector<double> values,
                const char* colour) {
  return {label, seconds(motion), std::move(values), PlotSeries::Style::Line, colour};
}

Plot comparison(const std::string& title, const std::string& unit, const FaceMotion& original,
                const FaceMotion& synthesized, std::vector<double> (*measure)(const FaceMotion&)) {
  Plot plot;
  plot.title = title, plot.x_label = "time (s)", plot.y_label = unit;
  plot.series = {line("original", original, measure(original), kOriginalColour),
                 line("synthesized", synthesized, measure(synthesized), kSynthesizedColour)};
  plot.width = 560, plot.height = 300;
  return plot;
}

std::string figure(const Plot& plot, const std::string& id, const std::string& caption) {
  return "<figure>" + inline_svg(format_svg_plot(plot), id + "-") + "<figcaption>" +
         markup_escape(caption) + "</figcaption></figure>\n";
}

}  // namespace

std::string trajectory_figures(const WorkLayout& layout, const std::vector<std::string>& utterances,
                               const std::string& id_prefix) {
  const CorpusManifest manifest = read_corpus_manifest(layout.corpus);
  std::string out;
  for (const std::string& name : utterances) {
    const FaceMotion original =
        read_motion(layout.corpus / corpus_bvh(layout.corpus, manifest, name));
    const FaceMotion synthesized = read_motion(layout.synth_visual / (name + ".bvh"));
    const Plot head =
        comparison(name + ": head pitch", "degrees", original, synthesized, head_pitch);
    out += "<div class=\"figures\">\n";
    if (!lip_opening(original).empty()) {
      const Plot lips =
          comparison(name + ": lip opening", "cm", original, synthesized, lip_opening);
      out += figure(lips, id_prefix + name + "-lips",
                    "Distance between the upper- and lower-lip centre markers (UPPER_LIP_C, "
                    "LOWER_LIP_C), head frame.");
    }
    out += figure(head, id_prefix + name + "-pitch",
                  "Head rotation about the x axis (pitch), from the BVH root.") +
           "</div>\n";
  }
  return out;
}

}  // namespace lasyn
