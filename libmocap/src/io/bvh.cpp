#include "mocap/io/bvh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>

#include "internal/number_text.h"
#include "internal/read_limits.h"
#include "mocap/io/atomic_file.h"
#include "mocap/take/limits.h"

namespace mocap {
namespace {

using internal::AppendShortest;
using internal::ParseFiniteDouble;
using internal::Readable;

// BVH whitespace: ASCII only, whatever the locale, so that label bytes such as Latin-1 0xA0
// or 0xE9 stay inside names.
bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// Whitespace-separated words with the line each stands on.
class Words {
 public:
  explicit Words(std::string_view text) : text_(text) {}
  // The next word, or an empty view at the end.
  std::string_view Next() {
    while (pos_ < text_.size() && IsSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const size_t start = pos_;
    while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  size_t line() const { return line_; }
  size_t position() const { return pos_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  size_t line_ = 1;
};

std::optional<BvhChannel> ChannelFromName(std::string_view w) {
  if (w == "Xposition") return BvhChannel::kXposition;
  if (w == "Yposition") return BvhChannel::kYposition;
  if (w == "Zposition") return BvhChannel::kZposition;
  if (w == "Xrotation") return BvhChannel::kXrotation;
  if (w == "Yrotation") return BvhChannel::kYrotation;
  if (w == "Zrotation") return BvhChannel::kZrotation;
  return std::nullopt;
}

const char* ChannelName(BvhChannel c) {
  switch (c) {
    case BvhChannel::kXposition:
      return "Xposition";
    case BvhChannel::kYposition:
      return "Yposition";
    case BvhChannel::kZposition:
      return "Zposition";
    case BvhChannel::kXrotation:
      return "Xrotation";
    case BvhChannel::kYrotation:
      return "Yrotation";
    case BvhChannel::kZrotation:
      return "Zrotation";
  }
  return "";
}

double RateFromFrameTime(double frame_time) {
  double r = 1.0 / frame_time;
  if (std::abs(r - std::round(r)) < 1e-4 * r) r = std::round(r);  // ".0083333" is 1/120
  return r;
}

}  // namespace

std::vector<Eigen::Vector3d> BvhJointPositions(const BvhRecord& record,
                                               const Eigen::VectorXd& values) {
  const size_t n = record.joints.size();
  std::vector<Eigen::Matrix3d> rotation(n);
  std::vector<Eigen::Vector3d> position(n);
  for (size_t j = 0; j < n; ++j) {
    const BvhJoint& joint = record.joints[j];
    Eigen::Vector3d local = joint.offset;
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      const double v = values[joint.first_channel + static_cast<Eigen::Index>(c)];
      const double radians = v * (M_PI / 180.0);
      switch (joint.channels[c]) {
        case BvhChannel::kXposition:
          local.x() += v;
          break;
        case BvhChannel::kYposition:
          local.y() += v;
          break;
        case BvhChannel::kZposition:
          local.z() += v;
          break;
        case BvhChannel::kXrotation:
          r = r * Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitX()).toRotationMatrix();
          break;
        case BvhChannel::kYrotation:
          r = r * Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitY()).toRotationMatrix();
          break;
        case BvhChannel::kZrotation:
          r = r * Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitZ()).toRotationMatrix();
          break;
      }
    }
    if (joint.parent < 0) {
      rotation[j] = r;
      position[j] = local;
    } else {
      const size_t p = static_cast<size_t>(joint.parent);
      rotation[j] = rotation[p] * r;
      position[j] = position[p] + rotation[p] * local;
    }
  }
  for (Eigen::Vector3d& p : position) p *= record.unit_mm;
  return position;
}

Status BvhReadOptions::Validate() const {
  if (!(std::isfinite(unit_mm) && unit_mm >= kMinBvhUnitMm && unit_mm <= kMaxBvhUnitMm)) {
    return {ErrorCode::kInvalidArgument,
            "BvhReadOptions::unit_mm must be a finite positive number of mm per file unit, from "
            "1e-6 to 1e6, is " +
                Readable(unit_mm)};
  }
  return Status::Ok();
}

namespace {

// What the steps of ParseBvh share: the text's words, where messages point, and the record
// and take read so far.
struct BvhReader {
  std::string_view text;  // without a byte order mark
  const std::string& source;
  Words words;
  TakeRead out;
  BvhRecord record;

  // A parse error at the line of the last word read.
  Status Error(const std::string& what) const {
    return Status(ErrorCode::kParseError,
                  source + ":" + std::to_string(words.line()) + ": " + what);
  }
  // The next word, which must be `expected`.
  Status Expect(std::string_view expected) {
    const std::string_view w = words.Next();
    if (w == expected) return Status::Ok();
    return Error("expected '" + std::string(expected) + "', found '" +
                 std::string(w.empty() ? "the end of the file" : w) + "'");
  }
};

// The numbers of the MOTION header.
struct BvhMotionHeader {
  double declared_frames = 0.0;  // "Frames:", which the rows overrule
  double frame_time = 0.0;       // "Frame Time:", in s
};

Status ReadOffset(BvhReader& r, BvhJoint* joint) {
  if (Status s = r.Expect("OFFSET"); !s.ok()) return s;
  for (int a = 0; a < 3; ++a) {
    const std::string_view w = r.words.Next();
    const std::optional<double> v = ParseFiniteDouble(w);
    if (!v)
      return r.Error("OFFSET of '" + joint->name + "': expected a number, found '" +
                     std::string(w) + "'");
    joint->offset[a] = *v;
    joint->offset_text.push_back(std::string(w));
  }
  return Status::Ok();
}

Status ReadChannels(BvhReader& r, BvhJoint* joint) {
  if (Status s = r.Expect("CHANNELS"); !s.ok()) return s;
  const std::string_view count_word = r.words.Next();
  const std::optional<double> count = ParseFiniteDouble(count_word);
  if (!count || *count < 0 || *count > 6 || *count != std::floor(*count)) {
    return r.Error("CHANNELS of '" + joint->name + "': expected a count from 0 to 6, found '" +
                   std::string(count_word) + "'");
  }
  for (int c = 0; c < static_cast<int>(*count); ++c) {
    const std::string_view cw = r.words.Next();
    const std::optional<BvhChannel> ch = ChannelFromName(cw);
    if (!ch)
      return r.Error("CHANNELS of '" + joint->name +
                     "': expected Xposition ... Zrotation, found '" + std::string(cw) + "'");
    joint->channels.push_back(*ch);
  }
  return Status::Ok();
}

// One joint (ROOT, JOINT or End Site) from its keyword `w` to its channels, appended to the
// record and opened on `parents`.
Status ReadJoint(BvhReader& r, std::string_view w, std::vector<int>* parents) {
  if (parents->size() >= static_cast<size_t>(kMaxBvhDepth)) {
    return r.Error("'" + std::string(w) + "' opens level " + std::to_string(parents->size() + 1) +
                   " of the hierarchy; at most " + std::to_string(kMaxBvhDepth) +
                   " nested levels are read");
  }
  BvhJoint joint;
  joint.parent = parents->empty() ? -1 : parents->back();
  if (w == "ROOT" && !parents->empty()) return r.Error("ROOT inside another joint");
  if (w != "ROOT" && parents->empty()) return r.Error("'" + std::string(w) + "' outside any ROOT");
  if (w == "End") {
    if (Status s = r.Expect("Site"); !s.ok()) return s;
    joint.end_site = true;
    joint.name = r.record.joints[static_cast<size_t>(joint.parent)].name + "_End";
  } else {
    const std::string_view name = r.words.Next();
    if (name.empty() || name == "{")
      return r.Error("expected a joint name after " + std::string(w));
    joint.name = std::string(name);
  }
  if (Status s = r.Expect("{"); !s.ok()) return s;
  if (Status s = ReadOffset(r, &joint); !s.ok()) return s;
  if (!joint.end_site) {
    if (Status s = ReadChannels(r, &joint); !s.ok()) return s;
  }
  joint.first_channel = r.record.channel_count;
  r.record.channel_count += static_cast<int>(joint.channels.size());
  parents->push_back(static_cast<int>(r.record.joints.size()));
  r.record.joints.push_back(std::move(joint));
  return Status::Ok();
}

// From HIERARCHY to the word MOTION.
Status ReadHierarchy(BvhReader& r) {
  if (Status s = r.Expect("HIERARCHY"); !s.ok()) return s;

  // Joints, depth first; `parents` is the stack of open joints.
  std::vector<int> parents;
  std::string_view w = r.words.Next();
  while (w == "ROOT" || w == "JOINT" || w == "End" || w == "}") {
    if (w == "}") {
      if (parents.empty()) return r.Error("a '}' closes no joint");
      parents.pop_back();
    } else if (Status s = ReadJoint(r, w, &parents); !s.ok()) {
      return s;
    }
    w = r.words.Next();
  }
  if (!parents.empty())
    return r.Error("'" + std::string(w) + "': joint '" +
                   r.record.joints[static_cast<size_t>(parents.back())].name + "' is not closed");
  if (r.record.joints.empty()) return r.Error("expected a ROOT joint");
  if (w != "MOTION")
    return r.Error("expected 'MOTION', found '" +
                   std::string(w.empty() ? "the end of the file" : w) + "'");
  return Status::Ok();
}

// "Frames: N" and "Frame Time: T" after MOTION.
Status ReadMotionHeader(BvhReader& r, BvhMotionHeader* h) {
  if (Status s = r.Expect("Frames:"); !s.ok()) return s;
  const std::string_view frames_word = r.words.Next();
  const std::optional<double> declared = ParseFiniteDouble(frames_word);
  if (!declared || *declared < 0) {
    return r.Error("expected a frame count from 0 after 'Frames:', found '" +
                   std::string(frames_word) + "'");
  }
  if (Status s = r.Expect("Frame"); !s.ok()) return s;
  if (Status s = r.Expect("Time:"); !s.ok()) return s;
  const std::string_view time_word = r.words.Next();
  const std::optional<double> frame_time = ParseFiniteDouble(time_word);
  if (!frame_time || *frame_time <= 0)
    return r.Error("expected a positive frame time after 'Frame Time:', found '" +
                   std::string(time_word) + "'");
  if (!internal::IsSaneFrameRate(RateFromFrameTime(*frame_time))) {
    return r.Error("'Frame Time: " + std::string(time_word) + "' s is " +
                   Readable(1.0 / *frame_time) + " Hz; expected a frame rate of " +
                   internal::SaneFrameRateRange());
  }
  r.record.frame_time_text = std::string(time_word);
  h->declared_frames = *declared;
  h->frame_time = *frame_time;
  return Status::Ok();
}

// The motion rows: the rest of the text, one line per frame, into the record's text and
// values.
Status ReadFrameRows(BvhReader& r, const BvhMotionHeader& h) {
  BvhRecord& record = r.record;
  std::string_view rest = r.text.substr(r.words.position());
  size_t line_no = r.words.line();
  size_t pos = 0;
  std::vector<double> values;
  while (pos < rest.size()) {
    size_t end = rest.find('\n', pos);
    if (end == std::string_view::npos) end = rest.size();
    std::string_view line = rest.substr(pos, end - pos);
    pos = end + 1;
    Words row(line);
    std::vector<std::string> tokens;
    for (std::string_view t = row.Next(); !t.empty(); t = row.Next()) tokens.emplace_back(t);
    const size_t this_line = line_no;
    ++line_no;
    if (tokens.empty()) continue;
    if (static_cast<int>(tokens.size()) != record.channel_count) {
      return Status(ErrorCode::kParseError,
                    r.source + ":" + std::to_string(this_line) + ": expected " +
                        std::to_string(record.channel_count) + " channel values, found " +
                        std::to_string(tokens.size()));
    }
    for (size_t c = 0; c < tokens.size(); ++c) {
      const std::optional<double> v = ParseFiniteDouble(tokens[c]);
      if (!v) {
        return Status(ErrorCode::kParseError, r.source + ":" + std::to_string(this_line) +
                                                  ": value " + std::to_string(c + 1) +
                                                  ": expected a number, found '" + tokens[c] + "'");
      }
      values.push_back(*v);
    }
    record.motion_text.push_back(std::move(tokens));
  }
  const int64_t frames = static_cast<int64_t>(record.motion_text.size());
  if (h.declared_frames != static_cast<double>(frames)) {
    r.out.warnings.push_back(r.source + ": 'Frames: " + Readable(h.declared_frames) +
                             "' but the file holds " + std::to_string(frames) +
                             " rows; following the rows");
  }
  record.motion =
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          values.data(), frames, record.channel_count);
  return Status::Ok();
}

// The take: one track per joint, its positions from the skeleton at every frame; the record
// moves into it.
void BuildTake(BvhReader& r, const BvhMotionHeader& h) {
  BvhRecord& record = r.record;
  // Two joints of one name (CMU's skeletons have two 'Chest's) are both kept, as tracks of
  // that name; whatever looks a joint up by name finds the first, which the user must know.
  for (size_t j = 0; j < record.joints.size(); ++j) {
    for (size_t k = 0; k < j; ++k) {
      if (record.joints[k].name != record.joints[j].name) continue;
      r.out.warnings.push_back(r.source + ": two joints are named '" + record.joints[j].name +
                               "' (joints " + std::to_string(k + 1) + " and " +
                               std::to_string(j + 1) +
                               " in file order); an edit, marker choice or report naming it "
                               "means the first");
      break;
    }
  }
  const int64_t frames = static_cast<int64_t>(record.motion_text.size());
  Take& take = r.out.take;
  take.source_format = "BVH";
  take.frame_rate_hz = RateFromFrameTime(h.frame_time);
  take.frame_number_base = 1;
  take.tracks.resize(record.joints.size());
  for (size_t j = 0; j < record.joints.size(); ++j) {
    take.tracks[j].name = record.joints[j].name;
    take.tracks[j].positions_mm.resize(frames, 3);
  }
  for (int64_t f = 0; f < frames; ++f) {
    const std::vector<Eigen::Vector3d> p =
        BvhJointPositions(record, record.motion.row(f).transpose());
    for (size_t j = 0; j < p.size(); ++j) take.tracks[j].positions_mm.row(f) = p[j].transpose();
  }
  take.properties.emplace_back(
      "units", "BVH units of " + [&] {
        std::string s;
        AppendShortest(&s, record.unit_mm);
        return s;
      }() + " mm");
  take.bvh = std::move(record);
}

}  // namespace

Result<TakeRead> ParseBvh(std::string_view text, const std::string& source,
                          const BvhReadOptions& options) {
  if (Status valid = options.Validate(); !valid.ok()) return valid;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte order mark
  BvhReader r{text, source, Words(text), {}, {}};
  r.record.unit_mm = options.unit_mm;
  if (Status s = ReadHierarchy(r); !s.ok()) return s;
  // Line endings as the file has them, the hierarchy's and the motion's apart (CMU's files
  // end the hierarchy's lines with CRLF and the rows with LF): the end of the MOTION line
  // divides them.
  const size_t motion_line_end = std::min(text.find('\n', r.words.position()), text.size());
  r.record.crlf = text.substr(0, motion_line_end + 1).find("\r\n") != std::string_view::npos;
  r.record.motion_crlf = motion_line_end < text.size() &&
                         text.substr(motion_line_end + 1).find("\r\n") != std::string_view::npos;
  BvhMotionHeader header;
  if (Status s = ReadMotionHeader(r, &header); !s.ok()) return s;
  if (Status s = ReadFrameRows(r, header); !s.ok()) return s;
  BuildTake(r, header);
  // Every joint the skeleton puts within take/limits.h's bounds, as ReadTake holds every
  // reader's take: offsets and rotations that are each finite can still place a joint where
  // no writer could put it (an End Site 5e36 units out).
  if (Status s = r.out.take.Validate(); !s.ok())
    return Status(ErrorCode::kParseError, source + ": " + s.message());
  return std::move(r.out);
}

Result<TakeRead> ReadBvh(const std::string& path, const BvhReadOptions& options) {
  Result<std::string> text = ReadFileToString(path);
  if (!text.ok()) return text.status();
  return ParseBvh(*text, path, options);
}

namespace {

// What the writer relies on in a record that code (not the reader) may have built: parents
// before their children (so no cycles), at most kMaxBvhDepth levels, channel columns within
// the rows, and one row of values per frame.
Status CheckWritable(const BvhRecord& r, int64_t frames) {
  auto invalid = [](const std::string& what) {
    return Status(ErrorCode::kInvalidArgument, "BVH skeleton: " + what);
  };
  std::vector<int> depth(r.joints.size(), 1);
  for (size_t j = 0; j < r.joints.size(); ++j) {
    const BvhJoint& joint = r.joints[j];
    if (joint.parent >= static_cast<int>(j)) {
      return invalid("joint '" + joint.name + "' (" + std::to_string(j) + ") has parent " +
                     std::to_string(joint.parent) + "; a parent must come before its children");
    }
    if (joint.parent >= 0) depth[j] = depth[static_cast<size_t>(joint.parent)] + 1;
    if (depth[j] > kMaxBvhDepth) {
      return invalid("joint '" + joint.name + "' is nested " + std::to_string(depth[j]) +
                     " levels deep; at most " + std::to_string(kMaxBvhDepth) +
                     " levels are written");
    }
    if (joint.first_channel < 0 || joint.channels.size() > 6 ||
        joint.first_channel + static_cast<int>(joint.channels.size()) > r.channel_count) {
      return invalid("joint '" + joint.name + "' has channels " +
                     std::to_string(joint.first_channel) + " to " +
                     std::to_string(joint.first_channel + static_cast<int>(joint.channels.size())) +
                     " of " + std::to_string(r.channel_count));
    }
  }
  if (r.motion.rows() != frames || r.motion.cols() != r.channel_count) {
    return invalid("the motion values are " + std::to_string(r.motion.rows()) + " by " +
                   std::to_string(r.motion.cols()) + "; expected " + std::to_string(frames) +
                   " frames by " + std::to_string(r.channel_count) + " channels");
  }
  for (size_t f = 0; f < r.motion_text.size(); ++f) {
    if (static_cast<int>(r.motion_text[f].size()) != r.channel_count) {
      return invalid("motion row " + std::to_string(f + 1) + " has " +
                     std::to_string(r.motion_text[f].size()) + " values; expected " +
                     std::to_string(r.channel_count));
    }
  }
  return Status::Ok();
}

// The HIERARCHY section, depth first. Children lists, to write the hierarchy depth first;
// without recursion, by a stack of joints to open (and, marked, to close), the depth bounded
// by CheckWritable.
void AppendHierarchy(const BvhRecord& r, const std::string& nl, std::string* result) {
  std::string& out = *result;
  out += "HIERARCHY" + nl;
  std::vector<std::vector<size_t>> children(r.joints.size());
  for (size_t j = 0; j < r.joints.size(); ++j) {
    if (r.joints[j].parent >= 0) children[static_cast<size_t>(r.joints[j].parent)].push_back(j);
  }
  struct Step {
    size_t joint;
    size_t depth;
    bool close;
  };
  std::vector<Step> stack;
  for (size_t j = r.joints.size(); j-- > 0;) {
    if (r.joints[j].parent < 0) stack.push_back({j, 0, false});
  }
  while (!stack.empty()) {
    const Step step = stack.back();
    stack.pop_back();
    const BvhJoint& joint = r.joints[step.joint];
    const std::string indent(step.depth, '\t');
    if (step.close) {
      out += indent + "}" + nl;
      continue;
    }
    out += indent +
           (joint.end_site ? std::string("End Site")
                           : (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name) +
           nl;
    out += indent + "{" + nl;
    out += indent + "\tOFFSET";
    for (int a = 0; a < 3; ++a) {
      out += ' ';
      if (joint.offset_text.size() == 3) {
        out += joint.offset_text[static_cast<size_t>(a)];
      } else {
        AppendShortest(&out, joint.offset[a]);
      }
    }
    out += nl;
    if (!joint.end_site) {
      out += indent + "\tCHANNELS " + std::to_string(joint.channels.size());
      for (BvhChannel c : joint.channels) out += std::string(" ") + ChannelName(c);
      out += nl;
    }
    stack.push_back({step.joint, step.depth, true});
    const std::vector<size_t>& kids = children[step.joint];
    for (size_t k = kids.size(); k-- > 0;) stack.push_back({kids[k], step.depth + 1, false});
  }
}

// The text of frame f's row: the root position channels from the root tracks; everything
// else as written.
// How far (mm) any joint can lie from its root: the longest chain of |offset| plus the
// largest |position channels| of the non-root joints in the motion, times the unit.
double SkeletonReachMm(const BvhRecord& r) {
  std::vector<double> reach(r.joints.size(), 0.0);
  double most = 0.0;
  for (size_t j = 0; j < r.joints.size(); ++j) {
    const BvhJoint& joint = r.joints[j];
    if (joint.parent < 0) continue;
    double moved = 0.0;
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      if (static_cast<int>(joint.channels[c]) > 2 || r.motion.rows() == 0) continue;
      moved +=
          r.motion.col(joint.first_channel + static_cast<Eigen::Index>(c)).cwiseAbs().maxCoeff();
    }
    reach[j] = reach[static_cast<size_t>(joint.parent)] + (joint.offset.norm() + moved) * r.unit_mm;
    most = std::max(most, reach[j]);
  }
  return most;
}

// A root track within kMaxCoordinateMm less the skeleton's reach, so that every joint the
// reader computes from the file lies within kMaxCoordinateMm too (ReadTake's bound).
Status CheckRootReach(const Take& take) {
  const BvhRecord& r = *take.bvh;
  const double reach = SkeletonReachMm(r);
  for (const BvhJoint& joint : r.joints) {
    const Track* track = joint.parent < 0 ? take.FindTrack(joint.name) : nullptr;
    if (track == nullptr) continue;
    for (Eigen::Index f = 0; f < track->FrameCount(); ++f) {
      const double far = track->positions_mm.row(f).cwiseAbs().maxCoeff();
      if (!(far + reach > kMaxCoordinateMm)) continue;
      return Status(ErrorCode::kInvalidArgument,
                    "root '" + joint.name + "', frame " + std::to_string(f + 1) + ": coordinate " +
                        internal::NumberText(far) + " mm with the skeleton's reach of " +
                        internal::NumberText(reach) + " mm puts joints beyond +-" +
                        internal::NumberText(kMaxCoordinateMm) + " mm, which no reader accepts");
    }
  }
  return Status::Ok();
}

Result<std::vector<std::string>> MotionRow(const Take& take, int64_t f) {
  const BvhRecord& r = *take.bvh;
  std::vector<std::string> row = r.motion_text[static_cast<size_t>(f)];
  for (size_t j = 0; j < r.joints.size(); ++j) {
    const BvhJoint& joint = r.joints[j];
    if (joint.parent >= 0) continue;
    const Track* track = take.FindTrack(joint.name);
    if (track == nullptr) continue;
    if (!track->IsValid(f)) {
      return Status(ErrorCode::kInvalidArgument, "root '" + joint.name + "' has a gap at frame " +
                                                     std::to_string(f + 1) +
                                                     "; BVH cannot store gaps");
    }
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      const int axis = static_cast<int>(joint.channels[c]);
      if (axis > 2) continue;  // a rotation
      const size_t column = static_cast<size_t>(joint.first_channel) + c;
      const double written = r.motion(f, static_cast<Eigen::Index>(column));
      const double target = track->positions_mm(f, axis);
      if ((joint.offset[axis] + written) * r.unit_mm == target)
        continue;  // unchanged: keep its text
      std::string text;
      AppendShortest(&text, target / r.unit_mm - joint.offset[axis]);
      row[column] = text;
    }
  }
  return row;
}

// The MOTION section: frame count, frame time (the file's text while it gives the same
// rate), then one row per frame.
Status AppendMotion(const Take& take, const std::string& header_nl, std::string* result) {
  const BvhRecord& r = *take.bvh;
  std::string& out = *result;
  const int64_t frames = static_cast<int64_t>(r.motion_text.size());
  const std::string nl = r.motion_crlf ? "\r\n" : "\n";
  out += "MOTION" + header_nl + "Frames: " + std::to_string(frames) + nl + "Frame Time: ";
  const std::optional<double> original = ParseFiniteDouble(r.frame_time_text);
  if (original && RateFromFrameTime(*original) == take.frame_rate_hz) {
    out += r.frame_time_text;
  } else {
    AppendShortest(&out, 1.0 / take.frame_rate_hz);
  }
  out += nl;
  for (int64_t f = 0; f < frames; ++f) {
    const Result<std::vector<std::string>> row = MotionRow(take, f);
    if (!row.ok()) return row.status();
    for (size_t c = 0; c < row->size(); ++c) {
      if (c > 0) out += ' ';
      out += (*row)[c];
    }
    out += nl;
  }
  return Status::Ok();
}

}  // namespace

Result<std::string> FormatBvh(const Take& take) {
  if (!take.bvh) {
    return Status(ErrorCode::kInvalidArgument,
                  "a BVH file needs a skeleton: only takes read from BVH can be written as BVH");
  }
  if (Status s = take.Validate(); !s.ok()) return s;
  // Take::Validate holds the rate to take/limits.h's range, as every reader does. BVH has
  // no place for a first frame: its motion starts at time 0, as the reader gives it.
  if (take.first_frame != 0) {
    return Status(ErrorCode::kInvalidArgument,
                  "the first frame is " + std::to_string(take.first_frame) +
                      "; a BVH file has no first frame (its motion starts at time 0), so only 0 "
                      "can be written");
  }
  const BvhRecord& r = *take.bvh;
  const int64_t frames = static_cast<int64_t>(r.motion_text.size());
  if (take.FrameCount() != frames) {
    return Status(ErrorCode::kInvalidArgument, "the take has " + std::to_string(take.FrameCount()) +
                                                   " frames but its BVH motion " +
                                                   std::to_string(frames));
  }
  if (Status s = CheckWritable(r, frames); !s.ok()) return s;
  if (Status s = CheckRootReach(take); !s.ok()) return s;
  const std::string nl = r.crlf ? "\r\n" : "\n";
  std::string out;
  AppendHierarchy(r, nl, &out);
  if (Status s = AppendMotion(take, nl, &out); !s.ok()) return s;
  return out;
}

Status WriteBvh(const Take& take, const std::string& path) {
  Result<std::string> text = FormatBvh(take);
  if (!text.ok())
    return Status(text.status().code(), path + ": cannot write: " + text.status().message());
  return WriteFileAtomically(path, *text);
}

}  // namespace mocap
