// The angle-error debug view's numbers (DebugView::AngleError): its AOV summarized as `wrinkle
// bench` summarizes a method's normal error (image/normal_error.h).
#pragma once

#include "image/image_data.h"
#include "image/normal_error.h"

namespace wrinkle {

/// The angle-error view's normal AOV (RGBA32F: degrees in x, alpha = coverage) through angleStats()
/// over the covered pixels (alpha >= 0.5) whose column lies in [x0, x1) (all of them by default).
/// A NaN angle where covered counts as 180, the worst, as normalAngles() counts a normal without a
/// direction.
AngleStats angleErrorStats(const ImageData& debugAov, int x0 = 0, int x1 = -1);

}  // namespace wrinkle
