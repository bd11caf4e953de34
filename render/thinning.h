#pragma once
// Thinning of dense data to the pixel grid before it becomes triangles. llvmpipe's cost grows
// with the number of triangles far more than with the pixels they cover, and a 1200 px figure
// cannot show more than a few points per pixel column; these functions drop what cannot show.

#include <vector>

#include "render/geometry.h"

namespace subfdc::render {

/// Of every run of consecutive points that fall in one pixel column (equal floor(x)), keeps the
/// first, the last and the ones with the smallest and the largest y, in their original order
/// (one to four points per run; ties keep the earliest). Every column keeps the minimum and the
/// maximum of its points, and the segments between columns are the original ones, so the thinned
/// polyline spans the same y range in every column and covers the same columns. Any order of x
/// is accepted (a run ends where the column changes); sorted x gives at most four points per
/// column. Sizes: n points in, at most n out.
std::vector<Vec2> ThinToPixelColumns(const std::vector<Vec2>& points);

/// Douglas-Peucker simplification (Boost.Geometry's `simplify`): drops points while every
/// dropped point stays within `tolerance_px` of the segment that replaces it; the first and last
/// points stay. A quarter pixel is below what 4x multisampling resolves, so a smooth curve keeps
/// its look with a few segments per hundred pixels. Throws RenderError if `tolerance_px` is
/// negative or not finite.
std::vector<Vec2> SimplifyPolyline(const std::vector<Vec2>& points, double tolerance_px);

/// ThinToPixelColumns then SimplifyPolyline at a quarter pixel: what the figures do with every
/// data polyline.
std::vector<Vec2> ThinForDrawing(const std::vector<Vec2>& points);

/// Markers drawn at pixel centres: each point moves to the centre of its pixel (floor + 0.5), and
/// of the points sharing a pixel only the first is kept (order kept). Identical opaque markers
/// drawn at the same position leave the same pixels as one, so drawing the result equals drawing
/// every snapped point. Sizes: n points in, at most n out.
std::vector<Vec2> OnePerPixel(const std::vector<Vec2>& points);

}  // namespace subfdc::render
