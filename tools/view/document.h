// The viewer's document: the take, its fit (as `mocap edit` fits it) and the edit list, with
// the position of undo and redo in it. The markers' motions at every position are the fit
// with the first edits applied in order (ApplyEdit), the very computation `mocap edit` does,
// so the document after n edits is what `mocap edit IN --edits LIST -o OUT` writes for the
// first n edits of LIST. Each position's motions are kept, so undo and redo restore them
// bit for bit.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "mocap/edit/edit_list.h"
#include "mocap/status.h"
#include "mocap/take/take.h"

namespace mocap::view {

class Document {
 public:
  Document() { states_.emplace_back(); }  // no take, no markers
  // The document of a take and its fit, with `edits` applied in order; an error names
  // `edits_source`, the edit's index and op, and why it failed.
  static Result<Document> Open(Take take, std::vector<MarkerMotions> fitted,
                               std::vector<Edit> edits, const std::string& edits_source);

  const Take& take() const { return take_; }
  double rate_hz() const { return take_.frame_rate_hz; }
  // The markers' motions after the applied edits (markers()[k]: the k-th marker track).
  const std::vector<MarkerMotions>& markers() const { return states_[applied_].markers; }
  // The fit, before any edit.
  const std::vector<MarkerMotions>& fitted() const { return states_.front().markers; }
  // How much later than the take's end the edited motion ends (the edits' changes of
  // duration, summed), as `mocap edit` counts it.
  double duration_change_s() const { return states_[applied_].duration_change_s; }
  // The edits applied (the saved list), and all of them, redo-able ones included.
  std::vector<Edit> AppliedEdits() const;
  size_t applied_count() const { return applied_; }
  size_t edit_count() const { return edits_.size(); }

  // Applies one more edit at the current position (the redo-able edits after it are
  // dropped); nothing changes when the edit is refused. Warnings go to `warnings`.
  Status Commit(const Edit& edit, std::vector<std::string>* warnings);
  bool Undo();  // false when there is nothing to undo
  bool Redo();  // false when there is nothing to redo

 private:
  struct State {
    std::vector<MarkerMotions> markers;
    double duration_change_s = 0.0;
  };
  Take take_;
  std::vector<Edit> edits_;
  std::vector<State> states_;  // states_[n]: after the first n edits
  size_t applied_ = 0;
};

}  // namespace mocap::view
