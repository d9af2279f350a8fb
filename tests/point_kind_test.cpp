// Points that are not markers (Track::kind): the C3D reader's kinds from POINT:ANGLES,
// FORCES, ... (and TYPE_GROUPS, per-point units), their values kept out of the length units,
// the writer's bit-for-bit round trip and its lists, mocap's CSV point_kind lines, TRC's
// warning, and the linear resampling the tool carries them with.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>

#include "capture_data.h"
#include "mocap/io/c3d.h"
#include "mocap/io/csv.h"
#include "mocap/io/take_file.h"
#include "mocap/io/trc.h"
#include "mocap/take/resample_linear.h"

namespace mocap {
namespace {

using testing::CapturePath;

constexpr char kPyCgm2[] = "c3dorg_s00_Vicon_pyCGM2_Walking01.c3d";

Track MakeTrack(const std::string& name, PointKind kind, int frames, double base) {
  Track t;
  t.name = name;
  t.kind = kind;
  t.positions_mm.resize(frames, 3);
  for (int i = 0; i < frames; ++i)
    t.positions_mm.row(i) << base + i, -base + 0.5 * i, 2 * base + 0.25 * i;
  return t;
}

// A take with a C3D record in metres: one marker, one angle (degrees) and one moment (Nmm),
// their labels in POINT:ANGLES and POINT:MOMENTS, as a pyCGM2 file in metres would hold them.
// Integer storage shares one scale (0.0002) among all points, so its values are small.
Take MetreTake(bool float_storage) {
  Take take;
  take.frame_rate_hz = 100.0;
  take.tracks.push_back(MakeTrack("LASI", PointKind::kMarker, 6, 1500.0));
  take.tracks.push_back(MakeTrack("LHipAngles", PointKind::kAngle, 6, float_storage ? 10.0 : 1.0));
  take.tracks.push_back(
      MakeTrack("LHipMoment", PointKind::kMoment, 6, float_storage ? 800.0 : 0.8));
  C3dRecord r;
  r.units = "m";
  r.unit_to_mm = 1000.0;
  r.float_storage = float_storage;
  r.point_scale = float_storage ? -0.0002 : 0.0002;  // 0.2 mm, and 0.0002 deg or Nmm
  r.EnsureGroup("POINT", "3-D point parameters");
  r.Set("POINT", C3dParameter::Text(0, "UNITS", {"m"}, true));
  r.Set("POINT", C3dParameter::Text(0, "ANGLES", {"LHipAngles"}));
  r.Set("POINT", C3dParameter::Text(0, "MOMENTS", {"LHipMoment"}));
  r.Set("POINT", C3dParameter::Text(0, "ANGLE_UNITS", {"deg"}, true));
  r.Set("POINT", C3dParameter::Text(0, "MOMENT_UNITS", {"Nmm"}, true));
  take.c3d = r;
  return take;
}

// The stored float of point `point`, frame `frame`, axis `axis` of an Intel float file.
float StoredFloat(const std::string& bytes, int points, int frame, int point, int axis) {
  const Take t = ParseC3d(bytes, "x.c3d").value().take;
  const size_t data =
      (static_cast<size_t>(t.c3d->Find("POINT", "DATA_START")->Numbers()[0]) - 1) * 512;
  float v;
  std::memcpy(
      &v, bytes.data() + data + (static_cast<size_t>(frame) * points + point) * 16 + 4 * axis, 4);
  return v;
}

TEST(C3dPointKinds, AnglesAndMomentsKeepTheirUnitsWhileMarkersBecomeMillimetres) {
  const Take take = MetreTake(true);
  const std::string bytes = FormatC3d(take).value();
  // In the file: the marker in metres, the angle in degrees, the moment in Nmm.
  EXPECT_EQ(StoredFloat(bytes, 3, 2, 0, 0), 1.502f);
  EXPECT_EQ(StoredFloat(bytes, 3, 2, 1, 0), 12.0f);
  EXPECT_EQ(StoredFloat(bytes, 3, 2, 2, 2), 1600.5f);
  const Take back = ParseC3d(bytes, "metres.c3d").value().take;
  ASSERT_EQ(back.tracks.size(), 3u);
  EXPECT_EQ(back.tracks[0].kind, PointKind::kMarker);
  EXPECT_EQ(back.tracks[1].kind, PointKind::kAngle);
  EXPECT_EQ(back.tracks[2].kind, PointKind::kMoment);
  // Read back: the marker in mm (to the float's precision), the others exactly as stored.
  EXPECT_NEAR(back.tracks[0].positions_mm(2, 0), 1502.0, 1e-3);
  for (int i = 0; i < 6; ++i) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(back.tracks[1].positions_mm(i, a),
                static_cast<double>(static_cast<float>(take.tracks[1].positions_mm(i, a))));
      EXPECT_EQ(back.tracks[2].positions_mm(i, a),
                static_cast<double>(static_cast<float>(take.tracks[2].positions_mm(i, a))));
    }
  }
}

TEST(C3dPointKinds, IntegerStorageScalesEveryKindButConvertsOnlyMarkers) {
  const Take take = MetreTake(false);
  const std::string bytes = FormatC3d(take).value();
  const Take back = ParseC3d(bytes, "metres_int.c3d").value().take;
  ASSERT_FALSE(back.c3d->float_storage);
  const double step = static_cast<double>(static_cast<float>(0.0002));
  EXPECT_DOUBLE_EQ(back.tracks[0].quantum_mm, step * 1000.0);
  EXPECT_DOUBLE_EQ(back.tracks[1].quantum_mm, step);  // in degrees
  EXPECT_DOUBLE_EQ(back.tracks[2].quantum_mm, step);  // in Nmm
  for (int i = 0; i < 6; ++i) {
    for (int a = 0; a < 3; ++a) {
      // Half a step of 0.2 mm for the marker; of 0.0002 deg and Nmm for the others, which a
      // conversion by 1000 would have missed by far.
      EXPECT_NEAR(back.tracks[0].positions_mm(i, a), take.tracks[0].positions_mm(i, a), 0.101);
      EXPECT_NEAR(back.tracks[1].positions_mm(i, a), take.tracks[1].positions_mm(i, a), 0.000101);
      EXPECT_NEAR(back.tracks[2].positions_mm(i, a), take.tracks[2].positions_mm(i, a), 0.000101);
    }
  }
}

TEST(C3dPointKinds, ListsDeclaredByTypeGroupsAndPerPointUnitsAreNotMarkers) {
  Take take;
  take.frame_rate_hz = 50.0;
  for (const char* name : {"M1", "LJC", "EMG1", "TILT", "M2"})
    take.tracks.push_back(MakeTrack(name, PointKind::kMarker, 3, 1.0));
  C3dRecord r;
  r.EnsureGroup("POINT", "");
  // Labels padded with spaces in the lists still match.
  r.Set("POINT", C3dParameter::Text(0, "MODELED_MARKERS", {" LJC"}));
  r.Set("POINT", C3dParameter::Text(0, "EMGS", {"EMG1  "}));
  r.Set("POINT", C3dParameter::Text(0, "EMG_UNITS", {"V"}, true));
  r.Set("POINT",
        C3dParameter::Text(0, "TYPE_GROUPS", {"MODELED_MARKERS", "MODELED_MARKER", "EMGS", "EMG"}));
  r.Set("POINT", C3dParameter::Text(0, "UNITS", {"mm", "mm", "mm", "deg", "mm"}));
  take.c3d = r;
  const Take back = ParseC3d(FormatC3d(take).value(), "types.c3d").value().take;
  std::vector<PointKind> kinds;
  for (const Track& t : back.tracks) kinds.push_back(t.kind);
  EXPECT_EQ(kinds,
            (std::vector<PointKind>{PointKind::kMarker, PointKind::kMarker, PointKind::kOther,
                                    PointKind::kOther, PointKind::kMarker}));
}

TEST(C3dPointKinds, TheWriterListsKindsATakeWithoutARecordHas) {
  Take take;
  take.frame_rate_hz = 100.0;
  take.tracks.push_back(MakeTrack("LASI", PointKind::kMarker, 4, 100.0));
  take.tracks.push_back(MakeTrack("LKneePower", PointKind::kPower, 4, 3.0));
  take.tracks.push_back(MakeTrack("LGRF", PointKind::kForce, 4, 700.0));
  const Take back = ParseC3d(FormatC3d(take).value(), "new.c3d").value().take;
  EXPECT_EQ(back.c3d->Find("POINT", "POWERS")->Strings(), std::vector<std::string>{"LKneePower"});
  EXPECT_EQ(back.c3d->Find("POINT", "FORCES")->Strings(), std::vector<std::string>{"LGRF"});
  EXPECT_EQ(back.c3d->Find("POINT", "ANGLES"), nullptr);
  EXPECT_EQ(back.tracks[1].kind, PointKind::kPower);
  EXPECT_EQ(back.tracks[2].kind, PointKind::kForce);

  // A track whose kind changed: the list that named it is rewritten, the others kept.
  Take changed = back;
  changed.tracks[2].kind = PointKind::kMarker;
  const Take again = ParseC3d(FormatC3d(changed).value(), "changed.c3d").value().take;
  EXPECT_EQ(again.c3d->Find("POINT", "FORCES"), nullptr);
  EXPECT_EQ(again.c3d->Find("POINT", "POWERS")->data, back.c3d->Find("POINT", "POWERS")->data);
  EXPECT_EQ(again.tracks[2].kind, PointKind::kMarker);
}

TEST(C3dPointKindsRealFiles, PyCgm2ModelOutputsAreAnglesForcesMomentsAndPowers) {
  MOCAP_NEED_CAPTURE_DATA();
  const Take take = ReadC3d(CapturePath(kPyCgm2)).value().take;
  std::map<PointKind, int> counts;
  for (const Track& t : take.tracks) ++counts[t.kind];
  EXPECT_EQ(take.tracks.size(), 171u);
  EXPECT_EQ(counts[PointKind::kAngle], 24);
  EXPECT_EQ(counts[PointKind::kForce], 14);
  EXPECT_EQ(counts[PointKind::kMoment], 13);
  EXPECT_EQ(counts[PointKind::kPower], 12);
  EXPECT_EQ(counts[PointKind::kMarker], 171 - 63);  // the modelled joint centres among them
  EXPECT_EQ(take.FindTrack("LHipMoment")->kind, PointKind::kMoment);
  EXPECT_EQ(take.FindTrack("LHipAngles")->kind, PointKind::kAngle);
  EXPECT_EQ(take.FindTrack("LHJC_CGM_2.4")->kind, PointKind::kMarker);
  EXPECT_EQ(take.FindTrack("LASI")->kind, PointKind::kMarker);
  // A hip moment in Nmm reaches tens of thousands; an angle stays within a turn.
  double moment = 0.0, angle = 0.0;
  for (int64_t i = 0; i < take.FrameCount(); ++i) {
    if (take.FindTrack("LHipMoment")->IsValid(i))
      moment =
          std::max(moment, take.FindTrack("LHipMoment")->positions_mm.row(i).cwiseAbs().maxCoeff());
    if (take.FindTrack("LHipAngles")->IsValid(i))
      angle =
          std::max(angle, take.FindTrack("LHipAngles")->positions_mm.row(i).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(moment, 1000.0);
  EXPECT_LT(angle, 360.0);
  // No other real file lists points that are not markers.
  for (const char* file : {"btk_Gait.c3d", "opensim_walking5.c3d",
                           "c3dorg_s26_Walking_Hybrid_1_1.c3d", "ezc3d_Vicon.c3d"}) {
    const Take other = ReadC3d(CapturePath(file)).value().take;
    for (const Track& t : other.tracks) EXPECT_TRUE(t.IsMarker()) << file << ": " << t.name;
  }
}

TEST(C3dPointKindsRealFiles, PyCgm2ModelOutputsRoundTripBitForBit) {
  MOCAP_NEED_CAPTURE_DATA();
  std::ifstream in(CapturePath(kPyCgm2), std::ios::binary);
  const std::string original((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  const Take first = ParseC3d(original, kPyCgm2).value().take;
  const std::string written = FormatC3d(first).value();
  const Take second = ParseC3d(written, "rewritten.c3d").value().take;
  ASSERT_EQ(first.tracks.size(), second.tracks.size());
  ASSERT_EQ(first.FrameCount(), second.FrameCount());
  for (const char* list :
       {"ANGLES", "FORCES", "MOMENTS", "POWERS", "ANGLE_UNITS", "MOMENT_UNITS", "TYPE_GROUPS"}) {
    EXPECT_EQ(second.c3d->Find("POINT", list)->data, first.c3d->Find("POINT", list)->data) << list;
  }
  // The stored x, y, z of every valid sample of a point that is not a marker, byte for byte
  // against the original file (both are Intel float files).
  const size_t points = first.tracks.size();
  auto data_at = [](const Take& t) {
    return (static_cast<size_t>(t.c3d->Find("POINT", "DATA_START")->Numbers()[0]) - 1) * 512;
  };
  const size_t frame_bytes =
      16 * points + 4 * static_cast<size_t>(first.c3d->analog.size() / first.FrameCount());
  int64_t compared = 0;
  for (size_t k = 0; k < points; ++k) {
    const Track& a = first.tracks[k];
    const Track& b = second.tracks[k];
    EXPECT_EQ(a.kind, b.kind) << a.name;
    for (int64_t i = 0; i < first.FrameCount(); ++i) {
      ASSERT_EQ(a.IsValid(i), b.IsValid(i)) << a.name << " frame " << i;
      if (!a.IsValid(i)) continue;
      EXPECT_EQ(a.positions_mm.row(i), b.positions_mm.row(i)) << a.name << " frame " << i;
      if (a.IsMarker()) continue;
      const size_t at = static_cast<size_t>(i) * frame_bytes + 16 * k;
      ASSERT_EQ(0, std::memcmp(original.data() + data_at(first) + at,
                               written.data() + data_at(second) + at, 12))
          << a.name << " frame " << i;
      ++compared;
    }
  }
  EXPECT_GT(compared, 20000);
}

TEST(CsvPointKinds, PointKindLinesNameColumnsThatAreNotLengths) {
  const std::string text =
      "# frame_rate_hz: 100\n# units: m\n# point_kind: moment LHipMoment\n# point_kind: angle "
      "Sub:LHipAngles\n"
      "frame,time_s,LASI_x,LASI_y,LASI_z,LHipMoment_x,LHipMoment_y,LHipMoment_z,"
      "Sub:LHipAngles_x,Sub:LHipAngles_y,Sub:LHipAngles_z\n"
      "0,0,1.5,0.25,0.125,800.5,-20,3,10.25,-5,90\n1,0.01,1.5,0.25,0.125,801,-20,3,10.5,-5,90\n";
  const TakeRead read = ParseCsv(text, "kinds.csv").value();
  ASSERT_EQ(read.take.tracks.size(), 3u);
  EXPECT_TRUE(read.warnings.empty());
  EXPECT_EQ(read.take.tracks[0].kind, PointKind::kMarker);
  EXPECT_EQ(read.take.tracks[0].positions_mm(0, 0), 1500.0);  // metres to mm
  EXPECT_EQ(read.take.tracks[1].kind, PointKind::kMoment);
  EXPECT_EQ(read.take.tracks[1].positions_mm(0, 0), 800.5);  // as printed
  EXPECT_EQ(read.take.tracks[2].kind, PointKind::kAngle);
  EXPECT_EQ(read.take.tracks[2].positions_mm(1, 0), 10.5);
  // Written back (in mm) with the same lines: the kinds survive, the values too.
  const std::string written = FormatCsv(read.take);
  EXPECT_NE(written.find("# point_kind: moment LHipMoment\n"), std::string::npos) << written;
  EXPECT_NE(written.find("# point_kind: angle Sub:LHipAngles\n"), std::string::npos) << written;
  const Take back = ParseCsv(written, "back.csv").value().take;
  EXPECT_EQ(back.tracks[1].kind, PointKind::kMoment);
  EXPECT_EQ(back.tracks[1].positions_mm, read.take.tracks[1].positions_mm);
  EXPECT_EQ(back.tracks[0].positions_mm, read.take.tracks[0].positions_mm);
}

TEST(CsvPointKinds, ABadKindIsAnErrorAndAnUnknownColumnAWarning) {
  const std::string header = "frame,time_s,A_x,A_y,A_z\n0,0,1,2,3\n1,0.01,1,2,3\n";
  Result<TakeRead> bad = ParseCsv("# point_kind: torque A\n" + header, "bad.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("bad.csv:1: expected a kind (angle, force, moment"),
            std::string::npos)
      << bad.status().message();
  EXPECT_NE(bad.status().message().find("found 'torque A'"), std::string::npos);
  EXPECT_FALSE(ParseCsv("# point_kind: marker A\n" + header, "marker.csv").ok());
  EXPECT_FALSE(ParseCsv("# point_kind: angle\n" + header, "noname.csv").ok());
  const TakeRead unknown = ParseCsv("# point_kind: angle B\n" + header, "unknown.csv").value();
  ASSERT_EQ(unknown.warnings.size(), 1u);
  EXPECT_NE(
      unknown.warnings[0].find(
          "unknown.csv:1: '# point_kind:' names 'B', which no column of the header (line 2) has"),
      std::string::npos)
      << unknown.warnings[0];
  EXPECT_TRUE(unknown.take.tracks[0].IsMarker());
}

TEST(TrcPointKinds, TrcWritesThemAsMarkerColumnsWithAWarning) {
  Take take = MetreTake(true);
  take.c3d.reset();
  take.properties = {{"units", "m"}};
  std::vector<std::string> warnings;
  const std::string text = FormatTake(take, "out.trc", &warnings).value();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find(
                "2 points that are not markers ('LHipAngles' (angle), 'LHipMoment' (moment))"),
            std::string::npos)
      << warnings[0];
  // The marker in metres, the angle and moment as they are.
  const Take back = ParseTrc(text, "out.trc").value().take;
  EXPECT_EQ(back.tracks[0].positions_mm(0, 0), 1500.0);
  EXPECT_EQ(back.tracks[1].positions_mm(0, 0) / 1000.0, 10.0);  // read as metres: a marker again
  EXPECT_TRUE(back.tracks[1].IsMarker());
  std::vector<std::string> none;
  take.tracks.resize(1);
  FormatTake(take, "markers.trc", &none).value();
  EXPECT_TRUE(none.empty());
}

TEST(ResampleLinear, SameGridCopiesAndOtherRatesInterpolateBetweenValidSamples) {
  Take take;
  take.frame_rate_hz = 10.0;
  take.first_frame = 20;  // rows at 2.0, 2.1, ... s
  Track t = MakeTrack("LHipMoment", PointKind::kMoment, 5, 100.0);
  t.positions_mm.row(3).setConstant(NAN);
  t.residuals = Eigen::VectorXd::LinSpaced(5, 0.5, 2.5);
  t.residuals[3] = -1.0;
  t.quantum_mm = 0.01;
  take.tracks.push_back(t);

  const Track same = ResampleLinear(t, take, FrameTimes{2.0, 10.0, 5});
  EXPECT_EQ(same.kind, PointKind::kMoment);
  EXPECT_EQ(same.quantum_mm, 0.01);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(same.IsValid(i), t.IsValid(i));
    if (t.IsValid(i)) EXPECT_EQ(same.positions_mm.row(i), t.positions_mm.row(i));
    EXPECT_EQ(same.residuals[i], t.residuals[i]);
  }

  // At 20 Hz from 1.95 s: before the first sample, on samples, between them, beside the gap.
  const Track doubled = ResampleLinear(t, take, FrameTimes{1.95, 20.0, 10});
  EXPECT_EQ(doubled.quantum_mm, 0.0);
  EXPECT_FALSE(doubled.IsValid(0));                               // 1.95 s: before the data
  EXPECT_EQ(doubled.positions_mm.row(1), t.positions_mm.row(0));  // 2.00 s
  EXPECT_NEAR(doubled.positions_mm(2, 0), 100.5, 1e-12);          // 2.05 s: halfway
  EXPECT_NEAR(doubled.positions_mm(2, 1), -100.0 + 0.25, 1e-12);
  EXPECT_EQ(doubled.residuals[2], 0.0);
  EXPECT_TRUE(doubled.IsValid(5));   // 2.20 s: a sample
  EXPECT_FALSE(doubled.IsValid(6));  // 2.25 s: beside the gap
  EXPECT_FALSE(doubled.IsValid(7));  // 2.30 s: the gap
  EXPECT_EQ(doubled.residuals[7], -1.0);
  EXPECT_FALSE(doubled.IsValid(8));                               // 2.35 s
  EXPECT_EQ(doubled.positions_mm.row(9), t.positions_mm.row(4));  // 2.40 s
}

}  // namespace
}  // namespace mocap
