#include "mocap/io/bvh.h"

#include <gtest/gtest.h>

#include <limits>

#include "capture_data.h"
#include "mocap/io/atomic_file.h"
#include "mocap/take/limits.h"

namespace mocap {
namespace {

// A root at the origin with a child 10 units up the y axis and an End Site 5 units along x.
// The root turns 90 degrees about Z, then 90 about X ("Zrotation Xrotation": R = Rz * Rx).
const char kChain[] =
    "HIERARCHY\nROOT R\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation "
    "Xrotation Yrotation\n"
    "\tJOINT C\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n"
    "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 5 0 0\n\t\t}\n\t}\n}\n"
    "MOTION\nFrames: 2\nFrame Time: 0.5\n"
    "0 0 0 0 0 0 0 0 0\n"
    "1 2 3 90 90 0 0 0 0\n";

TEST(Bvh, ForwardKinematicsFollowsTheChannelOrder) {
  BvhReadOptions options;
  options.unit_mm = 1.0;
  const Take t = ParseBvh(kChain, "chain.bvh", options).value().take;
  ASSERT_EQ(t.tracks.size(), 3u);
  EXPECT_EQ(t.tracks[2].name, "C_End");
  EXPECT_EQ(t.frame_rate_hz, 2.0);
  // Frame 1: no rotation.
  EXPECT_LT((t.tracks[1].positions_mm.row(0) - Eigen::RowVector3d(0, 10, 0)).norm(), 1e-12);
  EXPECT_LT((t.tracks[2].positions_mm.row(0) - Eigen::RowVector3d(5, 10, 0)).norm(), 1e-12);
  // Frame 2: Rz(90) Rx(90) applied to (0, 10, 0): Rx takes it to (0, 0, 10), Rz keeps z.
  // To (5, 10, 0): Rx gives (5, 0, 10), Rz gives (0, 5, 10). Plus the root at (1, 2, 3).
  EXPECT_LT((t.tracks[0].positions_mm.row(1) - Eigen::RowVector3d(1, 2, 3)).norm(), 1e-12);
  EXPECT_LT((t.tracks[1].positions_mm.row(1) - Eigen::RowVector3d(1, 2, 13)).norm(), 1e-12);
  EXPECT_LT((t.tracks[2].positions_mm.row(1) - Eigen::RowVector3d(1, 7, 13)).norm(), 1e-12);
}

TEST(Bvh, WritingKeepsRotationsAndFollowsAnEditedRoot) {
  Take t = ParseBvh(kChain, "chain.bvh").value().take;  // 10 mm units
  Result<std::string> same = FormatBvh(t);
  ASSERT_TRUE(same.ok());
  EXPECT_NE(same->find("1 2 3 90 90 0 0 0 0"), std::string::npos);  // untouched text
  // Move the root 25 mm along x at frame 2: its Xposition becomes 1 + 2.5 = 3.5 units.
  t.tracks[0].positions_mm(1, 0) += 25.0;
  const std::string edited = FormatBvh(t).value();
  EXPECT_NE(edited.find("3.5 2 3 90 90 0 0 0 0"), std::string::npos) << edited;
  const Take back = ParseBvh(edited, "edited.bvh").value().take;
  EXPECT_NEAR(back.tracks[0].positions_mm(1, 0), t.tracks[0].positions_mm(1, 0), 1e-12);
  // A take without a skeleton cannot become BVH.
  Take plain;
  plain.frame_rate_hz = 10;
  EXPECT_FALSE(FormatBvh(plain).ok());
}

TEST(Bvh, ErrorsNameTheLine) {
  struct Case {
    const char* text;
    const char* expected;
  } cases[] = {
      {"HIERARCHY\nROOT R\n{\n\tOFFSET 0 zero 0\n",
       "bad.bvh:4: OFFSET of 'R': expected a number, found 'zero'"},
      {"HIERARCHY\nROOT R\n{\n\tOFFSET 0 0 0\n\tCHANNELS 1 Wrotation\n",
       "bad.bvh:5: CHANNELS of 'R': expected Xposition"},
      {"HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame "
       "Time: 0.1\n1 2\n",
       "bad.bvh:10: expected 1 channel values, found 2"},
      {"HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\nMOTION\n",
       "joint 'R' is not closed"},
      {"SKELETON\n", "bad.bvh:1: expected 'HIERARCHY', found 'SKELETON'"},
  };
  for (const Case& c : cases) {
    Result<TakeRead> r = ParseBvh(c.text, "bad.bvh");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_NE(r.status().message().find(c.expected), std::string::npos) << r.status().message();
  }
}

// Two joints of one name are both read, and a warning says which a name lookup finds.
TEST(Bvh, TwoJointsOfOneNameAreReadWithAWarning) {
  std::string text = kChain;
  const size_t at = text.find("JOINT C");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 7, "JOINT R");
  const Result<TakeRead> r = ParseBvh(text, "twins.bvh");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->take.tracks.size(), 3u);
  EXPECT_EQ(r->take.tracks[1].name, "R");
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_EQ(r->warnings[0],
            "twins.bvh: two joints are named 'R' (joints 1 and 2 in file order); an edit, marker "
            "choice or report naming it means the first");
}

TEST(BvhRealFiles, CmuTakesReadWithRigidBonesAndRoundTrip) {
  MOCAP_NEED_CAPTURE_DATA();
  for (const auto& [file, frames] :
       {std::pair{"cmu_131_01.bvh", 994}, std::pair{"cmu_131_03.bvh", 1102}}) {
    SCOPED_TRACE(file);
    const std::string path = testing::CapturePath(file);
    Result<TakeRead> r = ReadBvh(path);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    const Take& t = r->take;
    const BvhRecord& rec = *t.bvh;
    EXPECT_EQ(t.FrameCount(), frames);
    EXPECT_EQ(t.frame_rate_hz, 120.0);  // Frame Time .0083333
    EXPECT_EQ(rec.channel_count, 96);
    EXPECT_EQ(t.tracks.size(), 38u);  // 31 joints and 7 End Sites
    int zyx = 0, zxy = 0;
    for (const BvhJoint& j : rec.joints) {
      if (j.channels.size() < 3) continue;
      const size_t k = j.channels.size() - 3;
      const bool z = j.channels[k] == BvhChannel::kZrotation;
      zyx += z && j.channels[k + 1] == BvhChannel::kYrotation ? 1 : 0;
      zxy += z && j.channels[k + 1] == BvhChannel::kXrotation ? 1 : 0;
    }
    EXPECT_EQ(zyx, 19);
    EXPECT_EQ(zxy, 12);
    // Bones are rigid: every joint stays |offset| from its parent in every frame.
    for (size_t j = 0; j < rec.joints.size(); ++j) {
      const BvhJoint& joint = rec.joints[j];
      if (joint.parent < 0 || joint.channels.size() > 3) continue;
      const double length = joint.offset.norm() * rec.unit_mm;
      for (int64_t f = 0; f < t.FrameCount(); f += 37) {
        const double d = (t.tracks[j].positions_mm.row(f) -
                          t.tracks[static_cast<size_t>(joint.parent)].positions_mm.row(f))
                             .norm();
        ASSERT_NEAR(d, length, 1e-9 * (1 + length)) << joint.name << " frame " << f;
      }
    }
    // Written back: the same skeleton and every value's text.
    const std::string text = FormatBvh(t).value();
    const Take back = ParseBvh(text, "back.bvh").value().take;
    EXPECT_EQ(back.bvh->motion_text, rec.motion_text);
    EXPECT_EQ(back.bvh->frame_time_text, rec.frame_time_text);
    EXPECT_TRUE(back.bvh->crlf);
    EXPECT_FALSE(back.bvh->motion_crlf);  // CMU's rows end in LF, their hierarchy in CRLF
    // The rows, as written, are the file's bytes: the line ending included.
    const std::string original = ReadFileToString(path).value();
    const size_t rows_in = original.find("Frame Time:"), rows_out = text.find("Frame Time:");
    ASSERT_NE(rows_in, std::string::npos);
    ASSERT_NE(rows_out, std::string::npos);
    EXPECT_EQ(text.substr(rows_out), original.substr(rows_in));
    for (size_t j = 0; j < rec.joints.size(); ++j) {
      EXPECT_EQ(back.bvh->joints[j].name, rec.joints[j].name);
      EXPECT_EQ(back.bvh->joints[j].channels, rec.joints[j].channels);
      EXPECT_EQ(back.bvh->joints[j].offset_text, rec.joints[j].offset_text);
      EXPECT_EQ(back.tracks[j].positions_mm, t.tracks[j].positions_mm);
    }
  }
  // The two takes share one skeleton.
  const Take a = ReadBvh(testing::CapturePath("cmu_131_01.bvh")).value().take;
  const Take b = ReadBvh(testing::CapturePath("cmu_131_03.bvh")).value().take;
  for (size_t j = 0; j < a.bvh->joints.size(); ++j)
    EXPECT_EQ(a.bvh->joints[j].offset, b.bvh->joints[j].offset);
}

TEST(Bvh, AByteOrderMarkIsSkipped) {
  const Result<TakeRead> plain = ParseBvh(kChain, "chain.bvh");
  const Result<TakeRead> bom = ParseBvh("\xEF\xBB\xBF" + std::string(kChain), "bom.bvh");
  ASSERT_TRUE(bom.ok()) << bom.status().ToString();
  ASSERT_EQ(bom->take.tracks.size(), plain->take.tracks.size());
  EXPECT_EQ(bom->take.tracks[0].name, "R");
  EXPECT_EQ(bom->take.tracks[2].positions_mm, plain->take.tracks[2].positions_mm);
  // Line numbers still count from the first line.
  Result<TakeRead> bad =
      ParseBvh("\xEF\xBB\xBFHIERARCHY\nROOT R\n{\n\tOFFSET 0 zero 0\n", "bom.bvh");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("bom.bvh:4: OFFSET of 'R'"), std::string::npos)
      << bad.status().message();
}

// A chain of `levels` joints (ROOT J0 ... J<levels-1>), each one unit above its parent,
// with one frame.
std::string DeepChain(int levels) {
  std::string text =
      "HIERARCHY\nROOT J0\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Xposition Yposition Zposition\n";
  for (int i = 1; i < levels; ++i)
    text += "JOINT J" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
  for (int i = 0; i < levels; ++i) text += "}\n";
  return text + "MOTION\nFrames: 1\nFrame Time: 0.01\n1 2 3\n";
}

TEST(Bvh, NestingBeyondTheLimitIsAnErrorNamingTheLine) {
  // The ROOT stands on line 2 and each JOINT 4 lines below its parent: J1000, level 1001,
  // on line 4002.
  Result<TakeRead> deep = ParseBvh(DeepChain(20000), "deep.bvh");
  ASSERT_FALSE(deep.ok());
  EXPECT_EQ(deep.status().message(),
            "deep.bvh:4002: 'JOINT' opens level 1001 of the hierarchy; at most 1000 nested levels "
            "are read");
  // At the limit: read, written and read back alike.
  Result<TakeRead> limit = ParseBvh(DeepChain(kMaxBvhDepth), "limit.bvh");
  ASSERT_TRUE(limit.ok()) << limit.status().ToString();
  const Take& t = limit->take;
  ASSERT_EQ(t.tracks.size(), static_cast<size_t>(kMaxBvhDepth));
  EXPECT_EQ(t.tracks.back().positions_mm.row(0),
            Eigen::RowVector3d(10, 20 + 10 * (kMaxBvhDepth - 1), 30));
  Result<std::string> written = FormatBvh(t);
  ASSERT_TRUE(written.ok()) << written.status().ToString();
  const Take back = ParseBvh(*written, "back.bvh").value().take;
  ASSERT_EQ(back.tracks.size(), t.tracks.size());
  EXPECT_EQ(back.tracks.back().positions_mm, t.tracks.back().positions_mm);
  EXPECT_EQ(back.bvh->joints.back().parent, kMaxBvhDepth - 2);
}

TEST(Bvh, TheWriterRefusesSkeletonsBuiltInCodeThatNoFileCouldHold) {
  Take t = ParseBvh(DeepChain(3), "chain.bvh").value().take;
  // A chain 20,000 joints deep, built in code: an error, not a stack overflow.
  Take deep = t;
  BvhRecord& r = *deep.bvh;
  while (r.joints.size() < 20000) {
    BvhJoint j = r.joints.back();
    j.parent = static_cast<int>(r.joints.size()) - 1;
    j.name = "K" + std::to_string(r.joints.size());
    r.joints.push_back(j);
  }
  Result<std::string> w = FormatBvh(deep);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.status().code(), ErrorCode::kInvalidArgument);
  EXPECT_NE(w.status().message().find(
                "joint 'K1000' is nested 1001 levels deep; at most 1000 levels are written"),
            std::string::npos)
      << w.status().message();
  // A joint that is its own parent (a cycle), and channels beyond the rows.
  Take cycle = t;
  cycle.bvh->joints[1].parent = 1;
  Result<std::string> c = FormatBvh(cycle);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find(
                "joint 'J1' (1) has parent 1; a parent must come before its children"),
            std::string::npos)
      << c.status().message();
  // A frame rate the reader would refuse.
  Take fast = t;
  fast.frame_rate_hz = 2e6;
  EXPECT_EQ(FormatBvh(fast).status().message(),
            "the frame rate 2e+06 Hz is outside the accepted 0.001 to 1000000 Hz");
  Take channels = t;
  channels.bvh->joints[2].channels.push_back(BvhChannel::kXrotation);
  EXPECT_FALSE(FormatBvh(channels).ok());
}

TEST(Bvh, FrameCountsAndTimesAreCheckedAndPrintedReadably) {
  const std::string head = "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\n";
  struct Case {
    std::string text;
    const char* expected;
  } cases[] = {
      {head + "Frames: 1\nFrame Time: 1e-12\n0\n",
       "bad.bvh:9: 'Frame Time: 1e-12' s is 1e+12 Hz; expected a frame rate of 0.001 to 1000000 "
       "Hz"},
      {head + "Frames: 1\nFrame Time: 0\n0\n",
       "bad.bvh:9: expected a positive frame time after 'Frame Time:', found '0'"},
      {head + "Frames: 1\nFrame Time: -0.01\n0\n", "bad.bvh:9: expected a positive frame time"},
      {head + "Frames: -3\nFrame Time: 0.01\n0\n",
       "bad.bvh:8: expected a frame count from 0 after 'Frames:', found '-3'"},
  };
  for (const Case& c : cases) {
    Result<TakeRead> r = ParseBvh(c.text, "bad.bvh");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_NE(r.status().message().find(c.expected), std::string::npos) << r.status().message();
  }
  // A frame count far from the rows: the rows are read, the count printed %g style.
  const TakeRead huge =
      ParseBvh(head + "Frames: 1e300\nFrame Time: 0.01\n0\n5\n", "huge.bvh").value();
  EXPECT_EQ(huge.take.FrameCount(), 2);
  ASSERT_EQ(huge.warnings.size(), 1u);
  EXPECT_EQ(huge.warnings[0],
            "huge.bvh: 'Frames: 1e+300' but the file holds 2 rows; following the rows");
}

TEST(Bvh, ValidateAcceptsTheDefaultUnitAndNamesABadOne) {
  EXPECT_TRUE(BvhReadOptions().Validate().ok());
  BvhReadOptions metres;
  metres.unit_mm = 1000.0;
  EXPECT_TRUE(metres.Validate().ok());
  for (const double unit : {0.0, -10.0, std::numeric_limits<double>::quiet_NaN(),
                            std::numeric_limits<double>::infinity(), 1e-308, 2e6}) {
    BvhReadOptions bad;
    bad.unit_mm = unit;
    const Status s = bad.Validate();
    EXPECT_EQ(s.code(), ErrorCode::kInvalidArgument) << unit;
    EXPECT_NE(s.message().find("BvhReadOptions::unit_mm must be a finite positive number of mm "
                               "per file unit"),
              std::string::npos)
        << s.message();
    // ParseBvh checks the options before the text.
    Result<TakeRead> refused = ParseBvh(kChain, "chain.bvh", bad);
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.status().message(), s.message());
  }
  BvhReadOptions zero;
  zero.unit_mm = 0.0;
  EXPECT_EQ(zero.Validate().message(),
            "BvhReadOptions::unit_mm must be a finite positive number of mm per file unit, from "
            "1e-6 to 1e6, is 0");
  BvhReadOptions limits;  // the bounds themselves are units
  limits.unit_mm = kMinBvhUnitMm;
  EXPECT_TRUE(limits.Validate().ok());
  limits.unit_mm = kMaxBvhUnitMm;
  EXPECT_TRUE(limits.Validate().ok());
}

TEST(Bvh, NonUtf8JointNamesAreKeptByteForByte) {
  // Latin-1 names (0xE9, 0xC7, and 0xA0, a no-break space there but no BVH whitespace).
  std::string text = kChain;
  text.replace(text.find("ROOT R"), 6, "ROOT T\xE9te");
  text.replace(text.find("JOINT C"), 7, "JOINT \xC7ou\xA0G");
  const TakeRead r = ParseBvh(text, "latin1.bvh").value();
  ASSERT_EQ(r.take.tracks.size(), 3u);
  EXPECT_EQ(r.take.tracks[0].name, "T\xE9te");
  EXPECT_EQ(r.take.tracks[1].name, "\xC7ou\xA0G");
  EXPECT_EQ(r.take.tracks[2].name, "\xC7ou\xA0G_End");
  EXPECT_EQ(FormatBvh(r.take).value(), text);
}

}  // namespace
}  // namespace mocap
