#include "mocap/io/take_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace mocap {
namespace {

constexpr char kSupported[] = "supported: .csv";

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
  return TakeFormat::kUnknown;
}

const char* TakeFormatName(TakeFormat format) {
  switch (format) {
    case TakeFormat::kCsv: return "CSV";
    case TakeFormat::kUnknown: break;
  }
  return "unknown";
}

Result<TakeRead> ReadTake(const std::string& path) {
  switch (FormatForPath(path)) {
    case TakeFormat::kCsv: return ReadCsv(path);
    case TakeFormat::kUnknown: break;
  }
  return Unsupported(path);
}

Status WriteTake(const Take& take, const std::string& path) {
  switch (FormatForPath(path)) {
    case TakeFormat::kCsv: return WriteCsv(take, path);
    case TakeFormat::kUnknown: break;
  }
  return Unsupported(path);
}

}  // namespace mocap
