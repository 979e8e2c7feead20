#pragma once

#include <array>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "formats/htk_label.hpp"

namespace lasyn {

// The laughter full-context label format: HTS trains one model per full-context name, so each
// laughter unit (a visual class N/B/L, or an audio phone a e i o ax m h hin sil ...) is named
// with its neighbours and its place in the bout and the utterance:
//
//   LL^L-C+R=RR@P1_P2/A:U1_U2/B:B1_B2&B3/C:N1_N2
//
//   LL L C R RR  the unit two before, one before, the current one, one after, two after; "x"
//                where there is none
//   P1 P2        position of the unit in its bout, counted in units from the start and from the
//                end (1-based); "x" for a pause
//   U1 U2        position of the unit in the utterance, forward and backward (1-based)
//   B1 B2        which bout this is, forward and backward (1-based); "x" for a pause
//   B3           how many units the bout holds; "x" for a pause
//   N1 N2        number of units in the utterance, number of bouts in it (0 when there is none)
//
// e.g. the third unit of the visual transcription N B L B N is "N^B-L+B=N@2_2/A:3_3/B:1_1&3/C:5_1".
// Every numeric field has a delimiter on one side that occurs once in a name (@ /A: /B: & /C:, or
// the end of the name), and unit names never contain a delimiter, so a question pattern such as
// "*_3&*" (B2 == 3) or "*/A:1_*" (U1 == 1) tests exactly one field (see laughter_questions).
//
// Bouts. A pause is a unit whose name is in `pause_units` and that lasts at least
// `min_pause_seconds`. A bout is a maximal run of labels holding no pause, without the
// pause-named labels at its two ends: a short pause between two bout units belongs to the bout
// (and counts as one of its units), while a short pause before the first or after the last unit
// of a run is a pause like a long one. Time gaps between labels do not split bouts. The visual
// classes use pause_units {"N"}, min 0; audio uses {"sil"}, 0.2 s.
struct ContextOptions {
  std::set<std::string> pause_units;
  double min_pause_seconds = 0;
};

// Where a bout unit stands (P1 P2 B1 B2 B3); pauses have none.
struct BoutPlace {
  int position_fw = 1, position_bw = 1;
  int bout_fw = 1, bout_bw = 1;
  int bout_units = 1;
  friend bool operator==(const BoutPlace&, const BoutPlace&) = default;
};

struct FullContext {
  std::array<std::string, 5> units;  // LL, L, C, R, RR; "x" where there is none
  std::optional<BoutPlace> bout;
  int utterance_fw = 1, utterance_bw = 1;  // U1 U2
  int utterance_units = 1;                 // N1
  int utterance_bouts = 0;                 // N2
  friend bool operator==(const FullContext&, const FullContext&) = default;
};

// Why `name` cannot be a unit name (empty, "x", a delimiter ^ - + = @ _ / : & , { } " * ?,
// whitespace or a control character); empty when it can.
std::string unit_name_problem(std::string_view name);

// One context per label of `mono`. Throws Error("FILE:LINE: unit 'NAME' ...") for an invalid
// unit name, LINE being the 1-based label index, and Error("FILE: ...") for an empty
// transcription or a negative or non-finite min_pause_seconds.
std::vector<FullContext> full_contexts(const std::vector<Label>& mono,
                                       const ContextOptions& options, const std::string& file);
std::vector<std::string> full_context_names(const std::vector<Label>& mono,
                                            const ContextOptions& options, const std::string& file);
// `mono` with every name replaced by its full-context name; times and scores kept.
std::vector<Label> full_context_labels(const std::vector<Label>& mono,
                                       const ContextOptions& options, const std::string& file);

// Name <-> fields. parse_full_context accepts exactly what format_full_context writes: numbers
// without sign or leading zeros, positions >= 1, counts that agree (U1 + U2 - 1 == N1, P1 + P2 -
// 1 == B3, B1 + B2 - 1 == N2). Both throw Error naming the label for anything else.
std::string format_full_context(const FullContext& context);
FullContext parse_full_context(std::string_view name);
std::string context_unit(std::string_view full_context_name);  // the C field

}  // namespace lasyn
