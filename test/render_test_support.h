/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * What the tests of pictures share (the tools' -png output, screenshots of pcl_viewer):
 * a PNG's size, its number of colours and how much of it differs from a white or a
 * black background (8-bit RGB, RGBA or grey); whether a program is on the PATH.
 */
#pragma once

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <cstddef>
#include <cstdlib>
#include <set>
#include <string>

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

/** The facts of the PNG \a path; all zero when it cannot be read. */
inline PngFacts
readPng (const std::string& path)
{
  PngFacts facts;
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile (path.c_str()))
    return (facts);
  reader->SetFileName (path.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions (dims);
  facts.width = dims[0];
  facts.height = dims[1];
  const int components = image->GetNumberOfScalarComponents();
  std::set<unsigned> colours;
  std::size_t non_white = 0, non_black = 0;
  const auto* pixel = static_cast<const unsigned char*> (image->GetScalarPointer());
  const std::size_t n = static_cast<std::size_t> (dims[0]) * dims[1];
  // Grey PNGs (ImageMagick writes a grey screenshot as one) have one or two components.
  const int green = components >= 3 ? 1 : 0, blue = components >= 3 ? 2 : 0;
  for (std::size_t i = 0; i < n && components >= 1; ++i, pixel += components) {
    const unsigned r = pixel[0], g = pixel[green], b = pixel[blue];
    colours.insert ((r << 16) | (g << 8) | b);
    non_white += (r < 250 || g < 250 || b < 250) ? 1 : 0;
    non_black += (r > 0 || g > 0 || b > 0) ? 1 : 0;
  }
  facts.colours = colours.size();
  facts.non_white_share = n > 0 ? static_cast<double> (non_white) / n : 0.0;
  facts.non_black_share = n > 0 ? static_cast<double> (non_black) / n : 0.0;
  return (facts);
}
} // namespace render_test
