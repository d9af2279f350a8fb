// Everything in the mocap library, for programs that want it all at once.
#pragma once

#include "mocap/curve/arc_length.h"
#include "mocap/curve/bezier.h"
#include "mocap/curve/piecewise_bezier.h"
#include "mocap/fit/interpolate.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/csv.h"
#include "mocap/io/take_file.h"
#include "mocap/motion/motion.h"
#include "mocap/motion/motion_graph.h"
#include "mocap/motion/motion_path.h"
#include "mocap/motion/resample.h"
#include "mocap/status.h"
#include "mocap/take/resample_linear.h"
#include "mocap/take/take.h"
