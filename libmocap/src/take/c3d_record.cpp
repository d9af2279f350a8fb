#include "mocap/take/c3d_record.h"

#include <algorithm>
#include <cstring>

namespace mocap {

size_t C3dParameter::ElementCount() const {
  size_t n = 1;
  for (int d : dimensions) n *= static_cast<size_t>(d);
  return n;
}

std::vector<double> C3dParameter::Numbers() const {
  std::vector<double> out;
  const size_t n = ElementCount();
  if (type == kChar || data.size() < n * static_cast<size_t>(type)) return out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    if (type == kByte) {
      out.push_back(static_cast<double>(static_cast<int8_t>(data[i])));
    } else if (type == kInt16) {
      int16_t v;
      std::memcpy(&v, &data[2 * i], 2);
      out.push_back(v);
    } else {
      float v;
      std::memcpy(&v, &data[4 * i], 4);
      out.push_back(v);
    }
  }
  return out;
}

std::vector<std::string> C3dParameter::Strings() const {
  std::vector<std::string> out;
  if (type != kChar) return out;
  const size_t width = dimensions.empty() ? data.size() : static_cast<size_t>(dimensions[0]);
  if (width == 0) return out;
  const size_t count = dimensions.size() <= 1 ? 1 : ElementCount() / width;
  for (size_t i = 0; i < count && (i + 1) * width <= data.size(); ++i) {
    std::string s(reinterpret_cast<const char*>(&data[i * width]), width);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
    out.push_back(s);
  }
  return out;
}

C3dParameter C3dParameter::Int16s(int group_id, std::string name, const std::vector<int>& values,
                                  bool scalar) {
  C3dParameter p;
  p.group_id = group_id;
  p.name = std::move(name);
  p.type = kInt16;
  if (!(scalar && values.size() == 1)) p.dimensions = {static_cast<int>(values.size())};
  p.data.resize(values.size() * 2);
  for (size_t i = 0; i < values.size(); ++i) {
    const int16_t v = static_cast<int16_t>(static_cast<uint16_t>(values[i]));
    std::memcpy(&p.data[2 * i], &v, 2);
  }
  return p;
}

C3dParameter C3dParameter::Floats(int group_id, std::string name, const std::vector<float>& values,
                                  bool scalar) {
  C3dParameter p;
  p.group_id = group_id;
  p.name = std::move(name);
  p.type = kFloat;
  if (!(scalar && values.size() == 1)) p.dimensions = {static_cast<int>(values.size())};
  p.data.resize(values.size() * 4);
  if (!values.empty()) std::memcpy(p.data.data(), values.data(), p.data.size());
  return p;
}

C3dParameter C3dParameter::Text(int group_id, std::string name,
                                const std::vector<std::string>& values, bool scalar) {
  C3dParameter p;
  p.group_id = group_id;
  p.name = std::move(name);
  p.type = kChar;
  size_t width = 0;
  for (const std::string& v : values) width = std::max(width, v.size());
  if (scalar && values.size() == 1) {
    p.dimensions = {static_cast<int>(width)};
  } else {
    p.dimensions = {static_cast<int>(width), static_cast<int>(values.size())};
  }
  p.data.assign(width * values.size(), ' ');
  for (size_t i = 0; i < values.size(); ++i) {
    if (!values[i].empty()) std::memcpy(&p.data[i * width], values[i].data(), values[i].size());
  }
  return p;
}

const C3dGroup* C3dRecord::FindGroup(const std::string& name) const {
  for (const C3dGroup& g : groups) {
    if (g.name == name) return &g;
  }
  return nullptr;
}

const C3dParameter* C3dRecord::Find(const std::string& group, const std::string& name) const {
  const C3dGroup* g = FindGroup(group);
  if (g == nullptr) return nullptr;
  for (const C3dParameter& p : parameters) {
    if (p.group_id == g->id && p.name == name) return &p;
  }
  return nullptr;
}

C3dParameter* C3dRecord::Find(const std::string& group, const std::string& name) {
  return const_cast<C3dParameter*>(static_cast<const C3dRecord*>(this)->Find(group, name));
}

int C3dRecord::EnsureGroup(const std::string& name, const std::string& description) {
  if (const C3dGroup* g = FindGroup(name)) return g->id;
  // The lowest id not in use: group ids are stored as one signed byte, -1 to -127.
  for (int id = 1; id <= 127; ++id) {
    const bool used =
        std::any_of(groups.begin(), groups.end(), [&](const C3dGroup& g) { return g.id == id; });
    if (!used) {
      groups.push_back(C3dGroup{id, name, description, false});
      return id;
    }
  }
  return 0;
}

bool C3dRecord::Set(const std::string& group, C3dParameter parameter) {
  parameter.group_id = EnsureGroup(group, "");
  if (parameter.group_id == 0) return false;
  if (C3dParameter* existing = Find(group, parameter.name)) {
    parameter.description =
        parameter.description.empty() ? existing->description : parameter.description;
    parameter.locked = existing->locked;
    *existing = std::move(parameter);
  } else {
    parameters.push_back(std::move(parameter));
  }
  return true;
}

void C3dRecord::Remove(const std::string& group, const std::string& name) {
  const C3dGroup* g = FindGroup(group);
  if (g == nullptr) return;
  const int id = g->id;
  parameters.erase(
      std::remove_if(parameters.begin(), parameters.end(),
                     [&](const C3dParameter& p) { return p.group_id == id && p.name == name; }),
      parameters.end());
}

std::vector<std::string> C3dRecord::AnalogLabels() const {
  std::vector<std::string> labels;
  for (const char* name : {"LABELS", "LABELS2", "LABELS3", "LABELS4"}) {
    if (const C3dParameter* p = Find("ANALOG", name)) {
      for (std::string& s : p->Strings()) labels.push_back(std::move(s));
    }
  }
  labels.resize(static_cast<size_t>(analog.cols()));
  return labels;
}

Eigen::MatrixXd C3dRecord::CalibratedAnalog() const {
  Eigen::MatrixXd out = analog;
  double general = 1.0;
  if (const C3dParameter* p = Find("ANALOG", "GEN_SCALE")) {
    const std::vector<double> v = p->Numbers();
    if (!v.empty()) general = v[0];
  }
  std::vector<double> scale, offset;
  if (const C3dParameter* p = Find("ANALOG", "SCALE")) scale = p->Numbers();
  if (const C3dParameter* p = Find("ANALOG", "OFFSET")) offset = p->Numbers();
  for (Eigen::Index c = 0; c < out.cols(); ++c) {
    const size_t i = static_cast<size_t>(c);
    const double o = i < offset.size() ? offset[i] : 0.0;
    const double k = (i < scale.size() ? scale[i] : 1.0) * general;
    out.col(c) = (out.col(c).array() - o) * k;
  }
  return out;
}

}  // namespace mocap
