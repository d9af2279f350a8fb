#include "mocap/take/labels.h"

#include <algorithm>
#include <map>
#include <set>

namespace mocap {
namespace {

// At most this many indices are listed in one warning (a file may repeat an empty label
// over hundreds of spare points).
constexpr size_t kListedPoints = 8;

std::string Quoted(const std::string& s) { return "'" + s + "'"; }

// "a, b and c", the first `limit` of them and "... (n more)" beyond.
std::string Listed(const std::vector<std::string>& items, size_t limit) {
  std::string out;
  const size_t shown = std::min(items.size(), limit);
  for (size_t i = 0; i < shown; ++i) {
    if (i > 0) out += (i + 1 == shown && shown == items.size()) ? " and " : ", ";
    out += items[i];
  }
  if (shown < items.size()) out += ", ... (" + std::to_string(items.size() - shown) + " more)";
  return out;
}

// The groups of tracks that share a key, in order of the key's first appearance.
template <typename Key>
std::vector<RepeatedLabel> Groups(const Take& take, Key key) {
  std::map<std::string, size_t> group_of;
  std::vector<RepeatedLabel> groups;
  for (size_t i = 0; i < take.tracks.size(); ++i) {
    const std::string& k = key(take.tracks[i]);
    auto [it, added] = group_of.emplace(k, groups.size());
    if (added) groups.push_back({k, {}, {}});
    groups[it->second].points.push_back(static_cast<int64_t>(i));
    groups[it->second].names.push_back(take.tracks[i].name);
  }
  std::vector<RepeatedLabel> repeated;
  for (RepeatedLabel& g : groups) {
    if (g.points.size() > 1) repeated.push_back(std::move(g));
  }
  return repeated;
}

}  // namespace

std::vector<RepeatedLabel> MakeNamesUnique(Take* take) {
  std::vector<RepeatedLabel> repeated =
      Groups(*take, [](const Track& t) -> const std::string& { return t.name; });
  if (repeated.empty()) return repeated;
  std::set<std::string> taken;
  for (const Track& t : take->tracks) taken.insert(t.name);
  for (RepeatedLabel& r : repeated) {
    int next = 2;
    for (size_t j = 1; j < r.points.size(); ++j) {
      std::string name;
      do {
        name = r.label + "#" + std::to_string(next++);
      } while (taken.count(name) > 0);
      taken.insert(name);
      Track& t = take->tracks[static_cast<size_t>(r.points[j])];
      t.file_label = t.FileLabel();
      t.name = name;
      r.names[j] = name;
    }
  }
  return repeated;
}

std::vector<RepeatedLabel> RepeatedLabels(const Take& take) {
  return Groups(take, [](const Track& t) -> const std::string& { return t.FileLabel(); });
}

std::string RepeatedLabelWarning(const RepeatedLabel& r, const std::string& path) {
  std::vector<std::string> indices, renamed;
  for (int64_t p : r.points) indices.push_back(std::to_string(p));
  for (size_t j = 1; j < r.names.size(); ++j) renamed.push_back(Quoted(r.names[j]));
  const size_t n = r.points.size();
  return (path.empty() ? "" : path + ": ") + kDuplicateLabelKind + ": " + Quoted(r.label) +
         " is the label of " + std::to_string(n) + " points (indices " +
         Listed(indices, kListedPoints) + ", from 0); the first is named " + Quoted(r.names[0]) +
         (n == 2 ? ", the second " : ", the others ") + Listed(renamed, kListedPoints) +
         " (in edit lists, --marker and Python); files written keep the label " + Quoted(r.label);
}

}  // namespace mocap
