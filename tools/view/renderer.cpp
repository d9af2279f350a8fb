#include "renderer.h"

#include "drags.h"
#include "mocap/plot/palette.h"

namespace mocap::view {

const cv::Scalar kPlayheadColour = plot::kReddishPurple;

// The palette without the range bars' green and vermillion, so a bar never hides in its path.
cv::Scalar MarkerColour(size_t k) {
  static const cv::Scalar colours[] = {plot::kBlue, plot::kReddishPurple, plot::kSkyBlue,
                                       plot::kOrange, plot::kYellow};
  return colours[k % 5];
}

Result<RenderedFrame> RenderFrame(const ViewerState& state) {
  if (Status s = state.options.Validate(); !s.ok()) return s;
  const FrameLayout layout = LayoutOf(state.options);
  RenderedFrame out;
  out.image = cv::Mat(state.options.height_px, state.options.width_px, CV_8UC3, plot::kWhite);
  out.camera = state.SceneCamera();
  cv::Mat scene = out.image.rowRange(0, layout.scene_height_px);
  if (Status s = DrawScene(state, out.camera, &scene); !s.ok()) return s;
  cv::Mat strip =
      out.image.rowRange(layout.scene_height_px, layout.scene_height_px + layout.status_height_px);
  DrawStatusLine(state, &strip);
  DrawTimeline(state, &out.image, &out);
  return out;
}

}  // namespace mocap::view
