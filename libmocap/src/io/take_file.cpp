#include "mocap/io/take_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "mocap/io/atomic_file.h"
#include "mocap/io/vicon_csv.h"

namespace mocap {
namespace {

constexpr char kSupported[] = "supported: .bvh, .c3d, .csv, .trc";

Status Unsupported(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return {ErrorCode::kInvalidArgument,
          path + ": cannot tell the format from the extension '" + ext + "' (" + kSupported + ")"};
}

}  // namespace

TakeFormat FormatForPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".csv") return TakeFormat::kCsv;
  if (ext == ".c3d") return TakeFormat::kC3d;
  if (ext == ".trc") return TakeFormat::kTrc;
  if (ext == ".bvh") return TakeFormat::kBvh;
  return TakeFormat::kUnknown;
}

const char* TakeFormatName(TakeFormat format) {
  switch (format) {
    case TakeFormat::kCsv: return "CSV";
    case TakeFormat::kC3d: return "C3D";
    case TakeFormat::kTrc: return "TRC";
    case TakeFormat::kBvh: return "BVH";
    case TakeFormat::kUnknown: break;
  }
  return "unknown";
}

Result<TakeRead> ReadTake(const std::string& path) {
  const TakeFormat format = FormatForPath(path);
  Result<TakeRead> read = Unsupported(path);
  switch (format) {
    case TakeFormat::kCsv: {
      // mocap's layout or a Vicon Nexus export, told apart by the first line.
      Result<std::string> text = ReadFileToString(path);
      if (!text.ok()) return text.status();
      read = LooksLikeViconCsv(*text) ? ParseViconCsv(*text, path) : ParseCsv(*text, path);
      break;
    }
    case TakeFormat::kC3d: read = ReadC3d(path); break;
    case TakeFormat::kTrc: read = ReadTrc(path); break;
    case TakeFormat::kBvh: read = ReadBvh(path); break;
    case TakeFormat::kUnknown: break;
  }
  if (read.ok() && read->take.source_format.empty()) read->take.source_format = TakeFormatName(format);
  return read;
}

Status WriteTake(const Take& take, const std::string& path, std::vector<std::string>* warnings) {
  switch (FormatForPath(path)) {
    case TakeFormat::kCsv: return WriteCsv(take, path);
    case TakeFormat::kC3d: return WriteC3d(take, path, {}, warnings);
    case TakeFormat::kTrc: return WriteTrc(take, path);
    case TakeFormat::kBvh: return WriteBvh(take, path);
    case TakeFormat::kUnknown: break;
  }
  return Unsupported(path);
}

}  // namespace mocap
