// The cleanup of a BVH file's rotations (clean/bvh_rotations.h, and through CleanTake and
// `mocap clean`): a hand-made take with an Euler wrap, a gimbal flip, a real rotation near
// gimbal lock and a two-frame spike; seeded random tracks in every Euler order with noise and
// spikes; spikes punched into the CMU captures, scored against the originals beside leaving
// them and slerp of the neighbours; the unmodified captures (what changes, idempotence, bones
// rigid, read back); the report's counts against the rows of the files; the command line.
#include "mocap/clean/bvh_rotations.h"

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "capture_data.h"
#include "mocap/clean/clean.h"
#include "mocap/fit/rotation_spikes.h"
#include "mocap/io/bvh.h"
#include "mocap/skeleton/euler.h"
#include "mocap/skeleton/skeleton.h"
#include "portable_random.h"
#include "tool_runner.h"

namespace mocap {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSameRotationDeg = 1e-9;  // wraps and flips: the same rotation
constexpr double kSpikeBackDeg = 0.2;      // a spike row against the truth (hand case)

double AngleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond d = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w())) * 180.0 / kPi;
}

Eigen::Quaterniond Turn(double deg, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kPi / 180.0, axis.normalized()));
}

std::string Fixed(double v, int decimals = 6) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, v);
  return buffer;
}

// A chain Hips (root: positions, then rotations) -> Chest -> Arm -> End Site, each joint's
// rotation channels in `orders[j]`; rows[f] the 12 values of frame f as text.
std::string ChainBvh(const std::array<EulerOrder, 3>& orders,
                     const std::vector<std::vector<std::string>>& rows) {
  auto channels = [&](int j) {
    std::string s;
    for (int a : orders[static_cast<size_t>(j)].axes)
      s += std::string(" ") + char('X' + a) + "rotation";
    return s;
  };
  std::string t =
      "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition "
      "Zposition" +
      channels(0) + "\n\tJOINT Chest\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3" + channels(1) +
      "\n\t\tJOINT Arm\n\t\t{\n\t\t\tOFFSET 12 0 0\n\t\t\tCHANNELS 3" + channels(2) +
      "\n\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 0 8\n\t\t\t}\n\t\t}\n\t}\n}\n";
  t += "MOTION\nFrames: " + std::to_string(rows.size()) + "\nFrame Time: 0.00833333\n";
  for (const std::vector<std::string>& row : rows) {
    for (size_t c = 0; c < row.size(); ++c) t += (c ? " " : "") + row[c];
    t += "\n";
  }
  return t;
}

Take ParseText(const std::string& text) {
  Result<TakeRead> read = ParseBvh(text, "synthetic.bvh");
  EXPECT_TRUE(read.ok()) << read.status().ToString();
  return read.ok() ? read->take : Take{};
}

// Joint j's rotation (its channels in file order) at row f of a record.
Eigen::Quaterniond RowRotation(const Skeleton& s, const BvhRecord& r, size_t j, Eigen::Index f) {
  const SkeletonJoint& joint = s.joints[j];
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (size_t c = 0; c < joint.rotation_columns.size(); ++c)
    a[static_cast<Eigen::Index>(c)] = r.motion(f, joint.rotation_columns[c]);
  return QuaternionFromEuler(joint.order, a);
}

bool RowTextEqual(const BvhRecord& a, const BvhRecord& b, const SkeletonJoint& joint,
                  Eigen::Index f) {
  for (int c : joint.rotation_columns) {
    if (a.motion_text[static_cast<size_t>(f)][static_cast<size_t>(c)] !=
        b.motion_text[static_cast<size_t>(f)][static_cast<size_t>(c)])
      return false;
  }
  return true;
}

// The largest jump of any rotation channel between consecutive rows.
double LargestChannelJump(const Skeleton& s, const BvhRecord& r) {
  double worst = 0.0;
  for (const SkeletonJoint& joint : s.joints) {
    for (int c : joint.rotation_columns) {
      for (Eigen::Index f = 1; f < r.motion.rows(); ++f)
        worst = std::max(worst, std::abs(r.motion(f, c) - r.motion(f - 1, c)));
    }
  }
  return worst;
}

// What the rows of input and output say happened to a joint, counted independently of the
// cleanup: rows whose text changed; at the rows that are not spikes, the places where the
// output's relation to the input (whole turns of each angle, or the other Euler solution
// (a + 180, 180 - b, c + 180) turned by whole turns) changes.
struct RowCounts {
  int64_t changed = 0, rewritten = 0, relation_changes = 0;
};
std::vector<long> RelationOf(const Eigen::Vector3d& out, const Eigen::Vector3d& in, int channels) {
  std::vector<long> turns(4, 0);
  bool whole = true;
  for (int c = 0; c < channels; ++c) {
    const double d = (out[c] - in[c]) / 360.0;
    turns[static_cast<size_t>(c)] = std::lround(d);
    whole = whole && std::abs(d - std::round(d)) * 360.0 < 1e-3;
  }
  if (whole || channels < 3) return turns;
  const Eigen::Vector3d other(in[0] + 180.0, 180.0 - in[1], in[2] + 180.0);
  for (int c = 0; c < 3; ++c)
    turns[static_cast<size_t>(c)] = std::lround((out[c] - other[c]) / 360.0);
  turns[3] = 1;
  return turns;
}
RowCounts CountRows(const Skeleton& s, const BvhRecord& in, const BvhRecord& out, size_t j,
                    const std::vector<int64_t>& spikes) {
  const SkeletonJoint& joint = s.joints[j];
  const int channels = static_cast<int>(joint.rotation_columns.size());
  RowCounts counts;
  std::vector<long> last(4, 0);
  for (Eigen::Index f = 0; f < in.motion.rows(); ++f) {
    const bool changed = !RowTextEqual(in, out, joint, f);
    counts.changed += changed;
    if (std::binary_search(spikes.begin(), spikes.end(), f)) continue;
    counts.rewritten += changed;
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
    for (int c = 0; c < channels; ++c) {
      a[c] = in.motion(f, joint.rotation_columns[static_cast<size_t>(c)]);
      b[c] = out.motion(f, joint.rotation_columns[static_cast<size_t>(c)]);
    }
    const std::vector<long> relation = RelationOf(b, a, channels);
    if (relation != last) ++counts.relation_changes;
    last = relation;
  }
  return counts;
}

// The hand-made take: frames at 120 Hz, every joint in ZYX (the CMU files' order).
struct HandTake {
  std::string text;
  std::vector<Eigen::Vector3d> hips, chest, arm;  // the truth per frame (channel order)
  static constexpr int kFrames = 120;
  static constexpr int kWrapFrom = 40;  // Hips' Z written 360 lower from here on
  static constexpr int kFlipRow = 60;   // Chest written as the other Euler solution
  static constexpr int kSpikeRow = 30;  // Arm: a 20 degree spike on this row and the next
  static constexpr int kLockRow = 80;   // Arm passes 0.5 degrees from gimbal lock here
};

double Wrapped(double a) { return std::remainder(a, 360.0); }

HandTake MakeHandTake() {
  HandTake h;
  const EulerOrder zyx;
  std::vector<std::vector<std::string>> rows;
  for (int f = 0; f < HandTake::kFrames; ++f) {
    const double t = f / 120.0;
    const Eigen::Vector3d hips(30.0 * std::sin(2 * kPi * 0.5 * t),
                               10.0 * std::sin(2 * kPi * 0.3 * t),
                               5.0 * std::cos(2 * kPi * 0.4 * t));
    const Eigen::Vector3d chest(40.0 + 20.0 * std::sin(2 * kPi * 0.7 * t),
                                30.0 * std::sin(2 * kPi * 0.4 * t),
                                10.0 * std::sin(2 * kPi * 0.9 * t));
    // Near the lock the outer angles swing together by 120 degrees in a dozen frames (up to 20
    // degrees a frame) while the rotation, R = Rz(a) Ry(90) Rx(a) = Ry(90) at the lock, hardly
    // changes.
    const double swing = 60.0 * std::tanh((f - HandTake::kLockRow) / 3.0) + 10.0;
    const Eigen::Vector3d arm(
        swing, 75.0 + 14.5 * std::exp(-std::pow((f - HandTake::kLockRow) / 10.0, 2)), swing);
    h.hips.push_back(hips);
    h.chest.push_back(chest);
    h.arm.push_back(arm);
    Eigen::Vector3d hips_written = hips, chest_written = chest, arm_written = arm;
    if (f >= HandTake::kWrapFrom) hips_written[0] -= 360.0;
    if (f == HandTake::kFlipRow) {
      chest_written = Eigen::Vector3d(Wrapped(chest[0] + 180.0), Wrapped(180.0 - chest[1]),
                                      Wrapped(chest[2] + 180.0));
    }
    if (f == HandTake::kSpikeRow || f == HandTake::kSpikeRow + 1) {
      const Eigen::Quaterniond q =
          QuaternionFromEuler(zyx, arm) * Turn(20.0, Eigen::Vector3d(1.0, 1.0, 0.5));
      arm_written = EulerFromQuaternion(zyx, q, arm);
    }
    std::vector<std::string> row = {Fixed(5.0 * t), "90.000000", Fixed(2.0 * t)};
    for (const Eigen::Vector3d* a : {&hips_written, &chest_written, &arm_written})
      for (int c = 0; c < 3; ++c) row.push_back(Fixed((*a)[c]));
    rows.push_back(row);
  }
  h.text = ChainBvh({zyx, zyx, zyx}, rows);
  return h;
}

TEST(BvhRotationsHand, WrapFlipSpikeFixedAndTheNearLockRotationLeft) {
  const HandTake h = MakeHandTake();
  const Take take = ParseText(h.text);
  ASSERT_TRUE(take.bvh);
  const BvhRecord& in = *take.bvh;
  const Skeleton s = SkeletonFromBvh(in).value();
  ASSERT_GT(LargestChannelJump(s, in), 300.0);
  const BvhRotationClean r = CleanBvhRotations(in).value();
  const BvhRecord& out = r.record;
  ASSERT_EQ(r.joints.size(), 3u);
  EXPECT_LE(LargestChannelJump(s, out), 180.0);
  const EulerOrder zyx;
  const size_t hips = 0, chest = 1, arm = 2;
  for (Eigen::Index f = 0; f < HandTake::kFrames; ++f) {
    SCOPED_TRACE("row " + std::to_string(f));
    // Hips: from the wrap on, the same rotation; the Z channel's text is the truth's.
    const bool wrapped = f >= HandTake::kWrapFrom;
    EXPECT_EQ(RowTextEqual(in, out, s.joints[hips], f), !wrapped);
    EXPECT_LT(AngleDeg(RowRotation(s, out, hips, f), RowRotation(s, in, hips, f)),
              kSameRotationDeg);
    if (wrapped) {
      EXPECT_EQ(out.motion_text[static_cast<size_t>(f)][3],
                Fixed(h.hips[static_cast<size_t>(f)][0]));
    }
    // Chest: the flipped row the same rotation, written as the truth's triple.
    const bool flipped = f == HandTake::kFlipRow;
    EXPECT_EQ(RowTextEqual(in, out, s.joints[chest], f), !flipped);
    EXPECT_LT(AngleDeg(RowRotation(s, out, chest, f), RowRotation(s, in, chest, f)),
              kSameRotationDeg);
    if (flipped) {
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(out.motion(f, 6 + c), h.chest[static_cast<size_t>(f)][c], 1e-6);
    }
    // Arm: the two spike rows back near the truth; every other row (the near-lock passage
    // among them) byte for byte as written.
    const bool spike = f == HandTake::kSpikeRow || f == HandTake::kSpikeRow + 1;
    EXPECT_EQ(RowTextEqual(in, out, s.joints[arm], f), !spike);
    if (spike) {
      EXPECT_LT(AngleDeg(RowRotation(s, out, arm, f),
                         QuaternionFromEuler(zyx, h.arm[static_cast<size_t>(f)])),
                kSpikeBackDeg);
    }
  }
  EXPECT_EQ(r.joints[hips].euler_wraps, 1);
  EXPECT_EQ(r.joints[hips].gimbal_flips, 0);
  EXPECT_EQ(r.joints[hips].rows_rewritten, HandTake::kFrames - HandTake::kWrapFrom);
  EXPECT_TRUE(r.joints[hips].spike_rows.empty());
  // A flip on one row: into the other solution and back, two places.
  EXPECT_EQ(r.joints[chest].gimbal_flips, 2);
  EXPECT_EQ(r.joints[chest].euler_wraps, 0);
  EXPECT_EQ(r.joints[chest].rows_rewritten, 1);
  EXPECT_EQ(r.joints[arm].spike_rows,
            (std::vector<int64_t>{HandTake::kSpikeRow, HandTake::kSpikeRow + 1}));
  EXPECT_EQ(r.joints[arm].euler_wraps + r.joints[arm].gimbal_flips, 0);
  EXPECT_EQ(r.joints[arm].rows_changed, 2);
  EXPECT_GT(r.joints[arm].max_spike_change_deg, 15.0);
  for (const JointRotationReport& j : r.joints) EXPECT_LT(j.max_change_deg, kSameRotationDeg);
  // The near-lock passage is a fast swing of the angles: up to 20 degrees a frame.
  double swing = 0.0;
  for (Eigen::Index f = HandTake::kLockRow - 8; f < HandTake::kLockRow + 8; ++f)
    swing = std::max(swing, std::abs(in.motion(f + 1, 9) - in.motion(f, 9)));
  EXPECT_GT(swing, 15.0);
}

// Cleaning the output again finds nothing and changes nothing.
TEST(BvhRotationsHand, CleaningTheOutputAgainChangesNothing) {
  const Take take = ParseText(MakeHandTake().text);
  const BvhRotationClean once = CleanBvhRotations(*take.bvh).value();
  Take written = take;
  written.bvh = once.record;
  const Take back = ParseText(FormatBvh(written).value());
  const BvhRotationClean twice = CleanBvhRotations(*back.bvh).value();
  for (const JointRotationReport& j : twice.joints) {
    EXPECT_TRUE(j.spike_rows.empty()) << j.name;
    EXPECT_EQ(j.euler_wraps + j.gimbal_flips + j.rows_changed, 0) << j.name;
  }
  EXPECT_EQ(twice.record.motion_text, back.bvh->motion_text);
}

// Off: nothing changes at all.
TEST(BvhRotationsHand, EverythingOffChangesNothing) {
  const Take take = ParseText(MakeHandTake().text);
  BvhRotationCleanOptions o;
  o.fix_wraps = false;
  o.remove_spikes = false;
  const BvhRotationClean r = CleanBvhRotations(*take.bvh, o).value();
  EXPECT_EQ(r.record.motion_text, take.bvh->motion_text);
}

// With `smooth`, every row that is not a spike within the tolerance of the capture.
TEST(BvhRotationsHand, SmoothKeepsEveryRowWithinTheTolerance) {
  const Take take = ParseText(MakeHandTake().text);
  const Skeleton s = SkeletonFromBvh(*take.bvh).value();
  BvhRotationCleanOptions o;
  o.smooth = true;
  o.tolerance_deg = 0.05;
  const BvhRotationClean r = CleanBvhRotations(*take.bvh, o).value();
  for (size_t j = 0; j < r.joints.size(); ++j) {
    const JointRotationReport& report = r.joints[j];
    EXPECT_LE(report.max_change_deg, 0.05 + 1e-12) << report.name;
    for (Eigen::Index f = 0; f < take.bvh->motion.rows(); ++f) {
      if (std::binary_search(report.spike_rows.begin(), report.spike_rows.end(), f)) continue;
      ASSERT_LE(AngleDeg(RowRotation(s, r.record, j, f), RowRotation(s, *take.bvh, j, f)),
                0.05 + 1e-12)
          << report.name << " row " << f;
    }
  }
  EXPECT_LE(LargestChannelJump(s, r.record), 180.0);
}

// A skeleton the rotation cleanup cannot read (a joint turning about Z, X and Z again): the
// take is still cleaned, its rotations written as read, and a warning says why.
TEST(BvhRotationsHand, ASkeletonWithARepeatedAxisKeepsItsRotationsWithAWarning) {
  std::string text = MakeHandTake().text;
  const std::string arm = "CHANNELS 3 Zrotation Yrotation Xrotation\n\t\t\tEnd Site";
  const size_t at = text.find(arm);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, arm.size(), "CHANNELS 3 Zrotation Xrotation Zrotation\n\t\t\tEnd Site");
  const Take in = ParseText(text);
  ASSERT_TRUE(in.bvh);
  EXPECT_FALSE(CleanBvhRotations(*in.bvh).ok());
  const CleanResult r = CleanTake(in).value();
  EXPECT_TRUE(r.report.rotations.empty());
  EXPECT_EQ(r.take.bvh->motion_text, in.bvh->motion_text);
  bool warned = false;
  for (const CleanWarning& w : r.report.warnings) {
    if (w.kind != CleanWarningKind::kRotationsLeft) continue;
    warned = true;
    EXPECT_NE(w.message.find("Arm"), std::string::npos) << w.message;
  }
  EXPECT_TRUE(warned);
  EXPECT_STREQ(CleanWarningKindName(CleanWarningKind::kRotationsLeft), "rotations_left");
}

// The joints are cleaned in parallel: the same rows and reports on one thread.
TEST(BvhRotationsRealFiles, TheResultDoesNotDependOnTheNumberOfThreads) {
  MOCAP_NEED_CAPTURE_DATA();
  const Take in = ReadBvh(testing::CapturePath("cmu_131_03.bvh")).value().take;
  Result<BvhRotationClean> one = Status(ErrorCode::kInvalidArgument, "not run");
  oneapi::tbb::task_arena single(1);
  single.execute([&] { one = CleanBvhRotations(*in.bvh); });
  const BvhRotationClean all = CleanBvhRotations(*in.bvh).value();
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one->record.motion_text, all.record.motion_text);
  ASSERT_EQ(one->joints.size(), all.joints.size());
  for (size_t j = 0; j < all.joints.size(); ++j) {
    EXPECT_EQ(one->joints[j].name, all.joints[j].name);
    EXPECT_EQ(one->joints[j].spike_rows, all.joints[j].spike_rows);
    EXPECT_EQ(one->joints[j].rows_changed, all.joints[j].rows_changed);
  }
}

TEST(BvhRotationsOptions, ValidateNamesTheField) {
  EXPECT_TRUE(BvhRotationCleanOptions().Validate().ok());
  BvhRotationCleanOptions o;
  o.text_jump_deg = 400.0;
  EXPECT_NE(o.Validate().message().find("text_jump_deg"), std::string::npos);
  o = BvhRotationCleanOptions();
  o.tolerance_deg = -1.0;
  EXPECT_NE(o.Validate().message().find("tolerance_deg"), std::string::npos);
  o = BvhRotationCleanOptions();
  o.spikes.outlier_sigmas = 0.0;
  EXPECT_NE(o.Validate().message().find("outlier_sigmas"), std::string::npos);
  o = BvhRotationCleanOptions();
  o.spikes.max_neighbour_rows = 1;
  EXPECT_NE(o.Validate().message().find("max_neighbour_rows"), std::string::npos);
  RotationSpikeOptions spikes;
  spikes.max_spike_rows = 0;
  EXPECT_NE(spikes.Validate().message().find("max_spike_rows"), std::string::npos);
  EXPECT_FALSE(FindRotationSpikes(Eigen::MatrixX4d::Zero(3, 4), spikes).ok());
  CleanOptions clean;
  clean.rotations.text_jump_deg = 0.0;
  EXPECT_NE(clean.Validate().message().find("text_jump_deg"), std::string::npos);
}

// Seeded random smooth rotations (sums of sines in the rotation vector), 0.05 degrees of
// noise per axis, and runs of one to three spike rows of 8 to 30 degrees, in every order.
TEST(BvhRotationsRandom, SpikesFoundInEveryEulerOrder) {
  constexpr int kFrames = 720, kSeeds = 4, kRuns = 10;
  for (const EulerOrder& order : AllEulerOrders()) {
    int64_t truth_rows = 0, found = 0, false_positives = 0;
    double worst_back = 0.0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      std::mt19937_64 rng(static_cast<uint64_t>(seed * 97 + order.axes[0] * 7 + order.axes[1]));
      testing::PortableUniform u;
      testing::PortableNormal noise(0.0, 0.05);
      Eigen::Vector3d amp, freq, phase;
      for (int k = 0; k < 3; ++k) {
        amp[k] = 20.0 + 40.0 * u(rng);
        freq[k] = 0.2 + 1.0 * u(rng);
        phase[k] = 2 * kPi * u(rng);
      }
      std::vector<Eigen::Quaterniond> truth, written;
      for (int f = 0; f < kFrames; ++f) {
        const double t = f / 120.0;
        Eigen::Vector3d v;
        for (int k = 0; k < 3; ++k) v[k] = amp[k] * std::sin(2 * kPi * freq[k] * t + phase[k]);
        const Eigen::Quaterniond q =
            v.norm() > 0 ? Turn(v.norm(), v) : Eigen::Quaterniond::Identity();
        truth.push_back(q);
        const Eigen::Vector3d n(noise(rng), noise(rng), noise(rng));
        written.push_back(q * Turn(n.norm(), n));
      }
      std::set<int64_t> spikes;
      for (int run = 0; run < kRuns; ++run) {
        const int first = 20 + run * (kFrames - 40) / kRuns + static_cast<int>(20 * u(rng));
        const int length = 1 + static_cast<int>(3 * u(rng)) % 3;
        const Eigen::Vector3d axis(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
        const double size = 8.0 + 22.0 * u(rng);
        for (int f = first; f < first + length; ++f) {
          written[static_cast<size_t>(f)] = written[static_cast<size_t>(f)] * Turn(size, axis);
          spikes.insert(f);
        }
      }
      // One joint, written nearest the previous row (no text discontinuity).
      std::vector<std::vector<std::string>> rows;
      Eigen::Vector3d near = Eigen::Vector3d::Zero();
      for (int f = 0; f < kFrames; ++f) {
        near = EulerFromQuaternion(order, written[static_cast<size_t>(f)], near);
        std::vector<std::string> row = {"0", "0", "0"};
        for (int c = 0; c < 3; ++c) row.push_back(Fixed(near[c]));
        for (int c = 0; c < 6; ++c) row.push_back("0");
        rows.push_back(row);
      }
      const Take take = ParseText(ChainBvh({order, EulerOrder{}, EulerOrder{}}, rows));
      const Skeleton s = SkeletonFromBvh(*take.bvh).value();
      const BvhRotationClean r = CleanBvhRotations(*take.bvh).value();
      const JointRotationReport& j = r.joints[0];
      truth_rows += static_cast<int64_t>(spikes.size());
      for (int64_t row : j.spike_rows) {
        if (spikes.count(row)) {
          ++found;
          worst_back = std::max(worst_back, AngleDeg(RowRotation(s, r.record, 0, row),
                                                     truth[static_cast<size_t>(row)]));
        } else {
          ++false_positives;
        }
      }
      EXPECT_LT(j.max_change_deg, kSameRotationDeg) << order.Name();
      EXPECT_LE(LargestChannelJump(s, r.record), 180.0) << order.Name();
    }
    const double recall = static_cast<double>(found) / static_cast<double>(truth_rows);
    std::printf(
        "order %s: %lld of %lld spike rows found (recall %.3f), %lld false positives, "
        "worst found row %.3f deg from the truth\n",
        order.Name().c_str(), static_cast<long long>(found), static_cast<long long>(truth_rows),
        recall, static_cast<long long>(false_positives), worst_back);
    EXPECT_GE(recall, 0.95) << order.Name();
    EXPECT_LE(false_positives, 2) << order.Name();
    EXPECT_LT(worst_back, 0.5) << order.Name();
  }
}

// Spikes punched into the CMU captures' rotations (the originals kept), cleaned, and scored
// against the originals beside leaving them and the slerp of the two rows around each run.
TEST(BvhRotationsRealFiles, PunchedSpikesComeBackNearTheOriginals) {
  MOCAP_NEED_CAPTURE_DATA();
  for (const char* file : {"cmu_131_01.bvh", "cmu_131_03.bvh"}) {
    const Take original = ReadBvh(testing::CapturePath(file)).value().take;
    const BvhRecord& truth = *original.bvh;
    const Skeleton s = SkeletonFromBvh(truth).value();
    BvhRecord punched = truth;
    std::mt19937_64 rng(131);
    testing::PortableUniform u;
    const Eigen::Index frames = truth.motion.rows();
    std::map<size_t, std::vector<std::pair<Eigen::Index, Eigen::Index>>> runs;  // per joint
    int64_t punched_rows = 0;
    for (size_t j = 0; j < s.joints.size(); ++j) {
      const SkeletonJoint& joint = s.joints[j];
      if (joint.rotation_columns.size() != 3) continue;
      for (int k = 0; k < 8; ++k) {
        const Eigen::Index first =
            30 + k * (frames - 60) / 8 + static_cast<Eigen::Index>(30 * u(rng));
        const Eigen::Index length = 1 + static_cast<Eigen::Index>(3 * u(rng)) % 3;
        const Eigen::Vector3d axis(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
        const double size = 10.0 + 20.0 * u(rng);
        for (Eigen::Index f = first; f < first + length; ++f) {
          Eigen::Vector3d near;
          for (int c = 0; c < 3; ++c) near[c] = truth.motion(f, joint.rotation_columns[c]);
          const Eigen::Vector3d a = EulerFromQuaternion(
              joint.order, RowRotation(s, truth, j, f) * Turn(size, axis), near);
          for (int c = 0; c < 3; ++c) {
            const int col = joint.rotation_columns[static_cast<size_t>(c)];
            punched.motion_text[static_cast<size_t>(f)][static_cast<size_t>(col)] = Fixed(a[c], 4);
            punched.motion(f, col) = std::stod(Fixed(a[c], 4));
          }
          ++punched_rows;
        }
        runs[j].emplace_back(first, first + length - 1);
      }
    }
    const BvhRotationClean r = CleanBvhRotations(punched).value();
    double sum_clean = 0, sum_leave = 0, sum_slerp = 0, max_clean = 0, max_slerp = 0;
    double found_clean = 0, found_slerp = 0;  // over the punched rows found
    int64_t found = 0, extra = 0;
    size_t report_index = 0;
    for (size_t j = 0; j < s.joints.size(); ++j) {
      if (s.joints[j].rotation_columns.empty()) continue;
      const JointRotationReport& rep = r.joints[report_index++];
      ASSERT_EQ(rep.name, s.joints[j].name);
      std::set<Eigen::Index> rows;
      for (const auto& [a, b] : runs[j]) {
        const Eigen::Quaterniond before = RowRotation(s, truth, j, a - 1),
                                 after = RowRotation(s, truth, j, b + 1);
        for (Eigen::Index f = a; f <= b; ++f) {
          rows.insert(f);
          const Eigen::Quaterniond want = RowRotation(s, truth, j, f);
          const double e_clean = AngleDeg(RowRotation(s, r.record, j, f), want);
          const double e_leave = AngleDeg(RowRotation(s, punched, j, f), want);
          const double e_slerp = AngleDeg(
              before.slerp(static_cast<double>(f - a + 1) / static_cast<double>(b - a + 2), after),
              want);
          if (std::binary_search(rep.spike_rows.begin(), rep.spike_rows.end(), f)) {
            found_clean += e_clean;
            found_slerp += e_slerp;
          }
          sum_clean += e_clean;
          sum_leave += e_leave;
          sum_slerp += e_slerp;
          max_clean = std::max(max_clean, e_clean);
          max_slerp = std::max(max_slerp, e_slerp);
        }
      }
      for (int64_t f : rep.spike_rows) (rows.count(f) ? found : extra) += 1;
      // Rows that are not spikes keep their rotation.
      EXPECT_LT(rep.max_change_deg, kSameRotationDeg) << rep.name;
    }
    const double n = static_cast<double>(punched_rows);
    std::printf(
        "%s: %lld punched rows (10-30 deg), %lld found, %lld other rows replaced; mean "
        "error to the original: cleaned %.3f deg (max %.3f), left as is %.3f, slerp of the "
        "neighbours %.3f (max %.3f); on the rows found: cleaned %.3f, slerp %.3f\n",
        file, static_cast<long long>(punched_rows), static_cast<long long>(found),
        static_cast<long long>(extra), sum_clean / n, max_clean, sum_leave / n, sum_slerp / n,
        max_slerp, found_clean / static_cast<double>(found),
        found_slerp / static_cast<double>(found));
    EXPECT_LT(sum_clean, 0.1 * sum_leave) << file;
    // About the slerp of the neighbours overall. A few of the 466 rows sit at the detector's
    // threshold, and which of them are found depends on the compiler's rounding: on
    // cmu_131_01 GCC's build finds 461 (mean 0.218 deg against the slerp's 0.205), clang's
    // 458 (0.288); each row missed is left 10-30 deg off. The rows found are held tighter
    // just below (found_clean < found_slerp).
    EXPECT_LE(sum_clean, 1.5 * sum_slerp) << file;
    EXPECT_LT(found_clean, found_slerp) << file;
    EXPECT_GE(static_cast<double>(found), 0.95 * n) << file;
    EXPECT_LE(extra, 5) << file;
  }
}

// The unmodified captures through CleanTake: what changes, that the output reads back with
// rigid bones, and that cleaning it again changes no rotation.
TEST(BvhRotationsRealFiles, UnmodifiedCapturesCleanedTwice) {
  MOCAP_NEED_CAPTURE_DATA();
  for (const char* file : {"cmu_131_01.bvh", "cmu_131_03.bvh"}) {
    const Take in = ReadBvh(testing::CapturePath(file)).value().take;
    const CleanResult once = CleanTake(in).value();
    const CleanReport& r = once.report;
    std::printf(
        "%s: %zu joints, %lld rotation spikes, %lld wraps, %lld flips, %lld rows "
        "changed, largest change elsewhere %.2g deg\n",
        file, r.rotations.size(), static_cast<long long>(r.rotation_spikes),
        static_cast<long long>(r.euler_wraps), static_cast<long long>(r.gimbal_flips),
        static_cast<long long>(r.rotation_rows_changed), r.max_rotation_change_deg);
    for (const JointRotationReport& j : r.rotations) {
      // Only the right thumb, whose text jumps between the two Euler solutions near the
      // lock, changes (docs/rotations.md); every other joint is written as read.
      if (j.name != "RThumb") EXPECT_EQ(j.rows_changed, 0) << file << " " << j.name;
      if (j.rows_changed > 0)
        std::printf("  %s: spikes %zu, wraps %lld, flips %lld, rows %lld, sigma %.4f deg\n",
                    j.name.c_str(), j.spike_rows.size(), static_cast<long long>(j.euler_wraps),
                    static_cast<long long>(j.gimbal_flips), static_cast<long long>(j.rows_changed),
                    j.noise_sigma_deg);
    }
    EXPECT_LT(r.max_rotation_change_deg, kSameRotationDeg);
    const std::string text = FormatBvh(once.take).value();
    const Take back = ParseBvh(text, file).value().take;
    const Skeleton s = SkeletonFromBvh(*back.bvh).value();
    EXPECT_LE(LargestChannelJump(s, *back.bvh), 180.0);
    // The output's tracks are the file's forward kinematics, bones rigid.
    for (size_t j = 0; j < back.bvh->joints.size(); ++j) {
      const BvhJoint& joint = back.bvh->joints[j];
      if (joint.parent < 0) continue;
      const double length = joint.offset.norm() * back.bvh->unit_mm;
      for (int64_t f = 0; f < back.FrameCount(); ++f) {
        const double d = (back.tracks[j].positions_mm.row(f) -
                          back.tracks[static_cast<size_t>(joint.parent)].positions_mm.row(f))
                             .norm();
        ASSERT_NEAR(d, length, 1e-9) << joint.name << " frame " << f;
        ASSERT_LT(
            (back.tracks[j].positions_mm.row(f) - once.take.tracks[j].positions_mm.row(f)).norm(),
            1e-6)
            << joint.name << " frame " << f;
      }
    }
    const CleanResult twice = CleanTake(back).value();
    EXPECT_EQ(twice.report.rotation_spikes, 0) << file;
    EXPECT_EQ(twice.report.euler_wraps, 0) << file;
    EXPECT_EQ(twice.report.gimbal_flips, 0) << file;
    EXPECT_EQ(twice.report.rotation_rows_changed, 0) << file;
    // The root's position channels follow the rotations' rule: no spike in these takes, so
    // every row is as captured, and the second cleanup writes the first's bytes again.
    for (size_t j = 0; j < in.bvh->joints.size(); ++j) {
      if (in.bvh->joints[j].parent >= 0) continue;
      EXPECT_TRUE(once.take.tracks[j].positions_mm == in.tracks[j].positions_mm)
          << file << " root " << in.bvh->joints[j].name;
    }
    EXPECT_EQ(FormatBvh(twice.take).value(), text) << file;
  }
}

// The report's counts are what changed between the rows of the input and output files.
TEST(BvhRotationsReport, CountsMatchTheRowsOfTheFiles) {
  std::vector<std::string> texts = {MakeHandTake().text};
  if (std::filesystem::is_directory(testing::CaptureDir())) {
    // The CMU walk with a wrap from row 300 on one channel, a flip at row 500 and a spike.
    Take cmu = ReadBvh(testing::CapturePath("cmu_131_01.bvh")).value().take;
    BvhRecord& r = *cmu.bvh;
    const Skeleton s = SkeletonFromBvh(r).value();
    const SkeletonJoint& knee = s.joints[static_cast<size_t>(s.Find("LeftKnee"))];
    for (Eigen::Index f = 300; f < r.motion.rows(); ++f) {
      const int col = knee.rotation_columns[2];
      r.motion(f, col) += 360.0;
      r.motion_text[static_cast<size_t>(f)][static_cast<size_t>(col)] = Fixed(r.motion(f, col), 4);
    }
    const SkeletonJoint& chest = s.joints[static_cast<size_t>(s.Find("Chest"))];
    const Eigen::Vector3d a(r.motion(500, chest.rotation_columns[0]),
                            r.motion(500, chest.rotation_columns[1]),
                            r.motion(500, chest.rotation_columns[2]));
    const Eigen::Vector3d other(Wrapped(a[0] + 180.0), Wrapped(180.0 - a[1]),
                                Wrapped(a[2] + 180.0));
    for (int c = 0; c < 3; ++c) {
      r.motion(500, chest.rotation_columns[static_cast<size_t>(c)]) = other[c];
      r.motion_text[500][static_cast<size_t>(chest.rotation_columns[static_cast<size_t>(c)])] =
          Fixed(other[c], 4);
    }
    const int col = s.joints[static_cast<size_t>(s.Find("RightShoulder"))].rotation_columns[1];
    r.motion(700, col) += 25.0;
    r.motion_text[700][static_cast<size_t>(col)] = Fixed(r.motion(700, col), 4);
    texts.push_back(FormatBvh(cmu).value());
  }
  for (const std::string& text : texts) {
    const Take in = ParseText(text);
    const CleanResult cleaned = CleanTake(in).value();
    const Take out = ParseText(FormatBvh(cleaned.take).value());
    const Skeleton s = SkeletonFromBvh(*in.bvh).value();
    size_t index = 0;
    int64_t spikes = 0, changes = 0, rows = 0;
    for (size_t j = 0; j < s.joints.size(); ++j) {
      if (s.joints[j].rotation_columns.empty()) continue;
      const JointRotationReport& rep = cleaned.report.rotations[index++];
      SCOPED_TRACE(rep.name);
      const RowCounts c = CountRows(s, *in.bvh, *out.bvh, j, rep.spike_rows);
      EXPECT_EQ(c.changed, rep.rows_changed);
      EXPECT_EQ(c.rewritten, rep.rows_rewritten);
      EXPECT_EQ(c.relation_changes, rep.euler_wraps + rep.gimbal_flips);
      for (int64_t f : rep.spike_rows)
        EXPECT_FALSE(RowTextEqual(*in.bvh, *out.bvh, s.joints[j], f));
      spikes += static_cast<int64_t>(rep.spike_rows.size());
      changes += rep.euler_wraps + rep.gimbal_flips;
      rows += rep.rows_changed;
    }
    EXPECT_EQ(spikes, cleaned.report.rotation_spikes);
    EXPECT_EQ(changes, cleaned.report.euler_wraps + cleaned.report.gimbal_flips);
    EXPECT_EQ(rows, cleaned.report.rotation_rows_changed);
    EXPECT_GE(cleaned.report.euler_wraps, 1);
    EXPECT_GE(cleaned.report.gimbal_flips, 2);
    EXPECT_GE(cleaned.report.rotation_spikes, 1);
  }
}

class BvhRotationsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/bvh_rotations_test_" + std::to_string(::getpid());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_;
};

TEST_F(BvhRotationsCli, CleanWritesTheFixedRotationsAndReportsThem) {
  const std::string in = dir_ + "/hand.bvh", out = dir_ + "/out.bvh", report = dir_ + "/r.json";
  std::ofstream(in) << MakeHandTake().text;
  const testing::ToolRun run = testing::Mocap("clean " + in + " -o " + out + " --report " + report);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("2 spikes replaced, 1 Euler wraps and 2 gimbal flips"),
            std::string::npos)
      << run.output;
  std::ifstream report_file(report);
  const nlohmann::json j = nlohmann::json::parse(report_file);
  EXPECT_EQ(j["totals"]["rotation_spikes"], 2);
  EXPECT_EQ(j["totals"]["euler_wraps"], 1);
  EXPECT_EQ(j["totals"]["gimbal_flips"], 2);
  EXPECT_EQ(j["totals"]["rotation_joints"], 3);
  ASSERT_EQ(j["rotations"].size(), 3u);
  EXPECT_EQ(j["rotations"][2]["name"], "Arm");
  // Frames as the file numbers them (from 1).
  EXPECT_EQ(j["rotations"][2]["spike_frames"],
            (nlohmann::json{HandTake::kSpikeRow + 1, HandTake::kSpikeRow + 2}));
  EXPECT_EQ(j["rotations"][0]["channels"], "ZYX");
  EXPECT_LT(j["rotations"][1]["max_change_deg"].get<double>(), kSameRotationDeg);
  EXPECT_GT(j["rotations"][1]["tolerance_deg"].get<double>(), 0.0);
  for (const auto& m : j["markers"]) EXPECT_EQ(m["from_rotations"], m["name"] != "Hips");
  // The output reads back with the rotations the library writes.
  const Take written = ReadBvh(out).value().take;
  const Take input = ParseText(MakeHandTake().text);
  const BvhRotationClean direct = CleanBvhRotations(*input.bvh).value();
  const Skeleton s = SkeletonFromBvh(*written.bvh).value();
  for (size_t joint = 0; joint < 3; ++joint) {
    for (Eigen::Index f = 0; f < written.bvh->motion.rows(); ++f)
      ASSERT_TRUE(RowTextEqual(*written.bvh, direct.record, s.joints[joint], f)) << f;
  }
  // A smoothing run through the config file.
  const std::string config = dir_ + "/c.json", smooth = dir_ + "/smooth.bvh";
  std::ofstream(config) << R"({"smooth_rotations": true, "rotation_tolerance_deg": 0.05})";
  const testing::ToolRun again =
      testing::Mocap("clean " + in + " -o " + smooth + " --config " + config + " -q");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  std::ofstream(config) << R"({"smooth_rotations": 1})";
  EXPECT_EQ(testing::Mocap("clean " + in + " -o " + smooth + " --config " + config).exit_code, 2);
}

}  // namespace
}  // namespace mocap
