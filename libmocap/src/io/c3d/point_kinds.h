// Which C3D points are markers and which are model outputs stored as points (not installed).
//
// Plug-in Gait, pyCGM2 and other modelling software list the labels of their outputs in
// POINT:ANGLES, FORCES, MOMENTS, POWERS, SCALARS and REACTIONS (each may run on in ANGLES2,
// ANGLES3, ... as LABELS does), with their units in ANGLE_UNITS, FORCE_UNITS, and so on.
// POINT:TYPE_GROUPS pairs such a list's parameter with a type name (ANGLES, ANGLE, ...), which
// lets a file name lists of its own: MODELED_MARKERS (type MODELED_MARKER) are positions, and
// a list whose type has a <TYPE>_UNITS that is not a length holds points of kind kOther.
// Where POINT:UNITS holds one unit per point, a point whose unit is not a length is kOther.
#pragma once

#include <string>
#include <vector>

#include "mocap/take/c3d_record.h"
#include "mocap/take/take.h"

namespace mocap::internal {

struct C3dKindList {
  const char* parameter;  // "ANGLES"
  PointKind kind;
};
// The six lists the writer keeps in step with the tracks' kinds.
extern const C3dKindList kC3dKindLists[6];

// The kind of each point, from the record's parameters and the points' labels (matched
// after trimming spaces on both sides). Points no list names are markers.
std::vector<PointKind> C3dPointKinds(const C3dRecord& record,
                                     const std::vector<std::string>& labels);

// Brings POINT:ANGLES ... REACTIONS in line with the tracks' kinds: a list is kept exactly as
// it is when, for every track, being named in it agrees with having its kind (so a read file
// writes back byte for byte); otherwise it is rewritten with the labels of the tracks of its
// kind, in track order, and removed when no track has it.
void SetC3dKindLists(const std::vector<Track>& tracks, C3dRecord* record);

}  // namespace mocap::internal
