// Any text as an edit list, read and applied as `mocap edit IN --edits LIST -o OUT` applies it
// (ParseEditList, CheckEditsNameMarkers, then tools/mocap/edit_list_job.h's
// ApplyEditListToFit, the function `mocap edit` runs, for the take's own format, and the
// output formatted as the command writes it) to real takes: a small
// generated marker take, a small generated BVH skeleton, and every take in the folder
// $MOCAP_EDIT_FUZZ_TAKES (default edit_takes/ in the current folder; scripts/fuzz.sh puts the
// sample take and the first 2 s of a CMU BVH there). Each take's markers are fitted once, at
// start-up, as `mocap edit` fits them (FitTakeForEdits); every input then edits copies of
// them. A list refused with an error is fine; a crash, a sanitizer report or a hang is not.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "edit_job.h"
#include "edit_json.h"
#include "edit_list_job.h"
#include "mocap/io/bvh.h"
#include "mocap/io/csv.h"
#include "mocap/io/take_file.h"

namespace {

using mocap::Edit;
using mocap::MarkerMotions;
using mocap::Result;
using mocap::Status;
using mocap::Take;

struct FittedTake {
  std::string name;  // its file name; the output's format follows it (a BVH is written as BVH)
  Take take;
  std::vector<MarkerMotions> markers;  // fitted as mocap edit fits them
};

std::vector<FittedTake>& Takes() {
  static std::vector<FittedTake> takes;
  return takes;
}

// Two markers over 0.6 s at 100 Hz, one with a gap: a circle and a line.
std::string GeneratedCsv() {
  std::string text = "# frame_rate_hz: 100\nframe,time_s,A_x,A_y,A_z,B_x,B_y,B_z\n";
  for (int i = 0; i < 60; ++i) {
    const double t = i / 100.0;
    char row[256];
    std::snprintf(row, sizeof row, "%d,%g,%.4f,%.4f,%.4f,", i, t, 100 * std::cos(6 * t),
                  100 * std::sin(6 * t), 900.0 + 20 * t);
    text += row;
    if (i >= 20 && i < 26) {
      text += ",,\n";
    } else {
      std::snprintf(row, sizeof row, "%.4f,%.4f,%.4f\n", 300 * t, -50.0, 1000 - 80 * t * t);
      text += row;
    }
  }
  return text;
}

// A hip with two three-bone legs over 0.5 s at 100 Hz: the root walks along x, the knees bend.
std::string GeneratedBvh() {
  std::string text = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n";
  text += " CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
  for (const char* side : {"Left", "Right"}) {
    const double x = side[0] == 'L' ? 10 : -10;
    text += std::string(" JOINT ") + side + "UpLeg\n {\n  OFFSET " + std::to_string(x) +
            " -5 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n";
    text += std::string("  JOINT ") + side + "Leg\n  {\n   OFFSET 0 -40 0\n";
    text += "   CHANNELS 3 Zrotation Xrotation Yrotation\n";
    text += std::string("   JOINT ") + side + "Foot\n   {\n    OFFSET 0 -40 0\n";
    text += "    CHANNELS 3 Zrotation Xrotation Yrotation\n";
    text += "    End Site\n    {\n     OFFSET 0 -5 10\n    }\n   }\n  }\n }\n";
  }
  text += "}\nMOTION\nFrames: 50\nFrame Time: 0.01\n";
  for (int i = 0; i < 50; ++i) {
    const double t = i / 100.0;
    char row[512];
    std::snprintf(row, sizeof row,
                  "%.4f 90 0 0 0 0 %.3f 0 0 %.3f 0 0 0 0 0 %.3f 0 0 %.3f 0 0 0 0 0\n", 50 * t,
                  30 * std::sin(8 * t), 20 + 20 * std::sin(8 * t), -30 * std::sin(8 * t),
                  20 - 20 * std::sin(8 * t));
    text += row;
  }
  return text;
}

void AddTake(const std::string& name, Result<mocap::TakeRead> read) {
  if (!read.ok()) {
    std::fprintf(stderr, "edit_apply_fuzz: %s\n", read.status().ToString().c_str());
    std::abort();  // a take this target needs could not be read: no fuzzing without it
  }
  FittedTake t{name, std::move(read->take), {}};
  std::vector<std::string> warnings;
  Result<std::vector<MarkerMotions>> fitted =
      mocap::tool::FitTakeForEdits(t.take, mocap::FitOptions{}, name, &warnings);
  if (!fitted.ok()) {
    std::fprintf(stderr, "edit_apply_fuzz: %s\n", fitted.status().ToString().c_str());
    std::abort();
  }
  t.markers = std::move(fitted).value();
  std::fprintf(stderr, "edit_apply_fuzz: %s: %zu markers, %lld frames\n", name.c_str(),
               t.markers.size(), static_cast<long long>(t.take.FrameCount()));
  Takes().push_back(std::move(t));
}

// The edit list applied to one take by the function mocap edit runs (ApplyEditListToFit,
// from the take's fit), for the take's own format; the output formatted.
void ApplyToTake(const std::vector<Edit>& edits, const FittedTake& t) {
  if (!mocap::tool::CheckEditsNameMarkers(edits, t.take, "fuzz.json").ok()) return;
  const mocap::TakeFormat format = t.take.bvh ? mocap::TakeFormat::kBvh : mocap::TakeFormat::kCsv;
  Result<mocap::tool::EditListOutcome> out = mocap::tool::ApplyEditListToFit(
      t.take, edits, t.markers, format, {t.name, "fuzz.json", "out"});
  if (!out.ok()) return;
  std::vector<std::string> warnings;
  (void)mocap::FormatTake(out->take, t.name, &warnings);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  AddTake("generated.csv", mocap::ParseCsv(GeneratedCsv(), "generated.csv"));
  AddTake("generated.bvh", mocap::ParseBvh(GeneratedBvh(), "generated.bvh"));
  const char* env = std::getenv("MOCAP_EDIT_FUZZ_TAKES");
  const std::filesystem::path dir = env != nullptr ? env : "edit_takes";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    std::fprintf(stderr, "edit_apply_fuzz: no folder %s: the generated takes only\n",
                 dir.string().c_str());
    return 0;
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) files.push_back(entry);
  std::sort(files.begin(), files.end());
  for (const std::filesystem::path& p : files) {
    AddTake(p.filename().string(), mocap::ReadTake(p.string()));
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Result<std::vector<Edit>> edits = mocap::tool::ParseEditList(text, "fuzz.json");
  if (!edits.ok()) return 0;
  for (const FittedTake& t : Takes()) ApplyToTake(*edits, t);
  return 0;
}
