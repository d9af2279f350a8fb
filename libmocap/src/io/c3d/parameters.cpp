#include "parameters.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "byte_order.h"

namespace mocap::internal {
namespace {

std::string Hex(size_t offset) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "byte %zu", offset);
  return buffer;
}

// The bytes of a parameter section and where they are, for messages.
struct ParameterSection {
  const uint8_t* bytes;
  size_t size;
  size_t file_offset;
  C3dProcessor proc;
  const std::string& source;

  Status Error(size_t at, const std::string& what) const {
    return Status(ErrorCode::kParseError,
                  source + ": " + Hex(file_offset + at) + " (parameter section): " + what);
  }
};

// A record's first bytes: its name, its id and the offset to the next record.
struct RecordHeader {
  int8_t name_length = 0;  // negative for a locked record
  int8_t id = 0;           // negative for a group, positive for a parameter of group id
  std::string name;
  size_t offset_at = 0;  // where the offset to the next record is
  int16_t to_next = 0;
  // An offset past the section: taken as the last record when nothing follows its contents
  // (a writer that stored the last offset in the other byte order); otherwise refused.
  bool runs_past = false;
  size_t next = 0;  // where the next record starts; the section's end for the last one
};

// How far the reading of a record's contents went.
struct RecordContents {
  size_t q;    // past the offset; for a parameter, past its type and dimensions
  size_t end;  // the end of the record's contents, after its description
};

// The record at `p`, whose name length is not 0.
Status ReadRecordHeader(const ParameterSection& s, size_t p, RecordHeader* h) {
  h->name_length = static_cast<int8_t>(s.bytes[p]);
  h->id = static_cast<int8_t>(s.bytes[p + 1]);
  const size_t n = static_cast<size_t>(h->name_length < 0 ? -h->name_length : h->name_length);
  if (p + 2 + n + 2 > s.size)
    return s.Error(p, "a record's name runs past the end of the parameter section");
  h->name = std::string(reinterpret_cast<const char*>(s.bytes + p + 2), n);
  h->offset_at = p + 2 + n;
  h->to_next = LoadI16(s.bytes + h->offset_at, s.proc);
  if (h->to_next < 0) {
    return s.Error(h->offset_at,
                   "record '" + h->name + "' points " + std::to_string(h->to_next) +
                       " bytes back; the offset to the next record must point forward");
  }
  h->next = s.size;  // an offset of 0 marks the last record
  h->runs_past = h->to_next != 0 && h->offset_at + static_cast<size_t>(h->to_next) > s.size;
  if (h->to_next != 0 && !h->runs_past) h->next = h->offset_at + static_cast<size_t>(h->to_next);
  return Status::Ok();
}

Status PastSection(const ParameterSection& s, const RecordHeader& h, const std::string& why) {
  return s.Error(h.offset_at,
                 "record '" + h.name + "' points " + std::to_string(h.to_next) +
                     " bytes on to its successor, past the parameter section and the start of "
                     "the data (" +
                     Hex(s.file_offset + s.size) + ")" + why);
}

// A description: its length byte and text, if they fit before the next record (some
// writers omit the length byte). `*end` becomes the end of the record's contents.
std::string Description(const ParameterSection& s, size_t at, size_t next, size_t* end) {
  if (at >= next) return std::string();
  const size_t len = std::min<size_t>(s.bytes[at], next - at - 1);
  *end = at + 1 + len;
  return std::string(reinterpret_cast<const char*>(s.bytes + at + 1), len);
}

// The `data_size` bytes at `q`, numbers converted from the processor's format.
void DecodeParameterData(const ParameterSection& s, size_t q, size_t data_size,
                         C3dParameter* param) {
  param->data.resize(data_size);
  if (param->type == C3dParameter::kInt16) {
    for (size_t i = 0; i < data_size; i += 2) {
      const int16_t v = LoadI16(s.bytes + q + i, s.proc);
      std::memcpy(&param->data[i], &v, 2);
    }
  } else if (param->type == C3dParameter::kFloat) {
    for (size_t i = 0; i < data_size; i += 4) {
      const float v = LoadF32(s.bytes + q + i, s.proc);
      std::memcpy(&param->data[i], &v, 4);
    }
  } else {
    if (data_size > 0) std::memcpy(param->data.data(), s.bytes + q, data_size);
  }
}

// A parameter's type, dimensions, data and description.
Status ParseParameter(const ParameterSection& s, const RecordHeader& h, C3dRecord* record,
                      RecordContents* c) {
  const std::string& name = h.name;
  const size_t next = h.next;
  size_t& q = c->q;
  C3dParameter param;
  param.group_id = h.id;
  param.name = name;
  param.locked = h.name_length < 0;
  if (q + 2 > next)
    return s.Error(q, "parameter '" + name + "' ends before its type and dimensions");
  const int8_t type = static_cast<int8_t>(s.bytes[q]);
  if (type != -1 && type != 1 && type != 2 && type != 4) {
    return s.Error(q, "parameter '" + name + "' has data type " + std::to_string(type) +
                          "; expected -1 (char), 1 (byte), 2 (int16) or 4 (float)");
  }
  param.type = static_cast<C3dParameter::Type>(type);
  const size_t dims = s.bytes[q + 1];
  q += 2;
  if (q + dims > next) return s.Error(q, "parameter '" + name + "' ends inside its dimensions");
  for (size_t d = 0; d < dims; ++d) param.dimensions.push_back(s.bytes[q + d]);
  q += dims;
  const size_t element = static_cast<size_t>(type < 0 ? 1 : type);
  // The product of the dimensions, stopped once it exceeds what remains (no overflow).
  size_t data_size = element;
  for (int d : param.dimensions)
    data_size = std::min(data_size * static_cast<size_t>(d), s.size + 1);
  if (q + data_size > next) {
    return s.Error(q, "parameter '" + name + "' declares " + std::to_string(data_size) +
                          " data bytes but only " + std::to_string(next - q) +
                          " remain before the next record");
  }
  DecodeParameterData(s, q, data_size, &param);
  param.description = Description(s, q + data_size, next, &c->end);
  record->parameters.push_back(std::move(param));
  return Status::Ok();
}

// A group, or a parameter (a record with id 0 is skipped).
Status ParseRecord(const ParameterSection& s, const RecordHeader& h, C3dRecord* record,
                   RecordContents* c) {
  if (h.id < 0) {
    C3dGroup g;
    g.id = -h.id;
    g.name = h.name;
    g.locked = h.name_length < 0;
    g.description = Description(s, c->q, h.next, &c->end);
    record->groups.push_back(std::move(g));
  } else if (h.id > 0) {
    return ParseParameter(s, h, record, c);
  }
  return Status::Ok();
}

// Parameters whose group is missing keep their id; say so once.
void WarnOfOrphans(const C3dRecord& record, const std::string& source,
                   std::vector<std::string>* warnings) {
  size_t orphans = 0;
  for (const C3dParameter& param : record.parameters) {
    const bool known = std::any_of(record.groups.begin(), record.groups.end(),
                                   [&](const C3dGroup& g) { return g.id == param.group_id; });
    orphans += known ? 0 : 1;
  }
  if (orphans > 0 && warnings != nullptr) {
    warnings->push_back(source + ": " + std::to_string(orphans) + " parameters belong to no group");
  }
}

}  // namespace

Status ParseC3dParameters(const uint8_t* bytes, size_t size, size_t file_offset, C3dProcessor proc,
                          const std::string& source, C3dRecord* record,
                          std::vector<std::string>* warnings, size_t* used) {
  const ParameterSection s{bytes, size, file_offset, proc, source};
  size_t p = 0;
  *used = 0;
  while (p + 2 <= size) {
    if (bytes[p] == 0) break;  // the end of the records
    RecordHeader h;
    if (Status read = ReadRecordHeader(s, p, &h); !read.ok()) return read;
    RecordContents c{h.offset_at + 2, h.offset_at + 2};
    const Status parsed = ParseRecord(s, h, record, &c);
    if (!parsed.ok()) return h.runs_past ? PastSection(s, h, "") : parsed;
    if (h.runs_past) {
      // What follows the record's contents must be the end of the records (a zero name
      // length) or of the section: then the offset alone is wrong.
      if (c.end < size && bytes[c.end] != 0)
        return PastSection(s, h, ", and more records follow it");
      if (warnings != nullptr) {
        warnings->push_back(source + ": " + Hex(file_offset + h.offset_at) +
                            " (parameter section): record '" + h.name + "' points " +
                            std::to_string(h.to_next) +
                            " bytes on to its successor, past the end of " +
                            "the parameter section (" + Hex(file_offset + size) +
                            "); nothing follows its contents, so it is taken as the last record");
      }
      *used = std::max(*used, std::min(size, c.end + 1));
      break;
    }
    *used = std::max(*used, h.to_next == 0 ? std::min(size, c.q + 1) : h.next);
    if (h.to_next == 0) break;
    p = h.next;
  }
  WarnOfOrphans(*record, source, warnings);
  return Status::Ok();
}

Status SerializeC3dParameters(const C3dRecord& record, C3dProcessor proc,
                              std::vector<uint8_t>* result) {
  std::vector<uint8_t>& out = *result;
  out.clear();
  std::string too_long;
  auto put_record = [&](const std::string& name, bool locked, int8_t id,
                        const std::vector<uint8_t>& body) {
    if (body.size() + 2 > 32767) too_long = name;
    const size_t n = std::min<size_t>(name.size(), 127);
    out.push_back(static_cast<uint8_t>(locked ? -static_cast<int>(n) : static_cast<int>(n)));
    out.push_back(static_cast<uint8_t>(id));
    out.insert(out.end(), name.begin(), name.begin() + static_cast<long>(n));
    uint8_t offset[2];
    StoreI16(offset, static_cast<int16_t>(body.size() + 2), proc);
    out.insert(out.end(), offset, offset + 2);
    out.insert(out.end(), body.begin(), body.end());
  };
  auto put_description = [](std::vector<uint8_t>* body, const std::string& d) {
    const size_t n = std::min<size_t>(d.size(), 255);
    body->push_back(static_cast<uint8_t>(n));
    body->insert(body->end(), d.begin(), d.begin() + static_cast<long>(n));
  };
  for (const C3dGroup& g : record.groups) {
    std::vector<uint8_t> body;
    put_description(&body, g.description);
    put_record(g.name, g.locked, static_cast<int8_t>(-g.id), body);
    for (const C3dParameter& p : record.parameters) {
      if (p.group_id != g.id) continue;
      std::vector<uint8_t> pb;
      pb.push_back(static_cast<uint8_t>(p.type));
      pb.push_back(static_cast<uint8_t>(p.dimensions.size()));
      for (int d : p.dimensions) pb.push_back(static_cast<uint8_t>(d));
      const size_t start = pb.size();
      pb.resize(start + p.data.size());
      if (p.type == C3dParameter::kInt16) {
        for (size_t i = 0; i + 1 < p.data.size(); i += 2) {
          int16_t v;
          std::memcpy(&v, &p.data[i], 2);
          StoreI16(&pb[start + i], v, proc);
        }
      } else if (p.type == C3dParameter::kFloat) {
        for (size_t i = 0; i + 3 < p.data.size(); i += 4) {
          float v;
          std::memcpy(&v, &p.data[i], 4);
          StoreF32(&pb[start + i], v, proc);
        }
      } else {
        if (!p.data.empty()) std::memcpy(&pb[start], p.data.data(), p.data.size());
      }
      put_description(&pb, p.description);
      put_record(p.name, p.locked, static_cast<int8_t>(p.group_id), pb);
    }
  }
  // Terminator: a zero name length and a zero group id.
  out.push_back(0);
  out.push_back(0);
  if (!too_long.empty()) {
    return {
        ErrorCode::kInvalidArgument,
        "parameter record '" + too_long + "' is longer than the 32767 bytes a C3D record can span"};
  }
  return Status::Ok();
}

}  // namespace mocap::internal
