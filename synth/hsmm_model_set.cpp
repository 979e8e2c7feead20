#include "synth/hsmm_model_set.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace lasyn {

ModelSet ModelSet::empty(const ObservationLayout& layout, int states) {
  ModelSet set;
  set.layout = layout;
  set.states = states;
  set.pdfs.assign(layout.streams.size(), std::vector<std::vector<StreamPdf>>(states));
  return set;
}

StateScorer::StateScorer(const ModelSet& set, const ModelRef& model, int state)
    : layout_(&set.layout) {
  constexpr double kNegInf = -std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < set.layout.streams.size(); ++s) {
    const StreamPdf& pdf = set.pdfs[s][state][model.pdf[s][state]];
    Stream stream{pdf.mean.transpose(), pdf.variance.cwiseInverse().transpose(), 0, 0};
    stream.log_constant = pdf.weight > 0 ? std::log(pdf.weight) : kNegInf;
    for (double v : pdf.variance) stream.log_constant -= 0.5 * std::log(2 * std::numbers::pi * v);
    stream.log_absent = pdf.weight < 1 ? std::log1p(-pdf.weight) : kNegInf;
    streams_.push_back(std::move(stream));
  }
}

double StateScorer::operator()(const Eigen::Ref<const Eigen::RowVectorXd>& frame) const {
  double sum = 0;
  for (std::size_t s = 0; s < streams_.size(); ++s) {
    const Stream& stream = streams_[s];
    if (!frame_present(*layout_, s, frame)) {
      sum += stream.log_absent;
      continue;
    }
    const auto x = frame.segment(layout_->offset(s), stream.mean.size());
    sum += stream.log_constant -
           0.5 * ((x - stream.mean).array().square() * stream.inverse_variance.array()).sum();
  }
  return sum;
}

}  // namespace lasyn
