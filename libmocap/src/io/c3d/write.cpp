// Writing C3D files: the record's parameters, updated for the take, then the frames.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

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

// What the steps of FormatC3d share: the take, its record as it is updated for the take,
// and the layout chosen for the file.
struct C3dWriter {
  const Take& take;
  C3dRecord r;
  C3dProcessor proc = C3dProcessor::kIntel;
  bool float_storage = true;
  int points = 0;
  int64_t frames = 0;
  int64_t first = 0, last = 0;
  bool long_file = false;
  double to_mm = 1.0;
  float stored_scale = 0.0f;   // POINT:SCALE, negative for float storage
  double scale = 0.0;          // its magnitude
  double residual_unit = 0.0;  // mm per residual step
  int channels = 0;
  int samples_per_frame = 0;
  int analog_per_frame = 0;
  int header_samples_per_frame = 0;

  // A track's value per stored unit: markers are in mm and stored in POINT:UNITS; the other
  // kinds hold the file's own numbers (see c3d.h) and are stored as they are.
  double PerUnit(const Track& t) const { return t.IsMarker() ? to_mm : 1.0; }
};

// Scale: keep the file's where it still fits; otherwise the largest coordinate / 32000.
void ChooseScale(C3dWriter* w) {
  double max_abs = 0.0;
  for (const Track& t : w->take.tracks) {
    const double unit = w->PerUnit(t);
    for (int64_t f = 0; f < w->frames; ++f) {
      if (t.IsValid(f))
        max_abs = std::max(max_abs, t.positions_mm.row(f).cwiseAbs().maxCoeff() / unit);
    }
  }
  double scale = std::abs(w->r.point_scale);
  if (!w->take.c3d || !(scale > 0.0) || (!w->float_storage && max_abs / scale > 32767.0)) {
    scale = max_abs > 0.0 ? max_abs / 32000.0 : 0.1;
  }
  // POINT:SCALE is a float32: no smaller than its least normal number (a take of
  // denormal-small coordinates would store a scale of 0, which no reader takes), and no
  // larger than Take::Validate's coordinates need (kMaxCoordinateMm / 32000, far below
  // float32's largest).
  scale = std::max(scale, static_cast<double>(std::numeric_limits<float>::min()));
  w->stored_scale = static_cast<float>(w->float_storage ? -scale : scale);
  w->scale = std::abs(static_cast<double>(w->stored_scale));
  w->residual_unit = w->scale * w->to_mm;  // mm per residual step
}

// Analog: kept when it still matches the frames.
void KeepAnalog(C3dWriter* w, std::vector<std::string>* warnings) {
  C3dRecord& r = w->r;
  int channels = static_cast<int>(r.analog.cols());
  int samples_per_frame = r.analog_samples_per_frame;
  const bool analog_fits = w->take.c3d && channels > 0 && samples_per_frame > 0 &&
                           r.analog.rows() == w->frames * samples_per_frame;
  if (!analog_fits) {
    if (channels > 0 && warnings != nullptr) {
      warnings->push_back("analog data (" + std::to_string(channels) +
                          " channels) dropped: it does not match the " + std::to_string(w->frames) +
                          " frames written");
    }
    channels = 0;
    samples_per_frame = 0;
    if (r.FindGroup("ANALOG") != nullptr) SetCount(&r, "ANALOG", "USED", 0);
  } else {
    SetCount(&r, "ANALOG", "USED", channels);
  }
  w->channels = channels;
  w->samples_per_frame = samples_per_frame;
  w->analog_per_frame = channels * samples_per_frame;
  // Header word 10 is the analog rate over the point rate. With no channels written it still
  // says what ANALOG:RATE says, as readers check the two against each other.
  w->header_samples_per_frame = samples_per_frame;
  if (channels == 0) w->header_samples_per_frame = AnalogRateRatio(r, w->take.frame_rate_hz);
  NormalizeAnalogOffset(&r);
}

// The POINT parameters (and TRIAL, MOCAP) set from the take.
void SetPointParameters(C3dWriter* w, std::vector<std::string>* warnings) {
  C3dRecord& r = w->r;
  const Take& take = w->take;
  std::vector<std::string> labels;
  for (const Track& t : take.tracks) labels.push_back(t.FileLabel());  // as the file had them
  SetCount(&r, "POINT", "USED", w->points);
  if (w->long_file) {
    SetReal(&r, "POINT", "FRAMES", static_cast<float>(w->frames));
    SetReal(&r, "POINT", "LONG_FRAMES", static_cast<float>(w->frames));
    auto split = [](int64_t v) {
      return std::vector<int>{static_cast<int>(v & 0xFFFF), static_cast<int>(v >> 16)};
    };
    r.Set("TRIAL", C3dParameter::Int16s(0, "ACTUAL_START_FIELD", split(w->first), false));
    r.Set("TRIAL", C3dParameter::Int16s(0, "ACTUAL_END_FIELD", split(w->last), false));
  } else {
    SetCount(&r, "POINT", "FRAMES", static_cast<int>(w->frames));
  }
  SetReal(&r, "POINT", "SCALE", w->stored_scale);
  SetReal(&r, "POINT", "RATE", static_cast<float>(take.frame_rate_hz));
  SetText(&r, "POINT", "UNITS", r.units);
  SetLabels(&r, labels);
  internal::SetC3dKindLists(take.tracks, &r);
  SetCaptureSigmas(take.tracks, &r, warnings);
  if (r.Find("POINT", "DATA_START") == nullptr) SetCount(&r, "POINT", "DATA_START", 0);
}

// The parameter section's size does not depend on DATA_START's value: serialise once to
// size it, set DATA_START, serialise again.
Status SerializeParameters(C3dWriter* w, std::vector<uint8_t>* params, size_t* parameter_blocks,
                           int* data_start) {
  C3dRecord& r = w->r;
  if (r.Find("POINT", "USED") == nullptr || r.Find("POINT", "LABELS") == nullptr) {
    return Status(ErrorCode::kInvalidArgument,
                  "no room for the POINT group: all 127 group ids are taken");
  }
  if (Status s = internal::SerializeC3dParameters(r, w->proc, params); !s.ok()) return s;
  *parameter_blocks = (4 + params->size() + kBlock - 1) / kBlock;
  if (*parameter_blocks > 255)
    return Status(ErrorCode::kInvalidArgument, "the parameter section exceeds 255 blocks");
  *data_start = static_cast<int>(2 + *parameter_blocks);
  SetCount(&r, "POINT", "DATA_START", *data_start);
  return internal::SerializeC3dParameters(r, w->proc, params);
}

// Header.
void WriteHeader(const C3dWriter& w, int data_start, uint8_t* bytes) {
  const C3dProcessor proc = w.proc;
  auto put_word = [&](int k, uint16_t v) { StoreU16(bytes + 2 * (k - 1), v, proc); };
  auto put_real = [&](int k, float v) { StoreF32(bytes + 2 * (k - 1), v, proc); };
  bytes[0] = 2;
  bytes[1] = 0x50;
  put_word(2, static_cast<uint16_t>(w.points));
  put_word(3, static_cast<uint16_t>(w.analog_per_frame));
  put_word(4, static_cast<uint16_t>(w.long_file ? 1 : w.first));
  put_word(5, static_cast<uint16_t>(w.long_file ? 65535 : w.last));
  put_word(6, w.r.max_interpolation_gap);
  put_real(7, w.stored_scale);
  put_word(9, static_cast<uint16_t>(data_start));
  put_word(10, static_cast<uint16_t>(w.header_samples_per_frame));
  put_real(11, static_cast<float>(w.take.frame_rate_hz));
  const C3dRecord::HeaderEvents& ev = w.r.header_events;
  put_word(148, ev.label_range_key);
  put_word(149, ev.label_range_block);
  put_word(150, ev.four_char_key);
  put_word(151, ev.count);
  for (int i = 0; i < 18; ++i) {
    put_real(153 + 2 * i, ev.times[static_cast<size_t>(i)]);
    bytes[2 * (189 - 1) + i] = ev.display[static_cast<size_t>(i)];
    std::memcpy(bytes + 2 * (199 - 1) + 4 * i, ev.labels[static_cast<size_t>(i)].data(), 4);
  }
}

// Point i of frame f at `p`: x, y, z and the residual word (mask and residual steps).
Status WritePoint(const C3dWriter& w, int64_t f, int i, bool masks_fit, uint8_t* p) {
  const C3dProcessor proc = w.proc;
  const Track& t = w.take.tracks[static_cast<size_t>(i)];
  int16_t word4 = -1;
  double xyz[3] = {0.0, 0.0, 0.0};
  if (t.IsValid(f)) {
    const double residual =
        t.residuals.size() == w.frames && t.residuals[f] >= 0.0 ? t.residuals[f] : 0.0;
    const int steps = std::clamp(static_cast<int>(std::lround(residual / w.residual_unit)), 0, 255);
    const int mask = masks_fit ? (w.r.camera_masks(f, i) & 0x7F) : 0;
    word4 = static_cast<int16_t>((mask << 8) | steps);
    const double unit = w.PerUnit(t);
    for (int a = 0; a < 3; ++a) xyz[a] = t.positions_mm(f, a) / unit;
  }
  if (w.float_storage) {
    for (int a = 0; a < 3; ++a) StoreF32(p + 4 * a, static_cast<float>(xyz[a]), proc);
    StoreF32(p + 12, static_cast<float>(word4), proc);
    return Status::Ok();
  }
  for (int a = 0; a < 3; ++a) {
    const double q = std::round(xyz[a] / w.scale);
    if (q < -32768.0 || q > 32767.0) {
      return Status(ErrorCode::kInvalidArgument,
                    std::string(PointKindName(t.kind)) + " '" + t.name + "' frame " +
                        std::to_string(w.first + f) +
                        ": a coordinate does not fit 16 bits at POINT:SCALE " +
                        internal::Readable(w.scale) + "; write with float storage");
    }
    StoreI16(p + 2 * a, static_cast<int16_t>(q), proc);
  }
  StoreI16(p + 6, word4, proc);
  return Status::Ok();
}

// Frames: the points, then the analog samples of each.
Status WriteFrames(const C3dWriter& w, size_t word, uint8_t* p) {
  const bool masks_fit =
      w.take.c3d && w.r.camera_masks.rows() == w.frames && w.r.camera_masks.cols() == w.points;
  for (int64_t f = 0; f < w.frames; ++f) {
    for (int i = 0; i < w.points; ++i, p += 4 * word) {
      if (Status s = WritePoint(w, f, i, masks_fit, p); !s.ok()) return s;
    }
    for (int s = 0; s < w.samples_per_frame; ++s) {
      const int64_t row = f * w.samples_per_frame + s;
      for (int c = 0; c < w.channels; ++c, p += word) {
        const double v = w.r.analog(row, c);
        if (w.float_storage) {
          StoreF32(p, static_cast<float>(v), w.proc);
        } else {
          StoreU16(p, static_cast<uint16_t>(static_cast<int32_t>(std::lround(v))), w.proc);
        }
      }
    }
  }
  return Status::Ok();
}

}  // namespace

Status C3dWriteOptions::Validate() const {
  if (processor && *processor != C3dProcessor::kIntel && *processor != C3dProcessor::kDec &&
      *processor != C3dProcessor::kMips) {
    return {ErrorCode::kInvalidArgument, "C3dWriteOptions::processor is " +
                                             std::to_string(static_cast<int>(*processor)) +
                                             "; expected 84 (Intel), 85 (DEC) or 86 (MIPS/SGI)"};
  }
  return Status::Ok();
}

Result<std::string> FormatC3d(const Take& take, const C3dWriteOptions& options,
                              std::vector<std::string>* warnings) {
  if (Status valid = options.Validate(); !valid.ok()) return valid;
  const Status valid = take.Validate();
  if (!valid.ok()) return valid;
  // Take::Validate holds the rate to take/limits.h's range, as every reader does.
  C3dWriter w{take, take.c3d ? *take.c3d : C3dRecord{}};
  w.proc = options.processor.value_or(take.c3d ? w.r.processor : C3dProcessor::kIntel);
  w.float_storage = options.float_storage.value_or(take.c3d ? w.r.float_storage : true);
  w.points = static_cast<int>(take.tracks.size());
  w.frames = take.FrameCount();
  w.first = take.first_frame + 1;
  w.last = take.first_frame + w.frames;
  // Past 16 bits the count goes into a float POINT:FRAMES (exact to 2^24), POINT:LONG_FRAMES
  // and the TRIAL fields, and the header holds 1-65535 for older readers.
  w.long_file = w.last > 65535;
  if (w.first < 1 || w.last > (int64_t{1} << 24)) {
    return Status(ErrorCode::kInvalidArgument,
                  "frames " + std::to_string(w.first) + "-" + std::to_string(w.last) +
                      " do not fit a C3D file's frame numbers (1 to 16777216)");
  }
  if (w.points > 65535)
    return Status(ErrorCode::kInvalidArgument, "C3D holds at most 65535 points");
  if (!take.c3d) {
    w.r.units = "mm";
    w.r.unit_to_mm = 1.0;
    w.r.EnsureGroup("POINT", "3-D point parameters");
  }
  w.to_mm = w.r.unit_to_mm;
  ChooseScale(&w);
  KeepAnalog(&w, warnings);
  SetPointParameters(&w, warnings);
  std::vector<uint8_t> params;
  size_t parameter_blocks = 0;
  int data_start = 0;
  if (Status s = SerializeParameters(&w, &params, &parameter_blocks, &data_start); !s.ok())
    return s;

  const size_t word = w.float_storage ? 4 : 2;
  const size_t frame_bytes =
      word * (4 * static_cast<size_t>(w.points) + static_cast<size_t>(w.analog_per_frame));
  const size_t data_offset = (static_cast<size_t>(data_start) - 1) * kBlock;
  const size_t data_bytes = frame_bytes * static_cast<size_t>(w.frames);
  std::string out(((data_offset + data_bytes + kBlock - 1) / kBlock) * kBlock, '\0');
  uint8_t* bytes = reinterpret_cast<uint8_t*>(out.data());
  WriteHeader(w, data_start, bytes);
  // Parameter section.
  uint8_t* ph = bytes + kBlock;
  ph[0] = 1;
  ph[1] = 0x50;
  ph[2] = static_cast<uint8_t>(parameter_blocks);
  ph[3] = static_cast<uint8_t>(w.proc);
  std::memcpy(ph + 4, params.data(), params.size());
  if (Status s = WriteFrames(w, word, bytes + data_offset); !s.ok()) return s;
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
