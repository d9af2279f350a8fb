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

}  // namespace

Status ParseC3dParameters(const uint8_t* bytes, size_t size, size_t file_offset, C3dProcessor proc,
                          const std::string& source, C3dRecord* record,
                          std::vector<std::string>* warnings, size_t* used) {
  auto error = [&](size_t at, const std::string& what) {
    return Status(ErrorCode::kParseError,
                  source + ": " + Hex(file_offset + at) + " (parameter section): " + what);
  };
  size_t p = 0;
  int records = 0;
  *used = 0;
  while (p + 2 <= size) {
    const int8_t name_length = static_cast<int8_t>(bytes[p]);
    const int8_t id = static_cast<int8_t>(bytes[p + 1]);
    if (name_length == 0) break;  // the end of the records
    const size_t n = static_cast<size_t>(name_length < 0 ? -name_length : name_length);
    if (p + 2 + n + 2 > size)
      return error(p, "a record's name runs past the end of the parameter section");
    std::string name(reinterpret_cast<const char*>(bytes + p + 2), n);
    const size_t offset_at = p + 2 + n;
    const int16_t to_next = LoadI16(bytes + offset_at, proc);
    if (to_next < 0) {
      return error(offset_at, "record '" + name + "' points " + std::to_string(to_next) +
                                  " bytes back; the offset to the next record must point forward");
    }
    size_t next = size;  // an offset of 0 marks the last record
    // An offset past the section: taken as the last record when nothing follows its contents
    // (a writer that stored the last offset in the other byte order); otherwise refused.
    const bool runs_past = to_next != 0 && offset_at + static_cast<size_t>(to_next) > size;
    auto past_section = [&](const std::string& why) {
      return error(offset_at,
                   "record '" + name + "' points " + std::to_string(to_next) +
                       " bytes on to its successor, past the parameter section and the start of "
                       "the data (" +
                       Hex(file_offset + size) + ")" + why);
    };
    if (to_next != 0 && !runs_past) next = offset_at + static_cast<size_t>(to_next);
    size_t q = offset_at + 2;
    // A description: its length byte and text, if they fit before the next record (some
    // writers omit the length byte).
    size_t record_end = q;  // the end of the record's contents, after its description
    auto description = [&](size_t at) {
      if (at >= next) return std::string();
      const size_t len = std::min<size_t>(bytes[at], next - at - 1);
      record_end = at + 1 + len;
      return std::string(reinterpret_cast<const char*>(bytes + at + 1), len);
    };
    auto parse_record = [&]() -> Status {
      if (id < 0) {
        C3dGroup g;
        g.id = -id;
        g.name = name;
        g.locked = name_length < 0;
        g.description = description(q);
        record->groups.push_back(std::move(g));
      } else if (id > 0) {
        C3dParameter param;
        param.group_id = id;
        param.name = name;
        param.locked = name_length < 0;
        if (q + 2 > next)
          return error(q, "parameter '" + name + "' ends before its type and dimensions");
        const int8_t type = static_cast<int8_t>(bytes[q]);
        if (type != -1 && type != 1 && type != 2 && type != 4) {
          return error(q, "parameter '" + name + "' has data type " + std::to_string(type) +
                              "; expected -1 (char), 1 (byte), 2 (int16) or 4 (float)");
        }
        param.type = static_cast<C3dParameter::Type>(type);
        const size_t dims = bytes[q + 1];
        q += 2;
        if (q + dims > next) return error(q, "parameter '" + name + "' ends inside its dimensions");
        for (size_t d = 0; d < dims; ++d) param.dimensions.push_back(bytes[q + d]);
        q += dims;
        const size_t element = static_cast<size_t>(type < 0 ? 1 : type);
        // The product of the dimensions, stopped once it exceeds what remains (no overflow).
        size_t data_size = element;
        for (int d : param.dimensions)
          data_size = std::min(data_size * static_cast<size_t>(d), size + 1);
        if (q + data_size > next) {
          return error(q, "parameter '" + name + "' declares " + std::to_string(data_size) +
                              " data bytes but only " + std::to_string(next - q) +
                              " remain before the next record");
        }
        param.data.resize(data_size);
        if (type == C3dParameter::kInt16) {
          for (size_t i = 0; i < data_size; i += 2) {
            const int16_t v = LoadI16(bytes + q + i, proc);
            std::memcpy(&param.data[i], &v, 2);
          }
        } else if (type == C3dParameter::kFloat) {
          for (size_t i = 0; i < data_size; i += 4) {
            const float v = LoadF32(bytes + q + i, proc);
            std::memcpy(&param.data[i], &v, 4);
          }
        } else {
          if (data_size > 0) std::memcpy(param.data.data(), bytes + q, data_size);
        }
        param.description = description(q + data_size);
        record->parameters.push_back(std::move(param));
      }
      return Status::Ok();
    };
    const Status parsed = parse_record();
    if (!parsed.ok()) return runs_past ? past_section("") : parsed;
    ++records;
    if (runs_past) {
      // What follows the record's contents must be the end of the records (a zero name
      // length) or of the section: then the offset alone is wrong.
      if (record_end < size && bytes[record_end] != 0)
        return past_section(", and more records follow it");
      if (warnings != nullptr) {
        warnings->push_back(
            source + ": " + Hex(file_offset + offset_at) + " (parameter section): record '" + name +
            "' points " + std::to_string(to_next) + " bytes on to its successor, past the end of " +
            "the parameter section (" + Hex(file_offset + size) +
            "); nothing follows its contents, so it is taken as the last record");
      }
      *used = std::max(*used, std::min(size, record_end + 1));
      break;
    }
    *used = std::max(*used, to_next == 0 ? std::min(size, q + 1) : next);
    if (to_next == 0) break;
    p = next;
  }
  // Parameters whose group is missing keep their id; say so once.
  size_t orphans = 0;
  for (const C3dParameter& param : record->parameters) {
    const bool known = std::any_of(record->groups.begin(), record->groups.end(),
                                   [&](const C3dGroup& g) { return g.id == param.group_id; });
    orphans += known ? 0 : 1;
  }
  if (orphans > 0 && warnings != nullptr) {
    warnings->push_back(source + ": " + std::to_string(orphans) + " parameters belong to no group");
  }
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
