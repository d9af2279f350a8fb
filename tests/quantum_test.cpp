// Track::quantum_mm, the step in which a file stored a track's coordinates: |POINT:SCALE|
// in mm for integer C3Ds and 0 for float ones; the step of the printed digits for TRC, CSV
// and Vicon CSV; 0 for BVH. Hand-made files with known steps, and the real files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "capture_data.h"
#include "internal/number_text.h"
#include "mocap/io/bvh.h"
#include "mocap/io/c3d.h"
#include "mocap/io/csv.h"
#include "mocap/io/take_file.h"
#include "mocap/io/trc.h"
#include "mocap/io/vicon_csv.h"

namespace mocap {
namespace {

// The printed step as a reference reads it: the characters one by one.
int ReferenceExponent(const std::string& s) {
  std::string mantissa = s;
  int exponent = 0;
  const size_t e = s.find_first_of("eE");
  if (e != std::string::npos) {
    mantissa = s.substr(0, e);
    exponent = std::stoi(s.substr(e + 1));
  }
  const size_t point = mantissa.find('.');
  if (point == std::string::npos) return exponent;
  std::string decimals = mantissa.substr(point + 1);
  while (!decimals.empty() && decimals.back() == '0') decimals.pop_back();
  return exponent - static_cast<int>(decimals.size());
}

TEST(Quantum, TheEightByteScanAgreesWithAPlainReading) {
  // Every spelling the readers meet: signs, integers, leading and trailing points, padding
  // zeros, exponents of both cases and signs, one to twenty characters.
  std::vector<std::string> numbers = {"0",
                                      "-0",
                                      "120",
                                      "+5",
                                      "12.",
                                      ".5",
                                      "-.5",
                                      "1.500000",
                                      "596.881230",
                                      "-0.000",
                                      "1e-3",
                                      "2.55e-2",
                                      "1.2E+2",
                                      "1.e5",
                                      "7E0",
                                      "-1.25e-07",
                                      "1234567.8",
                                      "0.12345678",
                                      "12345678",
                                      "-1234567",
                                      "98765432.1000",
                                      "1.0000000000001"};
  uint64_t state = 12345;
  auto next = [&] { return state = state * 6364136223846793005ull + 1442695040888963407ull; };
  for (int i = 0; i < 20000; ++i) {
    std::string n = (next() >> 60) % 3 == 0 ? "-" : "";
    const int whole = static_cast<int>((next() >> 59) % 9),
              decimals = static_cast<int>((next() >> 59) % 11);
    for (int k = 0; k < std::max(1, whole); ++k) n += static_cast<char>('0' + (next() >> 60) % 10);
    if (decimals > 0 || (next() >> 63)) n += '.';
    for (int k = 0; k < decimals; ++k)
      n += static_cast<char>('0' + ((next() >> 61) % 2 ? 0 : (next() >> 60) % 10));
    if ((next() >> 60) % 4 == 0)
      n += std::string((next() >> 63) ? "e" : "E") + ((next() >> 63) ? "-" : "+") +
           std::to_string((next() >> 58) % 40);
    numbers.push_back(n);
  }
  for (const std::string& n : numbers) {
    const int expected = ReferenceExponent(n);
    ASSERT_EQ(internal::LastDigitExponent(n), expected) << n;
    ASSERT_EQ(internal::LastDigitExponentSlow(n), expected) << n;
    // Inside a text, where the eight bytes read may start before the number: after a
    // separator, after a line's end, and right after another number's point and digits.
    for (const std::string prefix : {"1.25\t", "\n", "9.87654", "12,\"", "."}) {
      const std::string text = prefix + n;
      ASSERT_EQ(
          internal::LastDigitExponent(std::string_view(text).substr(prefix.size()), text.data()),
          expected)
          << "'" << prefix << "' then " << n;
    }
  }
}

std::string TrcText(const std::string& units, const std::vector<std::string>& rows) {
  std::string text =
      "PathFileType\t4\t(X/Y/Z)\tq.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNu"
      "mFrames\n"
      "100\t100\t" +
      std::to_string(rows.size()) + "\t2\t" + units + "\t100\t1\t" + std::to_string(rows.size()) +
      "\nFrame#\tTime\tA\t\t\tB\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    text += std::to_string(i + 1) + "\t" + std::to_string(i * 0.01) + "\t" + rows[i] + "\n";
  }
  return text;
}

TEST(Quantum, TrcPrintedWithThreeDecimalsInMetresIsOneMillimetre) {
  const Take take =
      ParseTrc(TrcText("m", {"1.234\t0.5\t-0.125\t1e-3\t2.55e-2\t3", "1.235\t0.501\t-0.126\t\t\t"}),
               "q.trc")
          .value()
          .take;
  EXPECT_EQ(take.tracks[0].quantum_mm, 1.0);  // 0.001 m
  // B: "2.55e-2" is 0.01 x 10^-2 = 1e-4 m, the smallest of its steps (1e-3, 1e-4, 1).
  EXPECT_DOUBLE_EQ(take.tracks[1].quantum_mm, 0.1);
  // Zeros that pad the decimals are not digits: six decimals of data rounded to three.
  const Take padded =
      ParseTrc(TrcText("mm", {"1.500000\t2.250000\t3.125000\t1.000\t2.50e+1\t-0.000",
                              "1.501000\t2\t3\t4\t5\t6"}),
               "q.trc")
          .value()
          .take;
  EXPECT_EQ(padded.tracks[0].quantum_mm, 0.001);
  EXPECT_EQ(padded.tracks[1].quantum_mm, 1.0);  // 1.000, 2.5e+1 = 25, -0.000: whole mm
  const Take mm = ParseTrc(TrcText("mm", {"10\t20\t30\t1.5\t2\t3"}), "q.trc").value().take;
  EXPECT_EQ(mm.tracks[0].quantum_mm, 1.0);  // whole millimetres
  EXPECT_EQ(mm.tracks[1].quantum_mm, 0.1);
  // A marker without a single number has no step.
  const Take empty = ParseTrc(TrcText("mm", {"1\t2\t3\t\t\t"}), "q.trc").value().take;
  EXPECT_EQ(empty.tracks[1].quantum_mm, 0.0);
}

TEST(Quantum, CsvStepsFollowTheUnitsRead) {
  const std::string text =
      "frame,time_s,A_x,A_y,A_z,B_x,B_y,B_z\n"
      "0,0,12.34567,1.5,2,100,200,300\n"
      "1,0.01,12.34568,1.5,2,1.2E+2,200,300\n";
  const Take mm = ParseCsv(text, "q.csv").value().take;
  EXPECT_DOUBLE_EQ(mm.tracks[0].quantum_mm, 1e-5);
  EXPECT_EQ(mm.tracks[1].quantum_mm, 1.0);  // "1.2E+2" steps by 10, the integers by 1
  CsvReadOptions cm;
  cm.units = CsvUnits::kCentimetres;
  const Take in_cm = ParseCsv(text, "q.csv", cm).value().take;
  EXPECT_DOUBLE_EQ(in_cm.tracks[0].quantum_mm, 1e-4);
  EXPECT_EQ(in_cm.tracks[1].quantum_mm, 10.0);
  // The other spreadsheet layouts too, and quoted numbers.
  const Take sheet =
      ParseCsv("Time,A_X,A_Y,A_Z\n0,\"0.25\",1,2\n0.01,0.5,1,2\n", "sheet.csv").value().take;
  EXPECT_EQ(sheet.tracks[0].quantum_mm, 0.01);
}

TEST(Quantum, ViconCsvStepIsThatOfItsDigits) {
  const std::string text =
      "Trajectories\n100\n,,S:A,,,S:B,,\nFrame,Sub Frame,X,Y,Z,X,Y,Z\n,,mm,mm,mm,mm,mm,mm\n"
      "1,0,1.12345,2.1,3,10,20,30\n2,0,1.12346,2.1,3,,,\n";
  const Take take = ParseViconCsv(text, "q.csv").value().take;
  EXPECT_DOUBLE_EQ(take.tracks[0].quantum_mm, 1e-5);
  EXPECT_EQ(take.tracks[1].quantum_mm, 1.0);
}

// A C3D of one marker written with the given storage, POINT:SCALE and units.
Take WrittenC3d(double scale, const std::string& units, double unit_to_mm) {
  Take take;
  take.frame_rate_hz = 100.0;
  Track t;
  t.name = "M";
  t.positions_mm.resize(3, 3);
  t.positions_mm << 100, 200, 300, 101, 201, 301, 102, 202, 302;
  take.tracks.push_back(t);
  C3dRecord r;
  r.units = units;
  r.unit_to_mm = unit_to_mm;
  r.point_scale = scale;
  r.float_storage = scale < 0.0;
  r.EnsureGroup("POINT", "");
  r.Set("POINT", C3dParameter::Text(0, "UNITS", {units}, true));
  take.c3d = r;
  return ParseC3d(FormatC3d(take).value(), "q.c3d").value().take;
}

TEST(Quantum, IntegerC3dStepIsTheScaleInMillimetresAndFloatC3dHasNone) {
  const Take integer = WrittenC3d(0.1, "mm", 1.0);
  ASSERT_FALSE(integer.c3d->float_storage);
  EXPECT_EQ(integer.tracks[0].quantum_mm, static_cast<double>(0.1f));  // POINT:SCALE is a float
  const Take floats = WrittenC3d(-0.1, "mm", 1.0);
  ASSERT_TRUE(floats.c3d->float_storage);
  EXPECT_EQ(floats.tracks[0].quantum_mm, 0.0);
  const Take metres = WrittenC3d(0.0005, "m", 1000.0);
  EXPECT_DOUBLE_EQ(metres.tracks[0].quantum_mm, static_cast<double>(0.0005f) * 1000.0);
  // Every sample lies on that step.
  for (int64_t i = 0; i < metres.FrameCount(); ++i) {
    for (int a = 0; a < 3; ++a) {
      const double steps = metres.tracks[0].positions_mm(i, a) / metres.tracks[0].quantum_mm;
      EXPECT_NEAR(steps, std::round(steps), 1e-6);
    }
  }
}

TEST(QuantumRealFiles, EveryReaderGivesAFiniteStepOnWhichTheSamplesLie) {
  MOCAP_NEED_CAPTURE_DATA();
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::CaptureDir())) {
    const std::string path = entry.path().string();
    const TakeFormat format = FormatForPath(path);
    if (format == TakeFormat::kUnknown) continue;
    SCOPED_TRACE(path);
    Result<TakeRead> read = ReadTake(path);
    ASSERT_TRUE(read.ok()) << read.status().ToString();
    const Take& take = read->take;
    ++files;
    // The file's unit in mm, for the digits' step.
    double unit_mm = 1.0;
    if (take.c3d) unit_mm = take.c3d->unit_to_mm;
    if (const std::string u = take.Property("units"); u == "m") unit_mm = 1000.0;
    if (const std::string u = take.Property("units"); u == "cm") unit_mm = 10.0;
    for (const Track& t : take.tracks) {
      ASSERT_TRUE(std::isfinite(t.quantum_mm) && t.quantum_mm >= 0.0)
          << t.name << ": " << t.quantum_mm;
      if (format == TakeFormat::kBvh) {
        EXPECT_EQ(t.quantum_mm, 0.0) << t.name;
        continue;
      }
      if (format == TakeFormat::kC3d) {
        const double expected = take.c3d->float_storage ? 0.0
                                                        : std::abs(take.c3d->point_scale) *
                                                              (t.IsMarker() ? unit_mm : 1.0);
        EXPECT_EQ(t.quantum_mm, expected) << t.name;
        continue;
      }
      // Text: every valid coordinate is a whole number of steps, and the step is the
      // coarsest power of ten that is true of (ten steps are not).
      if (t.ValidCount() == 0) {
        EXPECT_EQ(t.quantum_mm, 0.0) << t.name;
        continue;
      }
      ASSERT_GT(t.quantum_mm, 0.0) << t.name;
      const double digits = std::log10(t.quantum_mm / unit_mm);
      EXPECT_NEAR(digits, std::round(digits), 1e-9) << t.name << ": " << t.quantum_mm;
      bool coarser_fails = false;
      for (int64_t i = 0; i < t.FrameCount(); ++i) {
        if (!t.IsValid(i)) continue;
        for (int a = 0; a < 3; ++a) {
          const double steps = t.positions_mm(i, a) / t.quantum_mm;
          ASSERT_NEAR(steps, std::round(steps), 1e-3 + 1e-12 * std::abs(steps))
              << t.name << " row " << i;
          const double tens = steps / 10.0;
          if (std::abs(tens - std::round(tens)) > 1e-3 + 1e-12 * std::abs(tens))
            coarser_fails = true;
        }
      }
      EXPECT_TRUE(coarser_fails) << t.name << ": every sample is a whole number of "
                                 << 10 * t.quantum_mm << " mm";
    }
  }
  EXPECT_GE(files, 30);
}

}  // namespace
}  // namespace mocap
