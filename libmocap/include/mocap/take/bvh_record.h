// What a BVH file carries besides joint positions, kept with the take so that a BVH writer
// can put it back: the skeleton (joints, offsets, channel orders) and every motion value as
// the text it was written in. Pure data: io/bvh.h reads and writes it.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace mocap {

enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

struct BvhJoint {
  std::string name;  // an End Site is named after its parent: "<parent>_End"
  int parent = -1;   // index into BvhRecord::joints, -1 for a root
  bool end_site = false;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // in file units
  std::vector<std::string> offset_text;              // the three OFFSET values as written
  std::vector<BvhChannel> channels;                  // in the file's order
  int first_channel = 0;                             // its first column in a motion row
};

struct BvhRecord {
  std::vector<BvhJoint> joints;  // in file order: parents before children
  int channel_count = 0;
  std::string frame_time_text;  // as written (".0083333")
  double unit_mm = 10.0;        // one file unit in mm, as chosen when reading
  // #frames rows of channel_count values as written; and their values.
  std::vector<std::vector<std::string>> motion_text;
  Eigen::MatrixXd motion;    // #frames by channel_count, file units and degrees
  bool crlf = false;         // the hierarchy's line ending (through the MOTION line)
  bool motion_crlf = false;  // the motion section's (frame count, frame time and rows)
};

}  // namespace mocap
