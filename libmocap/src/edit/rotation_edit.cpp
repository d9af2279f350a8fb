#include "mocap/edit/rotation_edit.h"

#include <utility>

namespace mocap {
namespace {

PathLength AngleOf(const RotationMotion& m) { return {m.path().LengthDeg(), "deg"}; }

Result<RotationMotion> WithGraph(const RotationMotion& m, Result<MotionGraph> g) {
  if (!g.ok()) return g.status();
  return RotationMotion::Create(m.shared_path(), std::move(g).value());
}

}  // namespace

Result<RotationMotion> TemporalTranslate(const RotationMotion& m, double t, double delta_deg,
                                         TimeRange r, const EditOptions& o) {
  return WithGraph(m, TemporalTranslateGraph(m.graph(), AngleOf(m), t, delta_deg, r, o));
}

Result<RotationMotion> ChangeVelocity(const RotationMotion& m, double t, double dv, TimeRange r,
                                      const EditOptions& o) {
  return WithGraph(m, ChangeVelocityGraph(m.graph(), AngleOf(m), t, dv, r, o));
}

Result<RotationMotion> TimeScale(const RotationMotion& m, TimeRange r, double factor,
                                 const EditOptions& o) {
  return WithGraph(m, TimeScaleGraph(m.graph(), AngleOf(m), r, factor, o));
}

Result<RotationMotion> ArcLengthScale(const RotationMotion& m, TimeRange r, double factor,
                                      const EditOptions& o) {
  return WithGraph(m, ArcLengthScaleGraph(m.graph(), AngleOf(m), r, factor, o));
}

Result<RotationMotion> TimeArcLengthScale(const RotationMotion& m, TimeRange r, double factor,
                                          const EditOptions& o) {
  return WithGraph(m, TimeArcLengthScaleGraph(m.graph(), AngleOf(m), r, factor, o));
}

}  // namespace mocap
