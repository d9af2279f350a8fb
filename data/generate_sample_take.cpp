// Generates the bundled synthetic take, deterministically (seeded; no std:: distributions,
// whose output differs between standard libraries):
//   sample_take.csv          what a capture system would deliver: 10 s at 120 Hz, five
//                            markers, Gaussian jitter (sigma 0.5 mm per axis), occlusion
//                            gaps and single-frame spikes;
//   sample_take_truth.csv    the same motion without jitter, gaps or spikes;
//   sample_take_defects.csv  marker,kind,first_frame,last_frame for every gap and spike.
// Markers: LASI and RASI ride a walking pelvis (1.3 m/s meandering path, 25 mm vertical bob
// at 1.8 Hz, 20 mm sway at 0.9 Hz) 240 mm apart, a rigid pair; RHAND reaches, stops for two
// seconds and moves on; TOOL saws back and forth along one line (turnarounds every 1 s);
// FLOOR is a static reference marker.
//
// Usage: generate_sample_take OUTPUT_DIR   (the committed files come from `data/`)
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "mocap/io/atomic_file.h"
#include "mocap/io/csv.h"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRateHz = 120.0;
constexpr int kFrames = 1200;
constexpr double kNoiseMm = 0.5;
constexpr uint64_t kSeed = 20261213;

// splitmix64: a small, fully specified generator.
struct Random {
  uint64_t state;
  uint64_t Next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double Uniform() { return (static_cast<double>(Next() >> 11) + 0.5) * 0x1.0p-53; }  // (0, 1)
  double Gaussian() {  // Box–Muller
    const double r = std::sqrt(-2.0 * std::log(Uniform()));
    return r * std::cos(2.0 * kPi * Uniform());
  }
};

struct Vec {
  double x, y, z;
};

// Smooth 0 -> 1 over [0, 1] with zero velocity and acceleration at both ends.
double SmoothStep(double a) {
  a = std::fmin(std::fmax(a, 0.0), 1.0);
  return a * a * a * (10.0 - 15.0 * a + 6.0 * a * a);
}

// The pelvis centre and its heading (radians) at time t.
Vec Pelvis(double t, double* heading) {
  const double meander = 2.0 * kPi / 8.0;  // one slow S-bend every 8 s
  const double y_base = 400.0 * std::sin(meander * t);
  const double dy = 400.0 * meander * std::cos(meander * t);
  *heading = std::atan2(dy, 1300.0);
  return {1300.0 * t, y_base + 20.0 * std::sin(2.0 * kPi * 0.9 * t),
          950.0 + 25.0 * std::sin(2.0 * kPi * 1.8 * t)};
}

Vec Truth(const std::string& marker, double t) {
  if (marker == "LASI" || marker == "RASI") {
    double heading = 0.0;
    const Vec c = Pelvis(t, &heading);
    const double side = marker == "LASI" ? 120.0 : -120.0;
    return {c.x - side * std::sin(heading), c.y + side * std::cos(heading), c.z};
  }
  if (marker == "RHAND") {
    // Along a rising arc of radius 300 mm: 0-3 s first reach, 3-5 s still, 5-10 s onwards.
    const double phase = 0.9 * SmoothStep(t / 3.0) + 1.6 * SmoothStep((t - 5.0) / 5.0);
    return {400.0 + 300.0 * std::cos(phase), 200.0 + 300.0 * std::sin(phase),
            1100.0 + 60.0 * phase};
  }
  if (marker == "TOOL") {
    // 250 mm amplitude along the unit direction (2, 1, 0.5)/|.|, turning every second.
    const double n = std::sqrt(4.0 + 1.0 + 0.25);
    const double a = 250.0 * std::sin(2.0 * kPi * 0.5 * t);
    return {-300.0 + a * 2.0 / n, 500.0 + a * 1.0 / n, 800.0 + a * 0.5 / n};
  }
  return {-500.0, -400.0, 12.0};  // FLOOR
}

struct Defect {
  const char* marker;
  const char* kind;  // "gap" or "spike"
  int first, last;   // frames, inclusive
};

// Gaps of 0.1 to 0.75 s (one longer than the default 0.5 s bridge, one across a TOOL
// turnaround at frame 180, one at the start of a track) and spikes of 40 to 80 mm.
const std::vector<Defect> kDefects = {
    {"LASI", "gap", 300, 311},     {"RASI", "gap", 620, 655},   {"RHAND", "gap", 0, 5},
    {"RHAND", "gap", 480, 569},    {"TOOL", "gap", 172, 189},   {"FLOOR", "gap", 900, 905},
    {"LASI", "spike", 450, 450},   {"RASI", "spike", 800, 800}, {"RHAND", "spike", 150, 150},
    {"TOOL", "spike", 1000, 1000},
};

double Round(double v) { return std::round(v * 1e4) / 1e4; }  // 0.1 µm: compact, stable text

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const std::vector<std::string> names = {"LASI", "RASI", "RHAND", "TOOL", "FLOOR"};
  Random random{kSeed};

  mocap::Take truth, noisy;
  truth.frame_rate_hz = noisy.frame_rate_hz = kRateHz;
  truth.properties = {
      {"description", "mocap sample take, ground truth (data/generate_sample_take.cpp)"}};
  noisy.properties = {{"description", "mocap sample take (data/generate_sample_take.cpp)"},
                      {"noise_sigma_mm", "0.5"}};
  for (const std::string& name : names) {
    mocap::Track t, n;
    t.name = n.name = name;
    t.positions_mm.resize(kFrames, 3);
    n.positions_mm.resize(kFrames, 3);
    for (int i = 0; i < kFrames; ++i) {
      const Vec p = Truth(name, i / kRateHz);
      t.positions_mm.row(i) << Round(p.x), Round(p.y), Round(p.z);
      n.positions_mm.row(i) << Round(p.x + kNoiseMm * random.Gaussian()),
          Round(p.y + kNoiseMm * random.Gaussian()), Round(p.z + kNoiseMm * random.Gaussian());
    }
    truth.tracks.push_back(std::move(t));
    noisy.tracks.push_back(std::move(n));
  }
  std::string defects = "marker,kind,first_frame,last_frame\n";
  for (const Defect& d : kDefects) {
    mocap::Track* track = nullptr;
    for (mocap::Track& t : noisy.tracks) {
      if (t.name == d.marker) track = &t;
    }
    for (int f = d.first; f <= d.last; ++f) {
      if (std::string(d.kind) == "gap") {
        track->positions_mm.row(f).setConstant(std::nan(""));
      } else {
        // A spike of 40-80 mm in a random direction.
        Vec dir{random.Gaussian(), random.Gaussian(), random.Gaussian()};
        const double norm = std::sqrt(dir.x * dir.x + dir.y * dir.y + dir.z * dir.z);
        const double size = 40.0 + 40.0 * random.Uniform();
        track->positions_mm(f, 0) = Round(track->positions_mm(f, 0) + size * dir.x / norm);
        track->positions_mm(f, 1) = Round(track->positions_mm(f, 1) + size * dir.y / norm);
        track->positions_mm(f, 2) = Round(track->positions_mm(f, 2) + size * dir.z / norm);
      }
    }
    defects += std::string(d.marker) + "," + d.kind + "," + std::to_string(d.first) + "," +
               std::to_string(d.last) + "\n";
  }
  for (const auto& [take, file] :
       {std::pair{&noisy, "sample_take.csv"}, std::pair{&truth, "sample_take_truth.csv"}}) {
    const mocap::Status s = mocap::WriteCsv(*take, dir + "/" + file);
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.ToString().c_str());
      return 1;
    }
  }
  const mocap::Status s = mocap::WriteFileAtomically(dir + "/sample_take_defects.csv", defects);
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.ToString().c_str());
    return 1;
  }
  return 0;
}
