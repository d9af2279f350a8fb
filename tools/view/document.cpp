#include "document.h"

#include <fmt/core.h>

#include "mocap/document/remove_samples.h"

namespace mocap::view {

Result<Document> Document::Open(Take take, std::vector<MarkerMotions> fitted,
                                std::vector<Edit> edits, const std::string& edits_source) {
  Document d;
  d.take_ = std::move(take);
  d.states_[0] = State{std::move(fitted), 0.0};
  for (size_t i = 0; i < edits.size(); ++i) {
    std::vector<std::string> warnings;
    if (Status s = d.Commit(edits[i], &warnings); !s.ok()) {
      return Status(s.code(), fmt::format("{}: edit {} ({}): {}", edits_source, i,
                                          EditOpName(edits[i].op), s.message()));
    }
  }
  return d;
}

std::vector<Edit> Document::AppliedEdits() const {
  return std::vector<Edit>(edits_.begin(), edits_.begin() + static_cast<std::ptrdiff_t>(applied_));
}

Status Document::Commit(const Edit& edit, std::vector<std::string>* warnings) {
  State next = states_[applied_];
  double change = 0.0;
  if (Status s = ApplyTakeEdit(edit, take_, &next.markers, warnings, &change); !s.ok()) return s;
  next.duration_change_s += change;
  edits_.resize(applied_);
  states_.resize(applied_ + 1);
  edits_.push_back(edit);
  states_.push_back(std::move(next));
  ++applied_;
  return Status::Ok();
}

bool Document::Undo() {
  if (applied_ == 0) return false;
  --applied_;
  return true;
}

bool Document::Redo() {
  if (applied_ >= edits_.size()) return false;
  ++applied_;
  return true;
}

}  // namespace mocap::view
