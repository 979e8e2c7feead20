#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "formats/htsvoice.hpp"

namespace lasyn {

// HTS question files, the questions HHEd's TB command may ask while it clusters full-context
// models. One question per line, in HHEd's unquoted-pattern form:
//
//   QS "C-L" {*-L+*}
//   QS "Pos_in_bout_fw<=2" {*@1_*, *@2_*}
//
// Spaces and tabs may surround the braces and the commas and end the line. Lines that are blank
// or whose first non-blank character is '#' are comments. A name is non-empty and holds no
// whitespace, control character or '"'; names are unique. A pattern is non-empty and holds no
// whitespace, control character, ',', '{', '}' or '"'; '*' and '?' are wildcards
// (hts_pattern_match). A file may hold no question at all.

// Errors are "FILE:LINE: ...".
std::vector<HtsQuestion> parse_question_file(std::string_view text, const std::string& file);
std::vector<HtsQuestion> read_question_file(const std::filesystem::path& path);

// `QS "NAME" {P,P,...}` lines that parse_question_file reads back to equal questions. Throws
// Error for questions it would reject (and for a question without patterns).
std::string format_question_file(const std::vector<HtsQuestion>& questions);
void write_question_file(const std::filesystem::path& path,
                         const std::vector<HtsQuestion>& questions);  // atomic

// The default questions for laughter full-context names (formats/laughter_context.hpp), built
// from the names seen in training so that they fit the data's units and ranges. In this order:
//   1. units: for each position LL L C R RR and each unit u seen in any position (sorted),
//      "LL-u" {u^*}, "L-u" {*^u-*}, "C-u" {*-u+*}, "R-u" {*+u=*}, "RR-u" {*=u@*}; then, for
//      LL L R RR, "L-x" etc. (no unit there) when seen.
//   2. groups: for each entry of unit_groups (by name), the same five questions ("C-Vowel")
//      with one pattern per member.
//   3. counts: for each field, in format order,
//        P1 Pos_in_bout_fw   P2 Pos_in_bout_bw   U1 Pos_in_utt_fw   U2 Pos_in_utt_bw
//        B1 Bout_in_utt_fw   B2 Bout_in_utt_bw   B3 Units_in_bout   N1 Units_in_utt
//        N2 Bouts_in_utt
//      "NAME==v" for each value v seen (ascending), then "NAME<=v" for v from the field's least
//      possible value (0 for N2, else 1) to min(largest value seen - 1, 20), listing every value
//      up to v. Values above 20 get equality questions only. A "NAME<=v" question is true only
//      for counts, never for "x".
//   4. "In_pause" {*@x_*} (P1..B3 are "x") when a pause was seen.
// Throws Error for a name that parse_full_context rejects, a group name or member that is not a
// valid unit name, a group without members or with one member twice, and a group named like a
// unit.
std::vector<HtsQuestion> laughter_questions(
    const std::vector<std::vector<std::string>>& utterance_full_context_names,
    const std::map<std::string, std::vector<std::string>>& unit_groups = {});

}  // namespace lasyn
