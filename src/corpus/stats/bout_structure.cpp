#include "corpus/stats/bout_structure.hpp"

namespace lasyn {

using Category = PhoneSet::Category;

double BoutSpan::syllable_rate() const {
  if (syllables.size() < 2) return 0;
  const double span = to_seconds(syllables.back().end - syllables.front().start);
  return span > 0 ? static_cast<double>(syllables.size()) / span : 0;
}

namespace {

bool is_nucleus(Category c) { return c == Category::Vowel || c == Category::Nasal; }

class BoutFinder {
 public:
  explicit BoutFinder(const PhoneSet& phones) : phones_(phones) {}

  std::vector<BoutSpan> run(const std::vector<Label>& labels) {
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const Label& label = labels[i];
      const Category c = phones_.category(label.name);
      if (c == Category::Silence) {
        if (to_seconds(label.end - label.start) >= kBoutPause) close();
        continue;
      }
      // A gap between labels counts as silence too.
      if (open_ && to_seconds(label.start - current_.end) >= kBoutPause) close();
      extend(label);
      if (c == Category::Inhalation) {
        current_.inhalation = true;
        current_.inhalation_time += label.end - label.start;
        close();
      } else if (is_nucleus(c)) {
        // An exhalation right before the nucleus is its onset.
        const bool onset = i > 0 && labels[i - 1].end == label.start &&
                           phones_.category(labels[i - 1].name) == Category::Exhalation;
        current_.syllables.push_back({onset ? labels[i - 1].start : label.start, label.end, true});
      } else if (c == Category::Exhalation) {
        const bool followed = i + 1 < labels.size() && labels[i + 1].start == label.end &&
                              is_nucleus(phones_.category(labels[i + 1].name));
        if (!followed) current_.syllables.push_back({label.start, label.end, false});
      }
    }
    close();
    return std::move(bouts_);
  }

 private:
  void extend(const Label& label) {
    if (!open_) {
      current_ = BoutSpan{};
      current_.start = label.start;
      open_ = true;
    }
    current_.end = label.end;
  }

  void close() {
    if (open_) bouts_.push_back(std::move(current_));
    open_ = false;
  }

  const PhoneSet& phones_;
  std::vector<BoutSpan> bouts_;
  BoutSpan current_;
  bool open_ = false;
};

}  // namespace

std::vector<BoutSpan> find_bouts(const std::vector<Label>& labels, const PhoneSet& phones) {
  return BoutFinder(phones).run(labels);
}

}  // namespace lasyn
