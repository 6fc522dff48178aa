/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * What the tests of pictures share (the tools' -png output, screenshots of pcl_viewer):
 * a PNG's pixels, its size, its number of colours and how much of it differs from a
 * white or a black background (8-bit RGB, RGBA or grey); whether a program is on the
 * PATH.
 */
#pragma once

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <array>
#include <cstddef>
#include <cstdlib>
#include <functional>
#include <set>
#include <string>
#include <vector>

namespace render_test {
struct PngFacts {
  int width = 0, height = 0;
  std::size_t colours = 0;
  /** The share of the pixels that are not (nearly) white, and not black. */
  double non_white_share = 0.0, non_black_share = 0.0;
};

/** Whether \a program is found on the PATH. */
inline bool
hasProgram (const std::string& program)
{
  return (std::system (("command -v " + program + " > /dev/null 2>&1").c_str()) == 0);
}

/** A PNG's pixels, row 0 the top one. */
struct Picture {
  int width = 0, height = 0;
  std::vector<std::array<int, 3>> pixels; ///< row by row from the top

  const std::array<int, 3>&
  at (int x, int y) const
  {
    return pixels[static_cast<std::size_t> (y) * width + x];
  }

  static bool
  white (const std::array<int, 3>& p)
  {
    return p[0] >= 250 && p[1] >= 250 && p[2] >= 250;
  }

  /** The share of the non-white pixels with columns in [left, right) that \a is holds
   * for. */
  double
  share (const std::function<bool (const std::array<int, 3>&)>& is,
         int left = 0,
         int right = -1) const
  {
    right = right < 0 ? width : right;
    std::size_t drawn = 0, hits = 0;
    for (int y = 0; y < height; ++y)
      for (int x = left; x < right; ++x)
        if (!white (at (x, y))) {
          ++drawn;
          hits += is (at (x, y)) ? 1 : 0;
        }
    return drawn > 0 ? static_cast<double> (hits) / drawn : 0.0;
  }

  /** The mean column and row (from the top) of the pixels that \a is holds for, and
   * their count. */
  std::array<double, 3>
  centroid (const std::function<bool (const std::array<int, 3>&)>& is) const
  {
    std::array<double, 3> sum{0.0, 0.0, 0.0};
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        if (is (at (x, y)))
          sum = {sum[0] + x, sum[1] + y, sum[2] + 1.0};
    if (sum[2] > 0.0)
      sum = {sum[0] / sum[2], sum[1] / sum[2], sum[2]};
    return sum;
  }
};

/** The pixels of the PNG \a path (8-bit RGB, RGBA or grey: ImageMagick writes a grey
 * screenshot as one); empty when it cannot be read. */
inline Picture
readPicture (const std::string& path)
{
  Picture picture;
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile (path.c_str()))
    return (picture);
  reader->SetFileName (path.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions (dims);
  const int components = image->GetNumberOfScalarComponents();
  if (components < 1)
    return (picture);
  const int green = components >= 3 ? 1 : 0, blue = components >= 3 ? 2 : 0;
  picture.width = dims[0];
  picture.height = dims[1];
  picture.pixels.resize (static_cast<std::size_t> (dims[0]) * dims[1]);
  const auto* pixel = static_cast<const unsigned char*> (image->GetScalarPointer());
  for (int y = 0; y < dims[1]; ++y) // VTK's row 0 is the bottom one
    for (int x = 0; x < dims[0]; ++x, pixel += components)
      picture.pixels[static_cast<std::size_t> (dims[1] - 1 - y) * dims[0] + x] = {
          pixel[0], pixel[green], pixel[blue]};
  return (picture);
}

/** The facts of the PNG \a path; all zero when it cannot be read. */
inline PngFacts
readPng (const std::string& path)
{
  PngFacts facts;
  const Picture picture = readPicture (path);
  facts.width = picture.width;
  facts.height = picture.height;
  std::set<unsigned> colours;
  std::size_t non_white = 0, non_black = 0;
  for (const auto& [r, g, b] : picture.pixels) {
    colours.insert ((static_cast<unsigned> (r) << 16) |
                    (static_cast<unsigned> (g) << 8) | static_cast<unsigned> (b));
    non_white += (r < 250 || g < 250 || b < 250) ? 1 : 0;
    non_black += (r > 0 || g > 0 || b > 0) ? 1 : 0;
  }
  const std::size_t n = picture.pixels.size();
  facts.colours = colours.size();
  facts.non_white_share = n > 0 ? static_cast<double> (non_white) / n : 0.0;
  facts.non_black_share = n > 0 ? static_cast<double> (non_black) / n : 0.0;
  return (facts);
}
} // namespace render_test
