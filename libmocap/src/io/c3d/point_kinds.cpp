#include "point_kinds.h"

#include <algorithm>
#include <cctype>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "internal/number_text.h"
#include "internal/units.h"

namespace mocap::internal {

const C3dKindList kC3dKindLists[6] = {
    {"ANGLES", PointKind::kAngle},   {"FORCES", PointKind::kForce},
    {"MOMENTS", PointKind::kMoment}, {"POWERS", PointKind::kPower},
    {"SCALARS", PointKind::kScalar}, {"REACTIONS", PointKind::kReaction},
};

namespace {

// A parameter continues in NAME2, NAME3, ... as POINT:LABELS does.
std::string PartName(const std::string& name, size_t part) {
  return part == 0 ? name : name + std::to_string(part + 1);
}

std::string Trimmed(std::string_view s) { return std::string(TrimSpaces(s)); }

// The non-empty, trimmed entries of POINT:name and its continuations.
std::vector<std::string> ListEntries(const C3dRecord& record, const std::string& name) {
  std::vector<std::string> entries;
  for (size_t part = 0;; ++part) {
    const C3dParameter* p = record.Find("POINT", PartName(name, part));
    if (p == nullptr) break;
    for (const std::string& s : p->Strings()) {
      std::string t = Trimmed(s);
      if (!t.empty()) entries.push_back(std::move(t));
    }
  }
  return entries;
}

// The kind a TYPE_GROUPS type name stands for, if it is one of the known ones.
bool KindOfType(std::string type, PointKind* kind) {
  std::transform(type.begin(), type.end(), type.begin(),
                 [](unsigned char c) { return std::toupper(c); });
  if (!type.empty() && type.back() == 'S') type.pop_back();  // ANGLES as well as ANGLE
  static const std::pair<const char*, PointKind> kTypes[] = {
      {"ANGLE", PointKind::kAngle},   {"FORCE", PointKind::kForce},
      {"MOMENT", PointKind::kMoment}, {"POWER", PointKind::kPower},
      {"SCALAR", PointKind::kScalar}, {"REACTION", PointKind::kReaction},
      {"MARKER", PointKind::kMarker}, {"MODELED_MARKER", PointKind::kMarker},
  };
  for (const auto& [name, k] : kTypes) {
    if (type == name) {
      *kind = k;
      return true;
    }
  }
  return false;
}

bool IsLengthUnit(const std::string& unit) {
  bool known = false;
  LengthUnitToMm(unit, &known);
  return known;
}

}  // namespace

std::vector<PointKind> C3dPointKinds(const C3dRecord& record,
                                     const std::vector<std::string>& labels) {
  std::vector<PointKind> kinds(labels.size(), PointKind::kMarker);
  // The first list to name a label decides its kind.
  std::unordered_map<std::string, PointKind> listed;
  std::unordered_set<std::string> seen_lists;
  auto add_list = [&](const std::string& parameter, PointKind kind) {
    if (!seen_lists.insert(parameter).second) return;
    for (std::string& entry : ListEntries(record, parameter))
      listed.emplace(std::move(entry), kind);
  };
  for (const C3dKindList& list : kC3dKindLists) add_list(list.parameter, list.kind);
  // Lists a file declares itself: TYPE_GROUPS holds (parameter, type) pairs.
  if (const C3dParameter* types = record.Find("POINT", "TYPE_GROUPS")) {
    const std::vector<std::string> v = types->Strings();
    for (size_t i = 0; i + 1 < v.size(); i += 2) {
      const std::string parameter = Trimmed(v[i]), type = Trimmed(v[i + 1]);
      if (parameter.empty() || record.Find("POINT", parameter) == nullptr) continue;
      PointKind kind = PointKind::kMarker;
      if (!KindOfType(type, &kind)) {
        // An unknown type is a position only when its units are a length.
        const C3dParameter* units = record.Find("POINT", type + "_UNITS");
        const std::vector<std::string> u =
            units != nullptr ? units->Strings() : std::vector<std::string>{};
        if (u.empty() || IsLengthUnit(Trimmed(u[0]))) continue;
        kind = PointKind::kOther;
      }
      if (kind != PointKind::kMarker) add_list(parameter, kind);
    }
  }
  if (!listed.empty()) {
    for (size_t i = 0; i < labels.size(); ++i) {
      const auto it = listed.find(Trimmed(labels[i]));
      if (it != listed.end()) kinds[i] = it->second;
    }
  }
  // One unit per point: a point whose unit is not a length is not a position.
  if (const C3dParameter* units = record.Find("POINT", "UNITS")) {
    const std::vector<std::string> u = units->Strings();
    if (u.size() > 1) {
      for (size_t i = 0; i < std::min(u.size(), labels.size()); ++i) {
        const std::string unit = Trimmed(u[i]);
        if (kinds[i] == PointKind::kMarker && !unit.empty() && !IsLengthUnit(unit))
          kinds[i] = PointKind::kOther;
      }
    }
  }
  return kinds;
}

void SetC3dKindLists(const std::vector<Track>& tracks, C3dRecord* record) {
  constexpr size_t kPerParameter = 255;  // as for LABELS: a dimension is one byte
  for (const C3dKindList& list : kC3dKindLists) {
    const std::vector<std::string> entries = ListEntries(*record, list.parameter);
    const std::unordered_set<std::string> named(entries.begin(), entries.end());
    std::vector<std::string> labels;
    bool agrees = true;
    for (const Track& t : tracks) {
      const bool of_kind = t.kind == list.kind;
      if (of_kind) labels.push_back(t.FileLabel());
      if (of_kind != (named.count(Trimmed(t.FileLabel())) > 0)) agrees = false;
    }
    if (agrees) continue;
    for (size_t part = 0; record->Find("POINT", PartName(list.parameter, part)) != nullptr;
         ++part) {
      record->Remove("POINT", PartName(list.parameter, part));
    }
    for (size_t first = 0, part = 0; first < labels.size(); first += kPerParameter, ++part) {
      const auto begin = labels.begin() + static_cast<long>(first);
      const std::vector<std::string> chunk(
          begin, begin + static_cast<long>(std::min(kPerParameter, labels.size() - first)));
      record->Set("POINT", C3dParameter::Text(0, PartName(list.parameter, part), chunk));
    }
  }
}

}  // namespace mocap::internal
