#include "mocap/io/take_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "internal/number_text.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/output_files.h"
#include "mocap/io/take_bounds.h"
#include "mocap/io/vicon_csv.h"
#include "mocap/take/labels.h"
#include "mocap/take/limits.h"

namespace mocap {
namespace {

constexpr char kSupported[] = "supported: .bvh, .c3d, .csv, .trc";

Status Unsupported(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return {ErrorCode::kInvalidArgument,
          path + ": cannot tell the format from the extension '" + ext + "' (" + kSupported + ")"};
}

// Points that share a label get unique names (take/labels.h), each repeated label a warning.
// A BVH's joints are not renamed: the skeleton addresses them, and its reader warns of a
// repeated joint name itself.
void WarnOfRepeatedLabels(TakeFormat format, const std::string& path, TakeRead* read) {
  if (format == TakeFormat::kBvh) return;
  for (const RepeatedLabel& r : MakeNamesUnique(&read->take))
    read->warnings.push_back(RepeatedLabelWarning(r, path));
}

}  // namespace

// The bound of take/limits.h (CheckCoordinates), named for where the take came from.
Status CheckTakeCoordinates(const Take& take, const std::string& source) {
  Status s = CheckCoordinates(take);
  if (s.ok()) return s;
  return Status(ErrorCode::kParseError, source + ": " + s.message());
}

TakeFormat FormatForPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".csv") return TakeFormat::kCsv;
  if (ext == ".c3d") return TakeFormat::kC3d;
  if (ext == ".trc") return TakeFormat::kTrc;
  if (ext == ".bvh") return TakeFormat::kBvh;
  return TakeFormat::kUnknown;
}

const char* TakeFormatName(TakeFormat format) {
  switch (format) {
    case TakeFormat::kCsv:
      return "CSV";
    case TakeFormat::kC3d:
      return "C3D";
    case TakeFormat::kTrc:
      return "TRC";
    case TakeFormat::kBvh:
      return "BVH";
    case TakeFormat::kUnknown:
      break;
  }
  return "unknown";
}

Status ReadTakeOptions::Validate() const {
  if (csv_units && *csv_units != CsvUnits::kMillimetres && *csv_units != CsvUnits::kCentimetres &&
      *csv_units != CsvUnits::kMetres) {
    return {ErrorCode::kInvalidArgument, "ReadTakeOptions::csv_units is " +
                                             std::to_string(static_cast<int>(*csv_units)) +
                                             "; expected one of CsvUnits: mm, cm or m"};
  }
  if (bvh_unit_mm) {
    BvhReadOptions bvh;
    bvh.unit_mm = *bvh_unit_mm;
    if (Status s = bvh.Validate(); !s.ok())
      return {ErrorCode::kInvalidArgument, "ReadTakeOptions::bvh_unit_mm: " + s.message()};
  }
  return Status::Ok();
}

Result<TakeRead> ReadTake(const std::string& path, const ReadTakeOptions& options) {
  if (Status valid = options.Validate(); !valid.ok()) return valid;
  const TakeFormat format = FormatForPath(path);
  if (Result<FileIdentity> id = CheckInputFile(path); !id.ok()) return id.status();
  Result<TakeRead> read = Unsupported(path);
  switch (format) {
    case TakeFormat::kCsv: {
      // mocap's layout or a Vicon Nexus export, told apart by the first line.
      Result<std::string> text = ReadFileToString(path);
      if (!text.ok()) return text.status();
      CsvReadOptions csv;
      csv.units = options.csv_units;
      read = ParseCsv(*text, path, csv);  // a Vicon Nexus export is told apart by its first line
      break;
    }
    case TakeFormat::kC3d: {
      C3dReadOptions c3d;
      c3d.ignore_residuals = options.ignore_residuals;
      read = ReadC3d(path, c3d);
      break;
    }
    case TakeFormat::kTrc:
      read = ReadTrc(path);
      break;
    case TakeFormat::kBvh: {
      BvhReadOptions bvh;
      if (options.bvh_unit_mm) bvh.unit_mm = *options.bvh_unit_mm;
      read = ReadBvh(path, bvh);
      break;
    }
    case TakeFormat::kUnknown:
      break;
  }
  if (!read.ok()) return read;
  if (options.csv_units && format != TakeFormat::kCsv) {
    read->warnings.push_back(std::string("the units option is for CSV files; this ") +
                             TakeFormatName(format) + " file states its own units, which are used");
  }
  if (options.ignore_residuals && format != TakeFormat::kC3d) {
    read->warnings.push_back(std::string("the ignore-residuals option is for C3D files; this ") +
                             TakeFormatName(format) + " file has no residual flags");
  }
  if (options.bvh_unit_mm && format != TakeFormat::kBvh) {
    read->warnings.push_back(std::string("the BVH unit option is for BVH files; this ") +
                             TakeFormatName(format) + " file states its own units, which are used");
  }
  if (read->take.source_format.empty()) read->take.source_format = TakeFormatName(format);
  WarnOfRepeatedLabels(format, path, &*read);
  // What the reader gave is a take every writer can hold: the rate, first frame and every
  // coordinate within take/limits.h's bounds (Take::Validate).
  if (Status s = read->take.Validate(); !s.ok())
    return Status(ErrorCode::kParseError, path + ": " + s.message());
  return read;
}

Result<std::string> FormatTake(const Take& take, const std::string& path,
                               std::vector<std::string>* warnings) {
  const TakeFormat format = FormatForPath(path);
  if (format == TakeFormat::kUnknown) return Unsupported(path);
  Result<std::string> bytes = std::string();
  if (format == TakeFormat::kCsv || format == TakeFormat::kTrc) {
    if (Status valid = take.Validate(); !valid.ok())
      bytes = valid;
    else if (format == TakeFormat::kCsv)
      bytes = FormatCsv(take);
    else
      bytes = FormatTrc(take, std::filesystem::path(path).filename().string());
  } else if (format == TakeFormat::kC3d) {
    bytes = FormatC3d(take, {}, warnings);
  } else {
    bytes = FormatBvh(take);
  }
  if (!bytes.ok())
    return Status(bytes.status().code(), path + ": cannot write: " + bytes.status().message());
  if (format == TakeFormat::kTrc && warnings != nullptr) {
    // TRC holds markers only: the other points go in as marker columns, values as read.
    std::string names;
    size_t count = 0;
    for (const Track& t : take.tracks) {
      if (t.IsMarker()) continue;
      if (count++ < 4)
        names += std::string(names.empty() ? "" : ", ") + "'" + t.name + "' (" +
                 PointKindName(t.kind) + ")";
    }
    if (count > 0) {
      warnings->push_back(
          std::to_string(count) + " points that are not markers (" + names +
          (count > 4 ? ", ..." : "") +
          ") are written as marker columns with their values as read; TRC has no place for a "
          "point's kind, so they read back as markers");
    }
  }
  return bytes;
}

Status WriteTake(const Take& take, const std::string& path, std::vector<std::string>* warnings) {
  Result<std::string> bytes = FormatTake(take, path, warnings);
  if (!bytes.ok()) return bytes.status();
  return WriteFileAtomically(path, *bytes);
}

}  // namespace mocap
