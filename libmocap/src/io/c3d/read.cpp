// Reading C3D files: header, parameter section, then the point and analog frames.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>

#include "byte_order.h"
#include "internal/number_text.h"
#include "internal/read_limits.h"
#include "internal/units.h"
#include "mocap/io/c3d.h"
#include "parameters.h"
#include "point_kinds.h"

namespace mocap {
namespace {

using internal::LoadF32;
using internal::LoadI16;
using internal::LoadU16;
using internal::Readable;

constexpr size_t kBlock = internal::kC3dBlockBytes;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The header's point count is a 16-bit word, and POINT:USED an int16 read as unsigned.
constexpr size_t kMaxPoints = 65535;

// Whether `frames` frames of `frame_bytes` each fill a data section of `data_bytes`: they
// fit, and what remains is less than one more frame and one block (writers pad the last
// block, and some leave a spare frame).
bool FillsData(uint64_t data_bytes, int64_t frames, uint64_t frame_bytes) {
  if (frame_bytes == 0) return data_bytes < kBlock;
  const uint64_t need = static_cast<uint64_t>(frames) * frame_bytes;
  return need <= data_bytes && data_bytes - need < frame_bytes + kBlock;
}

// Where the bytes come from: a whole buffer in memory, or a file read piece by piece so that
// a large file never sits in memory twice.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual uint64_t Size() const = 0;
  // Copies [offset, offset + n) into dst; false on a read error.
  virtual bool Read(uint64_t offset, size_t n, uint8_t* dst) const = 0;
};

class MemorySource : public ByteSource {
 public:
  explicit MemorySource(std::string_view bytes) : bytes_(bytes) {}
  uint64_t Size() const override { return bytes_.size(); }
  bool Read(uint64_t offset, size_t n, uint8_t* dst) const override {
    if (offset + n > bytes_.size()) return false;
    if (n > 0) std::memcpy(dst, bytes_.data() + offset, n);
    return true;
  }

 private:
  std::string_view bytes_;
};

class FileSource : public ByteSource {
 public:
  FileSource(int fd, uint64_t size) : fd_(fd), size_(size) {}
  uint64_t Size() const override { return size_; }
  bool Read(uint64_t offset, size_t n, uint8_t* dst) const override {
    while (n > 0) {
      const ssize_t got = ::pread(fd_, dst, n, static_cast<off_t>(offset));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return false;
      dst += got;
      offset += static_cast<uint64_t>(got);
      n -= static_cast<size_t>(got);
    }
    return true;
  }

 private:
  int fd_;
  uint64_t size_;
};

std::string At(uint64_t offset) { return "byte " + std::to_string(offset); }

// The first value of a numeric parameter as a count, if present, numeric and a whole number
// from 0 to 2^31 - 1; int16 counts are read as unsigned (POINT:USED and POINT:FRAMES go up
// to 65535). Anything else is treated as absent, so the header is followed.
std::optional<int64_t> Count(const C3dRecord& r, const char* group, const char* name) {
  const C3dParameter* p = r.Find(group, name);
  if (p == nullptr) return std::nullopt;
  const std::vector<double> v = p->Numbers();
  if (v.empty()) return std::nullopt;
  double x = v[0];
  if (p->type == C3dParameter::kInt16 && x < 0) x += 65536.0;
  if (!(x >= 0.0 && x <= 2147483647.0) || x != std::floor(x)) return std::nullopt;
  return static_cast<int64_t>(x);
}

std::optional<double> Real(const C3dRecord& r, const char* group, const char* name) {
  const C3dParameter* p = r.Find(group, name);
  if (p == nullptr) return std::nullopt;
  const std::vector<double> v = p->Numbers();
  if (v.empty()) return std::nullopt;
  return v[0];
}

struct DecodeLayout {
  int points, channels, samples_per_frame;
  size_t frame_bytes;
  // Per point: a stored coordinate (a float, or an int16 step) to the track's value. For
  // markers the length unit goes to mm; the other kinds keep the file's numbers (degrees,
  // N, Nmm, W: there is no length to convert).
  const double* coordinate_factor;
  double residual_step;  // one residual step in mm
  bool unsigned_analog;
  bool ignore_residuals;       // C3dReadOptions::ignore_residuals
  int64_t* flagged_with_data;  // per point: samples flagged invalid with coordinates != 0
};

// Point i of frames [f, f + n) into its track, residuals and camera masks; `p` points at
// its four words in frame f.
template <C3dProcessor kProc, bool kFloat>
void DecodePointRun(const DecodeLayout& L, const uint8_t* p, int i, int64_t f, int64_t n,
                    Take* take, C3dRecord* record) {
  Track& t = take->tracks[static_cast<size_t>(i)];
  double* x = t.positions_mm.col(0).data() + f;
  double* y = t.positions_mm.col(1).data() + f;
  double* z = t.positions_mm.col(2).data() + f;
  double* res = t.residuals.data() + f;
  uint8_t* mask = record->camera_masks.col(i).data() + f;
  const double factor = L.coordinate_factor[i];
  for (int64_t k = 0; k < n; ++k, p += L.frame_bytes) {
    double vx, vy, vz;
    int word4;
    if constexpr (kFloat) {
      vx = LoadF32(p, kProc) * factor;
      vy = LoadF32(p + 4, kProc) * factor;
      vz = LoadF32(p + 8, kProc) * factor;
      // The word as a float: its low 16 bits as a signed integer (65535.0 is -1).
      const float w = LoadF32(p + 12, kProc);
      word4 = std::abs(w) <= 2147483647.0f ? static_cast<int16_t>(static_cast<uint16_t>(
                                                 static_cast<int64_t>(std::lround(w)) & 0xFFFF))
                                           : -1;
    } else {
      vx = LoadI16(p, kProc) * factor;
      vy = LoadI16(p + 2, kProc) * factor;
      vz = LoadI16(p + 4, kProc) * factor;
      word4 = LoadI16(p + 6, kProc);
    }
    if (word4 >= 0) {
      // A NaN coordinate makes a gap too (Track::IsValid); its residual word is kept.
      const bool finite = std::isfinite(vx) && std::isfinite(vy) && std::isfinite(vz);
      x[k] = finite ? vx : kNaN;
      y[k] = finite ? vy : kNaN;
      z[k] = finite ? vz : kNaN;
      res[k] = (word4 & 0xFF) * L.residual_step;
      mask[k] = static_cast<uint8_t>((word4 >> 8) & 0x7F);
    } else {
      // Flagged invalid; coordinates other than (0, 0, 0) are counted (and kept when asked).
      const bool data = std::isfinite(vx) && std::isfinite(vy) && std::isfinite(vz) &&
                        (vx != 0.0 || vy != 0.0 || vz != 0.0);
      L.flagged_with_data[i] += data ? 1 : 0;
      const bool keep = data && L.ignore_residuals;
      x[k] = keep ? vx : kNaN;
      y[k] = keep ? vy : kNaN;
      z[k] = keep ? vz : kNaN;
      res[k] = keep ? 0.0 : -1.0;
      mask[k] = 0;
    }
  }
}

// The analog samples of frames [f, f + n) held from `frames` on. They follow the points in
// each frame: channel c of sample s.
template <C3dProcessor kProc, bool kFloat>
void DecodeAnalogRun(const DecodeLayout& L, const uint8_t* frames, int64_t f, int64_t n,
                     C3dRecord* record) {
  constexpr size_t kWord = kFloat ? 4 : 2;
  const size_t analog_at = static_cast<size_t>(L.points) * 4 * kWord;
  for (int c = 0; c < L.channels; ++c) {
    double* out = record->analog.col(c).data() + f * L.samples_per_frame;
    for (int64_t k = 0; k < n; ++k) {
      const uint8_t* p = frames + static_cast<size_t>(k) * L.frame_bytes + analog_at +
                         static_cast<size_t>(c) * kWord;
      for (int s = 0; s < L.samples_per_frame; ++s, p += static_cast<size_t>(L.channels) * kWord) {
        if constexpr (kFloat) {
          *out++ = LoadF32(p, kProc);
        } else {
          *out++ = L.unsigned_analog ? static_cast<double>(LoadU16(p, kProc))
                                     : static_cast<double>(LoadI16(p, kProc));
        }
      }
    }
  }
}

// Decodes frames [f0, f0 + n) held in `bytes` into the tracks, camera masks and analog
// matrix. Specialised per processor and storage; it walks blocks of frames that stay in
// cache point by point, so that every column of the (column-major) outputs fills
// sequentially instead of being written one sample per cache line.
template <C3dProcessor kProc, bool kFloat>
void DecodeBlock(const DecodeLayout& L, const uint8_t* bytes, int64_t f0, int64_t n, Take* take,
                 C3dRecord* record) {
  constexpr size_t kWord = kFloat ? 4 : 2;
  const int64_t block =
      std::max<int64_t>(1, static_cast<int64_t>((256u << 10) / std::max<size_t>(L.frame_bytes, 1)));
  for (int64_t b0 = 0; b0 < n; b0 += block) {
    const int64_t bn = std::min(block, n - b0);
    const uint8_t* frames = bytes + static_cast<size_t>(b0) * L.frame_bytes;
    for (int i = 0; i < L.points; ++i) {
      DecodePointRun<kProc, kFloat>(L, frames + static_cast<size_t>(i) * 4 * kWord, i, f0 + b0, bn,
                                    take, record);
    }
    DecodeAnalogRun<kProc, kFloat>(L, frames, f0 + b0, bn, record);
  }
}

void DecodeFrames(C3dProcessor proc, bool float_storage, const DecodeLayout& L,
                  const uint8_t* bytes, int64_t f0, int64_t n, Take* take, C3dRecord* record) {
  switch (proc) {
    case C3dProcessor::kIntel:
      return float_storage
                 ? DecodeBlock<C3dProcessor::kIntel, true>(L, bytes, f0, n, take, record)
                 : DecodeBlock<C3dProcessor::kIntel, false>(L, bytes, f0, n, take, record);
    case C3dProcessor::kDec:
      return float_storage ? DecodeBlock<C3dProcessor::kDec, true>(L, bytes, f0, n, take, record)
                           : DecodeBlock<C3dProcessor::kDec, false>(L, bytes, f0, n, take, record);
    case C3dProcessor::kMips:
      return float_storage ? DecodeBlock<C3dProcessor::kMips, true>(L, bytes, f0, n, take, record)
                           : DecodeBlock<C3dProcessor::kMips, false>(L, bytes, f0, n, take, record);
  }
}

// What the steps of ParseFrom share: the bytes, where messages point, and the take and
// record read so far.
struct C3dReader {
  const ByteSource& src;
  const std::string& source;
  uint64_t size;
  TakeRead out;
  C3dRecord record;

  Status Error(uint64_t offset, const std::string& what) const {
    return Status(ErrorCode::kParseError, source + ": " + At(offset) + ": " + what);
  }
  void Warn(const std::string& w) { out.warnings.push_back(source + ": " + w); }
};

// The header block and what ParseFrom takes from it (word numbers as in the specification).
struct C3dHeader {
  uint8_t bytes[kBlock];
  size_t parameter_block = 0;  // word 1's first byte
  uint64_t parameter_start = 0;
  size_t parameter_blocks = 0;  // from the parameter section's own 4-byte header
  int points = 0;               // word 2
  int analog_per_frame = 0;     // word 3
  int first = 0, last = 0;      // words 4 and 5
  float scale = 0.0f;           // word 7
  int data_start = 0;           // word 9
  int analog_samples = 0;       // word 10
  float rate = 0.0f;            // word 11
};

// The layout of the data section, as the parameters and the header decide it.
struct C3dLayout {
  double scale = 0.0;  // POINT:SCALE: negative for float storage
  double rate = 0.0;
  int data_start = 0;  // block
  int64_t declared_frames = 0;
  int64_t first_frame_number = 0;
  int analog_per_frame = 0;
  int channels = 0;
  int samples_per_frame = 0;
  bool unsigned_analog = false;
  std::vector<std::string> labels;
  size_t word_size = 0;
  uint64_t data_offset = 0;
  uint64_t data_bytes = 0;
  int64_t points = 0;
  size_t frame_bytes = 0;
  int64_t frames = 0;

  size_t FrameBytesFor(int64_t n) const {
    return word_size * (4 * static_cast<size_t>(n) + static_cast<size_t>(analog_per_frame));
  }
};

std::string HexByte(uint8_t b) {
  char text[8];
  std::snprintf(text, sizeof text, "%02x", b);
  return std::string(text);
}

// The header block, the C3D key and the parameter section's 4-byte header (its processor).
Status ReadC3dHeader(C3dReader& r, C3dHeader* h) {
  if (r.size < kBlock) {
    return r.Error(r.size, "the file ends after " + std::to_string(r.size) +
                               " bytes; a C3D file holds at least its 512-byte header");
  }
  if (!r.src.Read(0, kBlock, h->bytes))
    return Status(ErrorCode::kIoError, r.source + ": cannot read the header");
  if (h->bytes[1] != 0x50) {
    return r.Error(
        1, "found 0x" + HexByte(h->bytes[1]) + ", expected the C3D key 0x50 (is this a C3D file?)");
  }
  h->parameter_block = h->bytes[0];
  if (h->parameter_block < 1)
    return r.Error(0, "the parameter section pointer is 0; expected a block number from 1");
  h->parameter_start = (h->parameter_block - 1) * kBlock;
  uint8_t parameter_header[4];
  if (h->parameter_start + 4 > r.size || !r.src.Read(h->parameter_start, 4, parameter_header)) {
    return r.Error(0, "the header points to a parameter section at block " +
                          std::to_string(h->parameter_block) + " (" + At(h->parameter_start) +
                          "), past the end of the file (" + std::to_string(r.size) + " bytes)");
  }
  const int processor_byte = parameter_header[3];
  if (processor_byte != 84 && processor_byte != 85 && processor_byte != 86) {
    return r.Error(h->parameter_start + 3, "processor type " + std::to_string(processor_byte) +
                                               "; expected 84 (Intel), 85 (DEC) or 86 (MIPS/SGI)");
  }
  r.record.processor = static_cast<C3dProcessor>(processor_byte);
  h->parameter_blocks = parameter_header[2];
  return Status::Ok();
}

// Header words (1-based numbering as in the specification).
void ReadHeaderWords(C3dReader& r, C3dHeader* h) {
  const C3dProcessor proc = r.record.processor;
  const uint8_t* header = h->bytes;
  auto word = [&](int w) { return LoadU16(header + 2 * (w - 1), proc); };
  auto real = [&](int w) { return LoadF32(header + 2 * (w - 1), proc); };
  h->points = word(2);
  h->analog_per_frame = word(3);
  h->first = word(4);
  h->last = word(5);
  r.record.max_interpolation_gap = word(6);
  h->scale = real(7);
  h->data_start = word(9);
  h->analog_samples = word(10);
  h->rate = real(11);
  C3dRecord::HeaderEvents& events = r.record.header_events;
  events.label_range_key = word(148);
  events.label_range_block = word(149);
  events.four_char_key = word(150);
  events.count = std::min<uint16_t>(word(151), 18);
  for (int i = 0; i < 18; ++i) {
    events.times[static_cast<size_t>(i)] = real(153 + 2 * i);
    events.display[static_cast<size_t>(i)] = header[2 * (189 - 1) + i];
    std::memcpy(events.labels[static_cast<size_t>(i)].data(), header + 2 * (199 - 1) + 4 * i, 4);
  }
}

// Parameter section.
Status ReadParameterSection(C3dReader& r, const C3dHeader& h) {
  const uint64_t parameter_start = h.parameter_start;
  const size_t parameter_blocks = h.parameter_blocks;
  if (parameter_blocks == 0) {
    r.Warn("the parameter section is empty; the header alone describes the data");
    return Status::Ok();
  }
  const uint64_t declared_end = parameter_start + parameter_blocks * kBlock;
  if (declared_end > r.size) {
    return r.Error(parameter_start + 2,
                   "the parameter section declares " + std::to_string(parameter_blocks) +
                       " blocks, which would end at " + At(declared_end) +
                       ", past the end of the file (" + std::to_string(r.size) + " bytes)");
  }
  // Some writers undercount the blocks: records may run on up to the data section.
  const uint64_t data_at =
      h.data_start > 1 ? (static_cast<uint64_t>(h.data_start) - 1) * kBlock : 0;
  const uint64_t end = std::max(declared_end, std::min(r.size, data_at));
  std::vector<uint8_t> section(static_cast<size_t>(end - parameter_start - 4));
  if (!r.src.Read(parameter_start + 4, section.size(), section.data()))
    return Status(ErrorCode::kIoError, r.source + ": cannot read the parameter section");
  size_t used = 0;
  const Status s =
      internal::ParseC3dParameters(section.data(), section.size(), parameter_start + 4,
                                   r.record.processor, r.source, &r.record, &r.out.warnings, &used);
  if (!s.ok()) return s;
  if (parameter_start + 4 + used > declared_end) {
    r.Warn("the parameter section declares " + std::to_string(parameter_blocks) +
           " blocks but its records run to " + At(parameter_start + 4 + used) +
           "; read up to the data section");
  }
  return Status::Ok();
}

// Layout: parameters first, the header where a parameter is absent or zero.
Status ReadScaleAndRate(C3dReader& r, const C3dHeader& h, C3dLayout* L) {
  double scale = h.scale;
  if (const std::optional<double> s = Real(r.record, "POINT", "SCALE")) scale = *s;
  if (!std::isfinite(scale) || scale == 0.0) {
    return r.Error(12,
                   "the point scale factor is " + Readable(scale) + "; expected a non-zero number");
  }
  r.record.point_scale = scale;
  L->scale = scale;
  r.record.float_storage = scale < 0.0;
  const float header_rate = h.rate;
  double rate = header_rate;
  if (const std::optional<double> p = Real(r.record, "POINT", "RATE"); p && *p != 0.0) {
    if (internal::IsSaneFrameRate(*p)) {
      rate = *p;
    } else if (internal::IsSaneFrameRate(header_rate)) {
      r.Warn("POINT:RATE is " + Readable(*p) + " Hz, not a frame rate of " +
             internal::SaneFrameRateRange() + "; following the header's " + Readable(header_rate) +
             " Hz");
    } else {
      return r.Error(20, "POINT:RATE is " + Readable(*p) +
                             " Hz and the header's frame rate (word 11) is " +
                             Readable(header_rate) + " Hz; expected a frame rate of " +
                             internal::SaneFrameRateRange());
    }
  }
  if (!internal::IsSaneFrameRate(rate)) {
    return r.Error(20, "the header's frame rate (word 11) is " + Readable(rate) +
                           " Hz; expected a frame rate of " + internal::SaneFrameRateRange());
  }
  L->rate = rate;
  return Status::Ok();
}

Status ReadDataStart(C3dReader& r, const C3dHeader& h, C3dLayout* L) {
  const int header_data_start = h.data_start;
  int data_start = header_data_start;
  if (const std::optional<int64_t> d = Count(r.record, "POINT", "DATA_START");
      d && *d > 0 && *d <= 65535) {
    if (static_cast<int>(*d) != header_data_start) {
      r.Warn("POINT:DATA_START is block " + std::to_string(static_cast<int>(*d)) +
             " but the header says block " + std::to_string(header_data_start) +
             "; following POINT:DATA_START");
    }
    data_start = static_cast<int>(*d);
  } else if (d) {
    r.Warn("POINT:DATA_START is 0; following the header's data start, block " +
           std::to_string(header_data_start));
  }
  if (data_start < 2)
    return r.Error(16, "the data section starts at block " + std::to_string(data_start) +
                           "; expected 2 or more");
  L->data_start = data_start;
  return Status::Ok();
}

// TRIAL:ACTUAL_START_FIELD or ACTUAL_END_FIELD: a frame number in two int16 words.
std::optional<int64_t> TrialFrameNumber(const C3dRecord& record, const char* name) {
  const C3dParameter* p = record.Find("TRIAL", name);
  if (p == nullptr || p->type != C3dParameter::kInt16) return std::nullopt;
  const std::vector<double> v = p->Numbers();
  if (v.size() < 2) return std::nullopt;
  auto word16 = [](double x) { return static_cast<int64_t>(x < 0 ? x + 65536.0 : x); };
  return word16(v[0]) + 65536 * word16(v[1]);
}

void ReadFrameCount(C3dReader& r, const C3dHeader& h, C3dLayout* L) {
  const int header_first = h.first, header_last = h.last;
  const int header_frames = header_last >= header_first ? header_last - header_first + 1 : 0;
  int64_t declared_frames = header_frames;
  const std::optional<int64_t> frames_parameter = Count(r.record, "POINT", "FRAMES");
  const std::optional<int64_t> start = TrialFrameNumber(r.record, "ACTUAL_START_FIELD"),
                               end = TrialFrameNumber(r.record, "ACTUAL_END_FIELD");
  const bool trial_range = start && end && *start >= 1 && *end >= *start;
  if (const std::optional<int64_t> f = frames_parameter) {
    // A long file's header holds 1-65535 for compatibility: no warning for that (nor for
    // a few frames numbered past 16 bits, which the TRIAL fields number).
    const bool long_header =
        header_last == 65535 && (*f >= 65535 || (trial_range && *end - *start + 1 == *f));
    if (static_cast<int64_t>(*f) != header_frames && !long_header) {
      r.Warn("POINT:FRAMES is " + std::to_string(static_cast<int64_t>(*f)) +
             " but the header gives frames " + std::to_string(header_first) + "-" +
             std::to_string(header_last) + " (" + std::to_string(header_frames) +
             "); following POINT:FRAMES where the file holds them");
    }
    declared_frames = static_cast<int64_t>(*f);
  }
  // Beyond 16 bits (POINT:FRAMES absent or saturated at 65535): POINT:LONG_FRAMES, a float
  // (C-Motion), or TRIAL:ACTUAL_START_FIELD and ACTUAL_END_FIELD, the first and last frame
  // numbers as 32-bit values in two 16-bit words, low word first (Vicon).
  // A header range ending at 65535 may be a long file's placeholder for frames numbered
  // past 16 bits (mocap writes 1-65535 there for a take of few frames numbered up to 2^24):
  // then the TRIAL fields give the first frame when they span the declared frames.
  int64_t first_frame_number = header_first;
  const bool saturated = !frames_parameter || *frames_parameter == 65535;
  const bool placeholder = header_last == 65535;
  if (saturated || declared_frames > 65535 || placeholder) {
    const std::optional<int64_t> long_frames = Count(r.record, "POINT", "LONG_FRAMES");
    if (saturated && long_frames && *long_frames > 0) declared_frames = *long_frames;
    // The header cannot hold the range: the first frame comes from the TRIAL fields too.
    if (trial_range) {
      if (saturated && !long_frames) declared_frames = *end - *start + 1;
      if (saturated || declared_frames > 65535 || *end - *start + 1 == declared_frames)
        first_frame_number = *start;
    }
  }
  L->declared_frames = declared_frames;
  L->first_frame_number = first_frame_number;
}

// Analog: the header's count per frame fixes the layout; ANALOG:USED names the channels.
Status ReadAnalogLayout(C3dReader& r, const C3dHeader& h, C3dLayout* L) {
  const int analog_per_frame = h.analog_per_frame;
  L->analog_per_frame = analog_per_frame;
  int channels = 0, samples_per_frame = 0;
  if (analog_per_frame > 0) {
    samples_per_frame = h.analog_samples > 0 ? h.analog_samples : 1;
    if (const std::optional<int64_t> a = Count(r.record, "ANALOG", "USED");
        a && *a > 0 && *a <= analog_per_frame) {
      channels = static_cast<int>(*a);
      if (int64_t{channels} * samples_per_frame != analog_per_frame &&
          analog_per_frame % channels == 0) {
        samples_per_frame = analog_per_frame / channels;
      }
    } else {
      channels = analog_per_frame / samples_per_frame;
    }
    if (int64_t{channels} * samples_per_frame != analog_per_frame) {
      return r.Error(4, "the header's " + std::to_string(analog_per_frame) +
                            " analog values per frame are not " + std::to_string(channels) +
                            " channels x " + std::to_string(samples_per_frame) + " samples");
    }
  }
  L->channels = channels;
  L->samples_per_frame = samples_per_frame;
  r.record.analog_samples_per_frame = samples_per_frame;
  if (const C3dParameter* f = r.record.Find("ANALOG", "FORMAT")) {
    const std::vector<std::string> v = f->Strings();
    L->unsigned_analog = !v.empty() && v[0] == "UNSIGNED";
  }
  return Status::Ok();
}

// Labels: POINT:LABELS, LABELS2, ... in order (files may carry spare ones).
std::vector<std::string> PointLabels(const C3dRecord& record) {
  std::vector<std::string> labels;
  for (int k = 1; labels.size() <= kMaxPoints; ++k) {
    const std::string name = k == 1 ? "LABELS" : "LABELS" + std::to_string(k);
    const C3dParameter* p = record.Find("POINT", name);
    if (p == nullptr) break;
    for (std::string& s : p->Strings()) labels.push_back(std::move(s));
  }
  return labels;
}

// Data section.
Status LocateDataSection(const C3dReader& r, C3dLayout* L) {
  L->word_size = r.record.float_storage ? 4 : 2;
  L->data_offset = static_cast<uint64_t>(L->data_start - 1) * kBlock;
  if (L->data_offset > r.size) {
    return r.Error(16, "the data section starts at block " + std::to_string(L->data_start) + " (" +
                           At(L->data_offset) + "), past the end of the file (" +
                           std::to_string(r.size) + " bytes)");
  }
  L->data_bytes = r.size - L->data_offset;
  return Status::Ok();
}

// Points: POINT:USED, or the header's count (word 2) where it is absent. When the two
// disagree, the one whose frames fill the data section is read (FillsData), the labels
// deciding when both do (a short take) and POINT:USED when they do not either.
Status ChoosePointCount(C3dReader& r, const C3dHeader& h, C3dLayout* L) {
  const std::optional<int64_t> used = Count(r.record, "POINT", "USED");
  const int64_t declared_frames = L->declared_frames;
  int64_t points = used ? *used : h.points;
  if (used && *used != h.points) {
    const int64_t u = *used, n = h.points;
    const bool u_fits = u <= static_cast<int64_t>(kMaxPoints) &&
                        FillsData(L->data_bytes, declared_frames, L->FrameBytesFor(u));
    const bool h_fits = FillsData(L->data_bytes, declared_frames, L->FrameBytesFor(n));
    const int64_t labelled = static_cast<int64_t>(L->labels.size());
    const std::string both = "POINT:USED is " + std::to_string(u) + " but the header says " +
                             std::to_string(n) + " points";
    auto need = [&](int64_t k) {
      return std::to_string(declared_frames) + " frames of " + std::to_string(k) + " points need " +
             std::to_string(static_cast<uint64_t>(declared_frames) * L->FrameBytesFor(k)) +
             " bytes";
    };
    const std::string data = "the data section holds " + std::to_string(L->data_bytes) +
                             " bytes from " + At(L->data_offset) + " to the end of the file";
    if (!u_fits && !h_fits) {
      return r.Error(
          2, both + ", and neither fits the data: " + data + "; " + need(u) + ", " + need(n));
    }
    if (u_fits && h_fits) {
      points = labelled == n ? n : u;
      r.Warn(both + "; both fit the data section (" + data + "); reading " +
             std::to_string(points) +
             (labelled == n ? ", the number of labels" : ", following POINT:USED"));
    } else {
      points = u_fits ? u : n;
      r.Warn(both + "; reading " + std::to_string(points) +
             (u_fits ? " (POINT:USED)" : " (the header's count)") +
             ", the count the data supports: " + data + "; " + need(points) + ", " +
             need(u_fits ? n : u) + "; " + std::to_string(labelled) + " labels");
    }
  }
  L->points = points;
  return Status::Ok();
}

// The labels for the points read: spare ones dropped, missing ones made up.
Status FitLabelsToPoints(C3dReader& r, C3dLayout* L) {
  const int64_t points = L->points;
  std::vector<std::string>& labels = L->labels;
  if (points > static_cast<int64_t>(kMaxPoints)) {
    return r.Error(2, "POINT:USED is " + std::to_string(points) + "; a C3D file holds at most " +
                          std::to_string(kMaxPoints) + " points");
  }
  if (static_cast<int64_t>(labels.size()) < points) {
    r.Warn(std::to_string(points - static_cast<int64_t>(labels.size())) + " of " +
           std::to_string(points) + " points have no label; naming them POINTn");
    for (int64_t i = static_cast<int64_t>(labels.size()); i < points; ++i)
      labels.push_back("POINT" + std::to_string(i + 1));
  }
  labels.resize(static_cast<size_t>(points));
  return Status::Ok();
}

// Units.
void ReadPointUnits(C3dReader& r, int64_t points) {
  C3dRecord& record = r.record;
  record.units = "mm";
  if (const C3dParameter* u = record.Find("POINT", "UNITS")) {
    const std::vector<std::string> units = u->Strings();
    if (!units.empty()) record.units = units[0];
  } else if (points > 0) {
    r.Warn("no POINT:UNITS; taking the coordinates as mm");
  }
  bool known_unit = true;
  record.unit_to_mm = internal::LengthUnitToMm(record.units, &known_unit);
  if (!known_unit)
    r.Warn("unknown POINT:UNITS '" + record.units + "'; taking the coordinates as mm");
}

// Frames: as declared, or those the data section holds (never more).
Status CountFramesHeld(C3dReader& r, const C3dReadOptions& options, C3dLayout* L) {
  L->frame_bytes = L->FrameBytesFor(L->points);
  const int64_t declared_frames = L->declared_frames;
  L->frames = declared_frames;
  if (L->frame_bytes > 0) {
    const int64_t available = static_cast<int64_t>(L->data_bytes / L->frame_bytes);
    if (available < declared_frames) {
      const std::string what = "the file ends at " + At(r.size) + " after " +
                               std::to_string(available) + " complete frames of the " +
                               std::to_string(declared_frames) + " it declares";
      if (!options.allow_truncated) return r.Error(r.size, what);
      r.Warn(what + "; reading those " + std::to_string(available));
      L->frames = available;
    }
  } else {
    L->frames = 0;
  }
  return Status::Ok();
}

// The take's clock and one track per point, sized for the frames; `factors` receives each
// point's stored coordinate to the track's value.
void MakeTracks(C3dReader& r, const C3dLayout& L, std::vector<double>* factors) {
  const C3dRecord& record = r.record;
  Take& take = r.out.take;
  take.frame_rate_hz = L.rate;
  take.first_frame = L.first_frame_number > 0 ? L.first_frame_number - 1 : 0;
  take.frame_number_base = 1;
  take.source_format = "C3D";
  // Kinds: the labels that POINT:ANGLES, FORCES, ... list are not markers (point_kinds.h).
  const std::vector<PointKind> kinds = internal::C3dPointKinds(record, L.labels);
  // Integer files store multiples of |POINT:SCALE| (in POINT:UNITS for markers, in the
  // quantity's own units for the others); float files store practically continuous values.
  const double step = std::abs(L.scale);
  factors->resize(static_cast<size_t>(L.points));
  take.tracks.resize(static_cast<size_t>(L.points));
  for (int i = 0; i < L.points; ++i) {
    Track& t = take.tracks[static_cast<size_t>(i)];
    t.name = L.labels[static_cast<size_t>(i)];
    t.kind = kinds[static_cast<size_t>(i)];
    const double unit = t.IsMarker() ? record.unit_to_mm : 1.0;
    (*factors)[static_cast<size_t>(i)] = record.float_storage ? unit : step * unit;
    t.quantum_mm = record.float_storage ? 0.0 : step * unit;
    t.positions_mm.resize(L.frames, 3);
    t.residuals.resize(L.frames);
  }
}

// MOCAP:CAPTURE_SIGMA (written by a cleanup, see write.cpp): one sigma per point.
void ReadCaptureSigmas(C3dReader& r, int64_t points) {
  const C3dParameter* p = r.record.Find("MOCAP", "CAPTURE_SIGMA");
  if (p == nullptr) return;
  // More than 255 points: a 255 by n array, padded with zeros.
  const std::vector<double> sigmas = p->Numbers();
  const bool fits = sigmas.size() == static_cast<size_t>(points) ||
                    (points > 255 && p->dimensions.size() == 2 && p->dimensions[0] == 255 &&
                     sigmas.size() == 255 * ((static_cast<size_t>(points) + 254) / 255));
  if (!fits) {
    r.Warn("MOCAP:CAPTURE_SIGMA has " + std::to_string(sigmas.size()) + " values for " +
           std::to_string(points) + " points; ignored");
    return;
  }
  for (int i = 0; i < points; ++i) {
    Track& t = r.out.take.tracks[static_cast<size_t>(i)];
    const double s = sigmas[static_cast<size_t>(i)];
    if (!t.IsMarker()) continue;
    if (s >= 0.0 && s <= kMaxCaptureSigmaMm) {
      t.capture_sigma_mm = s;
    } else {
      r.Warn("MOCAP:CAPTURE_SIGMA gives '" + t.name + "' a sigma of " + internal::NumberText(s) +
             " mm (expected 0 to " + internal::NumberText(kMaxCaptureSigmaMm) + "); ignored");
    }
  }
}

// One warning for the samples flagged invalid that have coordinates: how many, on how many
// points, the worst point, and what was done with them.
void WarnOfFlaggedSamples(C3dReader& r, const std::vector<int64_t>& flagged, bool kept) {
  int64_t total = 0, points = 0;
  size_t worst = 0;
  for (size_t i = 0; i < flagged.size(); ++i) {
    total += flagged[i];
    points += flagged[i] > 0 ? 1 : 0;
    if (flagged[i] > flagged[worst]) worst = i;
  }
  if (total == 0) return;
  r.Warn(
      std::to_string(total) + " sample" + (total == 1 ? "" : "s") + " of " +
      std::to_string(points) + " point" + (points == 1 ? "" : "s") + " (most on '" +
      r.out.take.tracks[worst].name + "': " + std::to_string(flagged[worst]) +
      ") are flagged invalid by a negative residual but have coordinates other than (0, 0, 0): " +
      (kept ? "read as valid (--ignore-residuals)"
            : "read as gaps, as the C3D specification says; --ignore-residuals reads them"));
}

// The frames: point samples into the tracks, camera masks and analog into the record.
Status ReadFrameData(C3dReader& r, const C3dLayout& L, const std::vector<double>& factors,
                     const C3dReadOptions& options) {
  C3dRecord& record = r.record;
  const size_t frame_bytes = L.frame_bytes;
  record.camera_masks.resize(L.frames, L.points);
  record.analog.resize(L.frames * L.samples_per_frame, L.channels);
  std::vector<int64_t> flagged(static_cast<size_t>(std::max<int64_t>(L.points, 0)), 0);

  const DecodeLayout layout{static_cast<int>(L.points),
                            L.channels,
                            L.samples_per_frame,
                            frame_bytes,
                            factors.data(),
                            std::abs(L.scale) * record.unit_to_mm,
                            L.unsigned_analog,
                            options.ignore_residuals,
                            flagged.data()};
  // Read in chunks of about 4 MB, so memory stays near the size of the decoded data.
  const int64_t chunk_frames =
      std::max<int64_t>(1, static_cast<int64_t>((4u << 20) / std::max<size_t>(frame_bytes, 1)));
  std::vector<uint8_t> buffer;
  for (int64_t f0 = 0; f0 < L.frames; f0 += chunk_frames) {
    const int64_t n = std::min(chunk_frames, L.frames - f0);
    buffer.resize(static_cast<size_t>(n) * frame_bytes);
    if (!r.src.Read(L.data_offset + static_cast<uint64_t>(f0) * frame_bytes, buffer.size(),
                    buffer.data())) {
      return Status(ErrorCode::kIoError,
                    r.source + ": cannot read frames from " + std::to_string(f0));
    }
    DecodeFrames(record.processor, record.float_storage, layout, buffer.data(), f0, n, &r.out.take,
                 &record);
  }
  WarnOfFlaggedSamples(r, flagged, options.ignore_residuals);
  return Status::Ok();
}

Result<TakeRead> ParseFrom(const ByteSource& src, const std::string& source,
                           const C3dReadOptions& options) {
  if (Status valid = options.Validate(); !valid.ok()) return valid;
  C3dReader r{src, source, src.Size(), {}, {}};
  C3dHeader h;
  if (Status s = ReadC3dHeader(r, &h); !s.ok()) return s;
  ReadHeaderWords(r, &h);
  if (Status s = ReadParameterSection(r, h); !s.ok()) return s;
  C3dLayout L;
  if (Status s = ReadScaleAndRate(r, h, &L); !s.ok()) return s;
  if (Status s = ReadDataStart(r, h, &L); !s.ok()) return s;
  ReadFrameCount(r, h, &L);
  if (Status s = ReadAnalogLayout(r, h, &L); !s.ok()) return s;
  L.labels = PointLabels(r.record);
  if (Status s = LocateDataSection(r, &L); !s.ok()) return s;
  if (Status s = ChoosePointCount(r, h, &L); !s.ok()) return s;
  if (Status s = FitLabelsToPoints(r, &L); !s.ok()) return s;
  ReadPointUnits(r, L.points);
  if (Status s = CountFramesHeld(r, options, &L); !s.ok()) return s;
  std::vector<double> factors;
  MakeTracks(r, L, &factors);
  ReadCaptureSigmas(r, L.points);
  if (Status s = ReadFrameData(r, L, factors, options); !s.ok()) return s;
  r.out.take.c3d = std::move(r.record);
  return std::move(r.out);
}

}  // namespace

Status C3dReadOptions::Validate() const { return Status::Ok(); }

Result<TakeRead> ParseC3d(std::string_view bytes, const std::string& source,
                          const C3dReadOptions& options) {
  return ParseFrom(MemorySource(bytes), source, options);
}

Result<TakeRead> ReadC3d(const std::string& path, const C3dReadOptions& options) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    return Status(ErrorCode::kIoError, path + ": cannot open for reading: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    return Status(ErrorCode::kIoError, path + ": cannot stat: " + std::strerror(errno));
  }
  Result<TakeRead> r = ParseFrom(FileSource(fd, static_cast<uint64_t>(st.st_size)), path, options);
  ::close(fd);
  return r;
}

}  // namespace mocap
