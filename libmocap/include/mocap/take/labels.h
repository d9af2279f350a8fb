// Unique point names for a take whose file repeats a label (a C3D with two RKNE points).
// The rule (docs/formats.md, "Repeated labels"): the first point of a label keeps it; each
// later one is named LABEL#k, k the smallest number from 2 up such that LABEL#k is neither a
// label of the file nor a name given to an earlier repeat (a file with A, A and A#2 names
// them A, A#3 and A#2). The renamed track keeps the file's label in Track::file_label, which
// every writer writes back, so a take read and written keeps the file's labels byte for byte.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mocap/take/take.h"

namespace mocap {

// The stable kind that starts the text of a repeated label's warning (after the path).
inline constexpr char kDuplicateLabelKind[] = "duplicate_label";

// A label that more than one point of the file carries.
struct RepeatedLabel {
  std::string label;               // as the file spells it
  std::vector<int64_t> points;     // the points' indices in the take (from 0, file order)
  std::vector<std::string> names;  // their names in the take: label, then the renamed ones
};

// Gives every repeat of a track name a unique name by the rule above, keeping its label in
// file_label; returns the repeated labels in order of first appearance (empty: no change).
std::vector<RepeatedLabel> MakeNamesUnique(Take* take);
// The labels (Track::FileLabel) that several tracks of the take share, in order of first
// appearance, with those tracks and their names.
std::vector<RepeatedLabel> RepeatedLabels(const Take& take);
// "duplicate_label: 'RKNE' is the label of 2 points (indices 8 and 26, from 0); ..." with
// the names that address each point; `path` and ": " first when not empty.
std::string RepeatedLabelWarning(const RepeatedLabel& repeated, const std::string& path);

}  // namespace mocap
