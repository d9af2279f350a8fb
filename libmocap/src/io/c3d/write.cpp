// Writing C3D files: the record's parameters, updated for the take, then the frames.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "byte_order.h"
#include "internal/read_limits.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/c3d.h"
#include "parameters.h"
#include "point_kinds.h"

namespace mocap {
namespace {

using internal::StoreF32;
using internal::StoreI16;
using internal::StoreU16;

constexpr size_t kBlock = internal::kC3dBlockBytes;
constexpr int kMaxLabelsPerParameter = 255;

bool SameNumbers(const C3dParameter* p, const std::vector<double>& v) {
  return p != nullptr && p->Numbers() == v;
}
bool SameStrings(const C3dParameter* p, const std::vector<std::string>& v) {
  return p != nullptr && p->Strings() == v;
}

// Sets GROUP:NAME to an int16 count unless it already holds that value.
void SetCount(C3dRecord* r, const char* group, const char* name, int value) {
  const C3dParameter* p = r->Find(group, name);
  if (p != nullptr && !p->Numbers().empty()) {
    double v = p->Numbers()[0];
    if (p->type == C3dParameter::kInt16 && v < 0) v += 65536.0;
    if (v == value) return;
  }
  r->Set(group, C3dParameter::Int16s(0, name, {value}));
}

void SetReal(C3dRecord* r, const char* group, const char* name, float value) {
  if (SameNumbers(r->Find(group, name), {static_cast<double>(value)})) return;
  r->Set(group, C3dParameter::Floats(0, name, {value}));
}

// Kept when its first string already is the value (POINT:UNITS may be one 'mm' per point).
void SetText(C3dRecord* r, const char* group, const char* name, const std::string& value) {
  const C3dParameter* p = r->Find(group, name);
  if (p != nullptr && !p->Strings().empty() && p->Strings()[0] == value) return;
  r->Set(group, C3dParameter::Text(0, name, {value}, true));
}

std::string LabelsName(size_t k) { return k == 0 ? "LABELS" : "LABELS" + std::to_string(k + 1); }

// POINT:LABELS, LABELS2, ... (at most 255 labels each). Kept as they are when they already
// begin with the take's labels (files may carry spare labels beyond POINT:USED).
void SetLabels(C3dRecord* r, const std::vector<std::string>& labels) {
  std::vector<std::string> existing;
  for (size_t k = 0; const C3dParameter* p = r->Find("POINT", LabelsName(k)); ++k) {
    for (std::string& l : p->Strings()) existing.push_back(std::move(l));
  }
  if (existing.size() >= labels.size() &&
      std::equal(labels.begin(), labels.end(), existing.begin()))
    return;
  for (size_t k = 0;; ++k) {
    const std::string name = LabelsName(k);
    const size_t first = k * kMaxLabelsPerParameter;
    if (first >= labels.size() && k > 0) {
      r->Remove("POINT", name);
      if (r->Find("POINT", LabelsName(k + 1)) == nullptr) break;
      continue;
    }
    const std::vector<std::string> part(
        labels.begin() + static_cast<long>(std::min(first, labels.size())),
        labels.begin() +
            static_cast<long>(std::min(first + kMaxLabelsPerParameter, labels.size())));
    if (!SameStrings(r->Find("POINT", name), part))
      r->Set("POINT", C3dParameter::Text(0, name, part));
  }
}

// MOCAP:CAPTURE_SIGMA, one float per point: the noise sigma (mm) of the capture a point was
// cleaned from (Track::capture_sigma_mm), 0 for a capture. Written only when some point has
// one, else removed, so that a capture read and written stays byte for byte as it was. A
// C3D dimension holds at most 255: more points take a 255 by n array, padded with zeros.
void SetCaptureSigmas(const std::vector<Track>& tracks, C3dRecord* r,
                      std::vector<std::string>* warnings) {
  std::vector<float> sigmas;
  bool any = false;
  for (const Track& t : tracks) {
    const double s = t.IsMarker() ? t.capture_sigma_mm : 0.0;
    any |= s > 0.0;
    sigmas.push_back(static_cast<float>(s));
  }
  if (!any) {
    if (r->Find("MOCAP", "CAPTURE_SIGMA") != nullptr) r->Remove("MOCAP", "CAPTURE_SIGMA");
    return;
  }
  const size_t columns = (sigmas.size() + 254) / 255;
  if (columns > 1) sigmas.resize(columns * 255, 0.0f);
  if (SameNumbers(r->Find("MOCAP", "CAPTURE_SIGMA"),
                  std::vector<double>(sigmas.begin(), sigmas.end())))
    return;
  C3dParameter p = C3dParameter::Floats(0, "CAPTURE_SIGMA", sigmas, false);
  if (columns > 1) p.dimensions = {255, static_cast<int>(columns)};
  p.description = "noise sigma (mm) of the capture each point was cleaned from";
  if (r->EnsureGroup("MOCAP", "mocap toolkit: what a cleanup recorded") == 0 ||
      !r->Set("MOCAP", std::move(p))) {
    if (warnings != nullptr) {
      warnings->push_back(
          "the capture noise of the cleaned points (MOCAP:CAPTURE_SIGMA) is not written: all 127 "
          "group ids are taken");
    }
  }
}

// ANALOG:RATE / the point rate when that is a whole number of samples per frame, else 0.
int AnalogRateRatio(const C3dRecord& r, double point_rate_hz) {
  const C3dParameter* rate = r.Find("ANALOG", "RATE");
  if (rate == nullptr || !(point_rate_hz > 0.0)) return 0;
  const std::vector<double> v = rate->Numbers();
  if (v.size() != 1 || !(v[0] > 0.0)) return 0;
  const double ratio = v[0] / static_cast<double>(static_cast<float>(point_rate_hz));
  const long whole = std::lround(ratio);
  return whole >= 1 && whole <= 65535 && std::abs(ratio - static_cast<double>(whole)) < 1e-6
             ? static_cast<int>(whole)
             : 0;
}

// The C3D guide defines ANALOG:OFFSET and ANALOG:SCALE as arrays, one value per channel,
// OFFSET as integers and SCALE as reals. Some writers store a scalar, or the other type,
// which readers that follow the guide refuse. A scalar becomes a one-element array, integer
// scales become floats, and whole float offsets within int16 become int16; no value
// changes, and anything else is left as it is.
void NormalizeAnalogOffset(C3dRecord* r) {
  for (const char* name : {"OFFSET", "SCALE"}) {
    C3dParameter* p = r->Find("ANALOG", name);
    if (p != nullptr && p->dimensions.empty() && p->type != C3dParameter::kChar)
      p->dimensions = {1};
  }
  if (C3dParameter* scale = r->Find("ANALOG", "SCALE");
      scale != nullptr &&
      (scale->type == C3dParameter::kInt16 || scale->type == C3dParameter::kByte)) {
    std::vector<float> values;
    for (double v : scale->Numbers()) values.push_back(static_cast<float>(v));  // |v| < 2^16: exact
    C3dParameter replacement = C3dParameter::Floats(scale->group_id, scale->name, values, false);
    replacement.dimensions = scale->dimensions;
    replacement.description = scale->description;
    replacement.locked = scale->locked;
    *scale = std::move(replacement);
  }
  C3dParameter* offset = r->Find("ANALOG", "OFFSET");
  if (offset == nullptr || offset->type != C3dParameter::kFloat) return;
  std::vector<int> whole;
  for (double v : offset->Numbers()) {
    if (!(v == std::round(v) && v >= -32768.0 && v <= 32767.0)) return;
    whole.push_back(static_cast<int>(v));
  }
  C3dParameter replacement = C3dParameter::Int16s(offset->group_id, offset->name, whole, false);
  replacement.dimensions = offset->dimensions;
  replacement.description = offset->description;
  replacement.locked = offset->locked;
  *offset = std::move(replacement);
}

}  // namespace

Result<std::string> FormatC3d(const Take& take, const C3dWriteOptions& options,
                              std::vector<std::string>* warnings) {
  const Status valid = take.Validate();
  if (!valid.ok()) return valid;
  // Take::Validate holds the rate to (0, kMaxFrameRateHz], as every reader does.
  C3dRecord r = take.c3d ? *take.c3d : C3dRecord{};
  const C3dProcessor proc =
      options.processor.value_or(take.c3d ? r.processor : C3dProcessor::kIntel);
  const bool float_storage = options.float_storage.value_or(take.c3d ? r.float_storage : true);
  const int points = static_cast<int>(take.tracks.size());
  const int64_t frames = take.FrameCount();
  const int64_t first = take.first_frame + 1, last = take.first_frame + frames;
  // Past 16 bits the count goes into a float POINT:FRAMES (exact to 2^24), POINT:LONG_FRAMES
  // and the TRIAL fields, and the header holds 1-65535 for older readers.
  const bool long_file = last > 65535;
  if (first < 1 || last > (int64_t{1} << 24)) {
    return Status(ErrorCode::kInvalidArgument,
                  "frames " + std::to_string(first) + "-" + std::to_string(last) +
                      " do not fit a C3D file's frame numbers (1 to 2^24)");
  }
  if (points > 65535) return Status(ErrorCode::kInvalidArgument, "C3D holds at most 65535 points");
  if (!take.c3d) {
    r.units = "mm";
    r.unit_to_mm = 1.0;
    r.EnsureGroup("POINT", "3-D point parameters");
  }
  const double to_mm = r.unit_to_mm;
  // A track's value per stored unit: markers are in mm and stored in POINT:UNITS; the other
  // kinds hold the file's own numbers (see c3d.h) and are stored as they are.
  auto per_unit = [&](const Track& t) { return t.IsMarker() ? to_mm : 1.0; };

  // Scale: keep the file's where it still fits; otherwise the largest coordinate / 32000.
  double max_abs = 0.0;
  for (const Track& t : take.tracks) {
    const double unit = per_unit(t);
    for (int64_t f = 0; f < frames; ++f) {
      if (t.IsValid(f))
        max_abs = std::max(max_abs, t.positions_mm.row(f).cwiseAbs().maxCoeff() / unit);
    }
  }
  double scale = std::abs(r.point_scale);
  if (!take.c3d || !(scale > 0.0) || (!float_storage && max_abs / scale > 32767.0)) {
    scale = max_abs > 0.0 ? max_abs / 32000.0 : 0.1;
  }
  const float stored_scale = static_cast<float>(float_storage ? -scale : scale);
  scale = std::abs(static_cast<double>(stored_scale));
  const double residual_unit = scale * to_mm;  // mm per residual step

  // Analog: kept when it still matches the frames.
  int channels = static_cast<int>(r.analog.cols());
  int samples_per_frame = r.analog_samples_per_frame;
  const bool analog_fits = take.c3d && channels > 0 && samples_per_frame > 0 &&
                           r.analog.rows() == frames * samples_per_frame;
  if (!analog_fits) {
    if (channels > 0 && warnings != nullptr) {
      warnings->push_back("analog data (" + std::to_string(channels) +
                          " channels) dropped: it does not match the " + std::to_string(frames) +
                          " frames written");
    }
    channels = 0;
    samples_per_frame = 0;
    if (r.FindGroup("ANALOG") != nullptr) SetCount(&r, "ANALOG", "USED", 0);
  } else {
    SetCount(&r, "ANALOG", "USED", channels);
  }
  const int analog_per_frame = channels * samples_per_frame;
  // Header word 10 is the analog rate over the point rate. With no channels written it still
  // says what ANALOG:RATE says, as readers check the two against each other.
  int header_samples_per_frame = samples_per_frame;
  if (channels == 0) header_samples_per_frame = AnalogRateRatio(r, take.frame_rate_hz);
  NormalizeAnalogOffset(&r);

  std::vector<std::string> labels;
  for (const Track& t : take.tracks) labels.push_back(t.name);
  SetCount(&r, "POINT", "USED", points);
  if (long_file) {
    SetReal(&r, "POINT", "FRAMES", static_cast<float>(frames));
    SetReal(&r, "POINT", "LONG_FRAMES", static_cast<float>(frames));
    auto split = [](int64_t v) {
      return std::vector<int>{static_cast<int>(v & 0xFFFF), static_cast<int>(v >> 16)};
    };
    r.Set("TRIAL", C3dParameter::Int16s(0, "ACTUAL_START_FIELD", split(first), false));
    r.Set("TRIAL", C3dParameter::Int16s(0, "ACTUAL_END_FIELD", split(last), false));
  } else {
    SetCount(&r, "POINT", "FRAMES", static_cast<int>(frames));
  }
  SetReal(&r, "POINT", "SCALE", stored_scale);
  SetReal(&r, "POINT", "RATE", static_cast<float>(take.frame_rate_hz));
  SetText(&r, "POINT", "UNITS", r.units);
  SetLabels(&r, labels);
  internal::SetC3dKindLists(take.tracks, &r);
  SetCaptureSigmas(take.tracks, &r, warnings);
  if (r.Find("POINT", "DATA_START") == nullptr) SetCount(&r, "POINT", "DATA_START", 0);

  // The parameter section's size does not depend on DATA_START's value: serialise once to
  // size it, set DATA_START, serialise again.
  if (r.Find("POINT", "USED") == nullptr || r.Find("POINT", "LABELS") == nullptr) {
    return Status(ErrorCode::kInvalidArgument,
                  "no room for the POINT group: all 127 group ids are taken");
  }
  std::vector<uint8_t> params;
  if (Status s = internal::SerializeC3dParameters(r, proc, &params); !s.ok()) return s;
  const size_t parameter_blocks = (4 + params.size() + kBlock - 1) / kBlock;
  if (parameter_blocks > 255)
    return Status(ErrorCode::kInvalidArgument, "the parameter section exceeds 255 blocks");
  const int data_start = static_cast<int>(2 + parameter_blocks);
  SetCount(&r, "POINT", "DATA_START", data_start);
  if (Status s = internal::SerializeC3dParameters(r, proc, &params); !s.ok()) return s;

  const size_t word = float_storage ? 4 : 2;
  const size_t frame_bytes =
      word * (4 * static_cast<size_t>(points) + static_cast<size_t>(analog_per_frame));
  const size_t data_offset = (static_cast<size_t>(data_start) - 1) * kBlock;
  const size_t data_bytes = frame_bytes * static_cast<size_t>(frames);
  std::string out(((data_offset + data_bytes + kBlock - 1) / kBlock) * kBlock, '\0');
  uint8_t* bytes = reinterpret_cast<uint8_t*>(out.data());

  // Header.
  auto put_word = [&](int w, uint16_t v) { StoreU16(bytes + 2 * (w - 1), v, proc); };
  auto put_real = [&](int w, float v) { StoreF32(bytes + 2 * (w - 1), v, proc); };
  bytes[0] = 2;
  bytes[1] = 0x50;
  put_word(2, static_cast<uint16_t>(points));
  put_word(3, static_cast<uint16_t>(analog_per_frame));
  put_word(4, static_cast<uint16_t>(long_file ? 1 : first));
  put_word(5, static_cast<uint16_t>(long_file ? 65535 : last));
  put_word(6, r.max_interpolation_gap);
  put_real(7, stored_scale);
  put_word(9, static_cast<uint16_t>(data_start));
  put_word(10, static_cast<uint16_t>(header_samples_per_frame));
  put_real(11, static_cast<float>(take.frame_rate_hz));
  const C3dRecord::HeaderEvents& ev = r.header_events;
  put_word(148, ev.label_range_key);
  put_word(149, ev.label_range_block);
  put_word(150, ev.four_char_key);
  put_word(151, ev.count);
  for (int i = 0; i < 18; ++i) {
    put_real(153 + 2 * i, ev.times[static_cast<size_t>(i)]);
    bytes[2 * (189 - 1) + i] = ev.display[static_cast<size_t>(i)];
    std::memcpy(bytes + 2 * (199 - 1) + 4 * i, ev.labels[static_cast<size_t>(i)].data(), 4);
  }

  // Parameter section.
  uint8_t* ph = bytes + kBlock;
  ph[0] = 1;
  ph[1] = 0x50;
  ph[2] = static_cast<uint8_t>(parameter_blocks);
  ph[3] = static_cast<uint8_t>(proc);
  std::memcpy(ph + 4, params.data(), params.size());

  // Frames.
  const bool masks_fit =
      take.c3d && r.camera_masks.rows() == frames && r.camera_masks.cols() == points;
  uint8_t* p = bytes + data_offset;
  for (int64_t f = 0; f < frames; ++f) {
    for (int i = 0; i < points; ++i, p += 4 * word) {
      const Track& t = take.tracks[static_cast<size_t>(i)];
      int16_t word4 = -1;
      double xyz[3] = {0.0, 0.0, 0.0};
      if (t.IsValid(f)) {
        const double residual =
            t.residuals.size() == frames && t.residuals[f] >= 0.0 ? t.residuals[f] : 0.0;
        const int steps =
            std::clamp(static_cast<int>(std::lround(residual / residual_unit)), 0, 255);
        const int mask = masks_fit ? (r.camera_masks(f, i) & 0x7F) : 0;
        word4 = static_cast<int16_t>((mask << 8) | steps);
        const double unit = per_unit(t);
        for (int a = 0; a < 3; ++a) xyz[a] = t.positions_mm(f, a) / unit;
      }
      if (float_storage) {
        for (int a = 0; a < 3; ++a) StoreF32(p + 4 * a, static_cast<float>(xyz[a]), proc);
        StoreF32(p + 12, static_cast<float>(word4), proc);
      } else {
        for (int a = 0; a < 3; ++a) {
          const double q = std::round(xyz[a] / scale);
          if (q < -32768.0 || q > 32767.0) {
            return Status(ErrorCode::kInvalidArgument,
                          std::string(PointKindName(t.kind)) + " '" + t.name + "' frame " +
                              std::to_string(first + f) +
                              ": a coordinate does not fit 16 bits at POINT:SCALE " +
                              internal::Readable(scale) + "; write with float storage");
          }
          StoreI16(p + 2 * a, static_cast<int16_t>(q), proc);
        }
        StoreI16(p + 6, word4, proc);
      }
    }
    for (int s = 0; s < samples_per_frame; ++s) {
      const int64_t row = f * samples_per_frame + s;
      for (int c = 0; c < channels; ++c, p += word) {
        const double v = r.analog(row, c);
        if (float_storage) {
          StoreF32(p, static_cast<float>(v), proc);
        } else {
          StoreU16(p, static_cast<uint16_t>(static_cast<int32_t>(std::lround(v))), proc);
        }
      }
    }
  }
  return out;
}

Status WriteC3d(const Take& take, const std::string& path, const C3dWriteOptions& options,
                std::vector<std::string>* warnings) {
  Result<std::string> bytes = FormatC3d(take, options, warnings);
  if (!bytes.ok())
    return Status(bytes.status().code(), path + ": cannot write: " + bytes.status().message());
  return WriteFileAtomically(path, *bytes);
}

}  // namespace mocap
