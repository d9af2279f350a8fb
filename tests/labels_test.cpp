// Repeated labels (take/labels.h, docs/formats.md "Repeated labels"): every point kept under a
// name of its own (LABEL#2, ...), a duplicate_label warning, the file's labels written back,
// and the new names addressing the points in edit lists, --marker and `mocap info`.
#include "mocap/take/labels.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "capture_data.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/take_file.h"
#include "tool_runner.h"

namespace mocap {
namespace {

using testing::Mocap;
using testing::ScratchDirTest;
using testing::ToolRun;
using Json = nlohmann::json;

std::vector<std::string> Names(const Take& take) {
  std::vector<std::string> names;
  for (const Track& t : take.tracks) names.push_back(t.name);
  return names;
}

Take TakeNamed(const std::vector<std::string>& names) {
  Take take;
  take.frame_rate_hz = 100;
  for (size_t i = 0; i < names.size(); ++i)
    take.tracks.push_back({names[i], Eigen::MatrixX3d::Constant(3, 3, static_cast<double>(i))});
  return take;
}

size_t Count(const std::string& text, const std::string& part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

TEST(MakeNamesUnique, RepeatsGetTheFirstFreeNumberAndKeepTheirLabel) {
  Take take = TakeNamed({"A", "A", "A#2", "B", "A"});
  const std::vector<RepeatedLabel> repeated = MakeNamesUnique(&take);
  // A#2 is the file's own label: the second A skips it.
  EXPECT_EQ(Names(take), (std::vector<std::string>{"A", "A#3", "A#2", "B", "A#4"}));
  ASSERT_EQ(repeated.size(), 1u);
  EXPECT_EQ(repeated[0].label, "A");
  EXPECT_EQ(repeated[0].points, (std::vector<int64_t>{0, 1, 4}));
  EXPECT_EQ(repeated[0].names, (std::vector<std::string>{"A", "A#3", "A#4"}));
  for (size_t i : {0, 1, 4}) EXPECT_EQ(take.tracks[i].FileLabel(), "A") << i;
  EXPECT_EQ(take.tracks[2].FileLabel(), "A#2");
  EXPECT_TRUE(take.tracks[0].file_label.empty());
  // The take remembers which labels it shares, and a second pass changes nothing.
  const std::vector<RepeatedLabel> again = RepeatedLabels(take);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].names, repeated[0].names);
  EXPECT_TRUE(MakeNamesUnique(&take).empty());
  EXPECT_EQ(Names(take)[1], "A#3");
  const std::string w = RepeatedLabelWarning(repeated[0], "f.trc");
  EXPECT_EQ(w,
            "f.trc: duplicate_label: 'A' is the label of 3 points (indices 0, 1 and 4, from 0); "
            "the first is named 'A', the others 'A#3' and 'A#4' (in edit lists, --marker and "
            "Python); files written keep the label 'A'");
}

TEST(MakeNamesUnique, RepeatsOfARepeatAndOfTwoLabelsNeverCollide) {
  Take take = TakeNamed({"A#2", "A", "A#2", "A", "A#3"});
  MakeNamesUnique(&take);
  EXPECT_EQ(Names(take), (std::vector<std::string>{"A#2", "A", "A#2#2", "A#4", "A#3"}));
  Take none = TakeNamed({"A", "B"});
  EXPECT_TRUE(MakeNamesUnique(&none).empty());
  EXPECT_EQ(Names(none), (std::vector<std::string>{"A", "B"}));
}

class RepeatedLabelFiles : public ScratchDirTest {
 protected:
  // Read, checked for the renaming and its warning, written as `out` (its bytes).
  std::string ReadAndWrite(const std::string& path, const std::string& out) {
    Result<TakeRead> read = ReadTake(path);
    EXPECT_TRUE(read.ok()) << read.status().ToString();
    if (!read.ok()) return {};
    EXPECT_EQ(Names(read->take), (std::vector<std::string>{"RKNE", "B", "RKNE#2"}));
    EXPECT_EQ(read->take.tracks[2].positions_mm(0, 0), 7.0);  // the second point's own values
    size_t warned = 0;
    for (const std::string& w : read->warnings) {
      if (w.find("duplicate_label: 'RKNE' is the label of 2 points (indices 0 and 2") !=
          std::string::npos)
        ++warned;
    }
    EXPECT_EQ(warned, 1u) << ::testing::PrintToString(read->warnings);
    EXPECT_TRUE(WriteTake(read->take, dir_ + "/" + out).ok());
    return ReadFileToString(dir_ + "/" + out).value();
  }
};

TEST_F(RepeatedLabelFiles, ATrcWithARepeatedLabelKeepsBothAndWritesTheLabelBack) {
  const std::string trc = Write(
      "dup.trc",
      "PathFileType\t4\t(X/Y/Z)\tdup.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNu"
      "mFrames\n"
      "100\t100\t2\t3\tmm\t100\t1\t2\n"
      "Frame#\tTime\tRKNE\t\t\tB\t\t\tRKNE\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3\n\n"
      "1\t0\t1\t2\t3\t4\t5\t6\t7\t8\t9\n2\t0.01\t1\t2\t3\t4\t5\t6\t7\t8\t9\n");
  std::filesystem::create_directories(dir_ + "/copy");  // line 1 names the file: the same name
  const std::string out = ReadAndWrite(trc, "copy/dup.trc");
  EXPECT_EQ(out, ReadFileToString(trc).value());  // the file's labels, byte for byte
  EXPECT_EQ(Count(out, "RKNE#2"), 0u);
  // Written as CSV: the file's labels as column names, which read back as they did.
  const std::string csv = ReadAndWrite(trc, "out.csv");
  EXPECT_EQ(Count(csv, ",RKNE_x,"), 2u) << csv;
  EXPECT_EQ(Count(csv, "RKNE#2"), 0u);
  ReadAndWrite(dir_ + "/out.csv", "again.csv");
  EXPECT_EQ(ReadFileToString(dir_ + "/again.csv").value(), csv);
}

TEST_F(RepeatedLabelFiles, ACsvWithARepeatedLabelKeepsBothAndWritesTheLabelBack) {
  const std::string csv =
      Write("dup.csv",
            "# frame_rate_hz: 100\n"
            "frame,time_s,RKNE_x,RKNE_y,RKNE_z,B_x,B_y,B_z,RKNE_x,RKNE_y,RKNE_z\n"
            "0,0,1,2,3,4,5,6,7,8,9\n"
            "1,0.01,1,2,3,4,5,6,7,8,9\n");
  const std::string out = ReadAndWrite(csv, "out.csv");
  EXPECT_EQ(Count(out, ",RKNE_x,"), 2u) << out;
  EXPECT_EQ(Count(out, "RKNE#2"), 0u);
  const std::string trc = ReadAndWrite(csv, "out.trc");
  EXPECT_EQ(Count(trc, "\tRKNE\t"), 2u) << trc;
  EXPECT_EQ(Count(trc, "RKNE#2"), 0u);
}

// BTK's Gait.c3d: RKNE, RANK, LKNE, LANK, RFOO and LFOO label two points each.
const char* const kGait = "btk_Gait.c3d";
const std::vector<std::string> kGaitRepeats = {"RKNE", "RANK", "LKNE", "LANK", "RFOO", "LFOO"};

TEST(RepeatedLabelsOfARealC3d, AreRenamedWarnedAndWrittenBackByteForByte) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string path = testing::CapturePath(kGait);
  Result<TakeRead> read = ReadTake(path);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  const std::vector<RepeatedLabel> repeated = RepeatedLabels(read->take);
  ASSERT_EQ(repeated.size(), kGaitRepeats.size());
  for (size_t k = 0; k < repeated.size(); ++k) {
    EXPECT_EQ(repeated[k].label, kGaitRepeats[k]);
    EXPECT_EQ(repeated[k].names,
              (std::vector<std::string>{kGaitRepeats[k], kGaitRepeats[k] + "#2"}));
    ASSERT_NE(read->take.FindTrack(kGaitRepeats[k] + "#2"), nullptr);
  }
  size_t warned = 0;
  for (const std::string& w : read->warnings) warned += w.find("duplicate_label: '") != w.npos;
  EXPECT_EQ(warned, kGaitRepeats.size()) << ::testing::PrintToString(read->warnings);
  // Written back: the bytes are those of the take with the file's labels as its names (what
  // was written before the renaming), and read again the names come back the same.
  Take as_labelled = read->take;
  for (Track& t : as_labelled.tracks) t.name = t.FileLabel(), t.file_label.clear();
  const Result<std::string> written = FormatTake(read->take, "out.c3d");
  ASSERT_TRUE(written.ok()) << written.status().ToString();
  EXPECT_TRUE(*written == FormatTake(as_labelled, "out.c3d").value());
  EXPECT_EQ(Count(*written, "RKNE#2"), 0u);
  for (const char* format : {"out.trc", "out.csv"}) {
    const std::string text = FormatTake(read->take, format).value();
    EXPECT_TRUE(text == FormatTake(as_labelled, format).value()) << format;
    EXPECT_EQ(Count(text, "#2"), 0u) << format;
  }
}

class RepeatedLabelsInTheTool : public ScratchDirTest {};

TEST_F(RepeatedLabelsInTheTool, InfoWarnsOfEachRepeatedLabelInTextAndJson) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string path = testing::CapturePath(kGait);
  ToolRun r = Mocap("info " + path);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const std::string& label : kGaitRepeats) {
    EXPECT_NE(r.output.find("warning: " + path + ": duplicate_label: '" + label +
                            "' is the label of 2 points"),
              std::string::npos)
        << label << "\n"
        << r.output;
    EXPECT_NE(r.output.find(label + "#2"), std::string::npos) << label;  // in the table
  }
  r = Mocap("info --json " + path);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json j = Json::parse(r.output);
  ASSERT_EQ(j["duplicate_labels"].size(), kGaitRepeats.size()) << j["duplicate_labels"].dump();
  for (size_t k = 0; k < kGaitRepeats.size(); ++k) {
    const Json& d = j["duplicate_labels"][k];
    EXPECT_EQ(d["label"], kGaitRepeats[k]);
    EXPECT_EQ(d["count"], 2);
    EXPECT_EQ(d["names"], Json::array({kGaitRepeats[k], kGaitRepeats[k] + "#2"}));
    const int64_t second = d["point_indices"][1].get<int64_t>();
    EXPECT_EQ(j["markers"][second]["name"], kGaitRepeats[k] + "#2");
  }
  size_t warned = 0;
  for (const Json& w : j["warnings"])
    warned += w.get<std::string>().find(": duplicate_label: '") != std::string::npos;
  EXPECT_EQ(warned, kGaitRepeats.size());
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  size_t at = 0;
  for (size_t comma; (comma = line.find(',', at)) != std::string::npos; at = comma + 1)
    fields.push_back(line.substr(at, comma - at));
  fields.push_back(line.substr(at));
  return fields;
}

// The x, y, z fields on every data row of a CSV's `nth` (from 0) point labelled `label`.
std::vector<std::string> Columns(const std::string& csv, const std::string& label, size_t nth) {
  std::vector<std::string> out;
  size_t line_start = 0, first = 0;
  bool header_seen = false;
  while (line_start < csv.size()) {
    const size_t end = csv.find('\n', line_start);
    const std::string line = csv.substr(line_start, end - line_start);
    line_start = end == std::string::npos ? csv.size() : end + 1;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = Fields(line);
    if (!header_seen) {
      header_seen = true;
      size_t seen = 0;
      for (first = 0; first < fields.size(); ++first) {
        if (fields[first] == label + "_x" && seen++ == nth) break;
      }
      EXPECT_LT(first, fields.size()) << label << " " << nth;
      if (first >= fields.size()) return out;
      continue;
    }
    out.push_back(fields.at(first) + "," + fields.at(first + 1) + "," + fields.at(first + 2));
  }
  return out;
}

TEST_F(RepeatedLabelsInTheTool, AnEditOfTheSecondPointMovesItAndNotTheFirst) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string path = testing::CapturePath(kGait);
  Write("none.json", R"({"edits": []})");
  Write("move.json",
        R"({"edits": [{"op": "spatial_translate", "markers": ["RKNE#2"], "time_s": 2.0,
            "delta_mm": [0, 0, 40], "range_s": [1.5, 2.5]}]})");
  ToolRun r = Mocap("edit " + path + " --edits " + dir_ + "/none.json -o " + dir_ + "/none.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Mocap("edit " + path + " --edits " + dir_ + "/move.json -o " + dir_ + "/move.csv --report " +
            dir_ + "/report.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("duplicate_label: 'RKNE'"), std::string::npos) << r.output;
  const Json report = Json::parse(ReadFileToString(dir_ + "/report.json").value());
  EXPECT_NE(report["file_warnings"].dump().find("duplicate_label: 'RKNE' is the label of 2"),
            std::string::npos)
      << report.dump();
  const std::string none = ReadFileToString(dir_ + "/none.csv").value();
  const std::string moved = ReadFileToString(dir_ + "/move.csv").value();
  ASSERT_EQ(Count(moved, ",RKNE_x,"), 2u);  // the file's label for both columns
  EXPECT_EQ(Columns(moved, "RKNE", 0), Columns(none, "RKNE", 0));  // byte for byte
  EXPECT_NE(Columns(moved, "RKNE", 1), Columns(none, "RKNE", 1));
  EXPECT_EQ(Columns(moved, "RANK", 1), Columns(none, "RANK", 1));  // nor any other point
}

TEST_F(RepeatedLabelsInTheTool, TheMarkerFlagNamesTheSecondPoint) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string path = testing::CapturePath(kGait);
  const ToolRun r = Mocap("fit " + path + " --marker RKNE#2 -o " + dir_ + "/fit.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json j = Json::parse(ReadFileToString(dir_ + "/fit.json").value());
  ASSERT_EQ(j["markers"].size(), 1u);
  EXPECT_EQ(j["markers"][0]["name"], "RKNE#2");
}

}  // namespace
}  // namespace mocap
