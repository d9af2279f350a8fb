// Colours of the diagnostic pictures: the Okabe–Ito palette, which stays distinguishable
// under the common colour-vision deficiencies, as OpenCV's BGR scalars.
#pragma once

#include <opencv2/core.hpp>

namespace mocap::plot {

inline const cv::Scalar kBlack(0, 0, 0);
inline const cv::Scalar kOrange(0, 159, 230);           // #E69F00
inline const cv::Scalar kSkyBlue(233, 180, 86);         // #56B4E9
inline const cv::Scalar kBluishGreen(115, 158, 0);      // #009E73: the range's start bar
inline const cv::Scalar kYellow(66, 228, 240);          // #F0E442
inline const cv::Scalar kBlue(178, 114, 0);             // #0072B2
inline const cv::Scalar kVermillion(0, 94, 213);        // #D55E00: the range's end bar
inline const cv::Scalar kReddishPurple(167, 121, 204);  // #CC79A7
inline const cv::Scalar kWhite(255, 255, 255);
inline const cv::Scalar kGrey(150, 150, 150);
inline const cv::Scalar kLightGrey(225, 225, 225);

// A colour per series, cycling through the palette (black last, for text).
inline cv::Scalar SeriesColour(int i) {
  static const cv::Scalar colours[] = {kBlue,    kOrange,     kBluishGreen, kReddishPurple,
                                       kSkyBlue, kVermillion, kYellow};
  return colours[static_cast<size_t>(i) % 7];
}

}  // namespace mocap::plot
