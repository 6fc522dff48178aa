/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Reading the x, y, z of a binary PCD or binary little-endian PLY cloud in blocks with
 * plain file reads, for clouds larger than memory (PCL's readers load the whole file).
 */

#pragma once

#include <Eigen/Core>

#include "io/cloud_headers.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace fan_mesh_tools {
/** \brief A binary cloud file read point by point in blocks: PCD with "DATA binary", or
 * PLY "binary_little_endian" whose first element is "vertex" (further elements, e.g.
 * faces, are not read). x, y, z may be float or double; other fields are skipped. A
 * double axis (UTM coordinates
 * ...) is read relative to origin (), the whole units of the median of a strided sample
 * of its finite values, subtracted
 * in double, so that the float positions keep the file's precision; read () can also
 * give the file's values. */
class CloudStream {
public:
  /** \brief Read the header of \a path. \a error tells what failed. */
  bool
  open (const std::string& path, std::string& error);

  /** \brief Points in the file. */
  inline std::size_t
  size () const
  {
    return (points_);
  }

  /** \brief Whether an x, y or z of the file is a double. */
  inline bool
  hasDoubleAxes () const
  {
    return (is_double_[0] || is_double_[1] || is_double_[2]);
  }

  /** \brief What read () subtracts from the double axes (0 along float ones). */
  inline const Eigen::Vector3d&
  origin () const
  {
    return (origin_);
  }

  /** \brief Up to \a max_points next points into \a block (resized to the count read: 0
   * at the end), relative to origin (); with \a exact, the file's values too, as
   * double. \return false on a short or failed read (\a error tells). */
  bool
  read (std::vector<Eigen::Vector3f>& block,
        std::size_t max_points,
        std::string& error,
        std::vector<Eigen::Vector3d>* exact = nullptr);

  /** \brief Back to the first point. */
  bool
  rewind (std::string& error);

private:
  /** \brief The header of path_ read, its layout taken: the data's offset, the points,
   * x, y, z. */
  bool
  readHeader (bool is_ply, std::string& error);

  bool
  layOutPcd (const PcdHeader& header, std::string& error);

  bool
  layOutPly (const PlyHeader& header, std::string& error);

  /** \brief origin_ from the median of a strided sample (up to 65536 points) of each
   * double axis' finite values, in a pass over the file (then back to the first
   * point). */
  bool
  findOrigin (std::string& error);

  struct FileCloser {
    void
    operator() (std::FILE* file) const
    {
      std::fclose (file);
    }
  };

  std::unique_ptr<std::FILE, FileCloser> file_;
  std::string path_;
  long data_offset_{0};
  std::size_t points_{0};
  std::size_t next_{0};
  std::size_t point_step_{0};
  std::size_t offset_[3]{0, 0, 0};
  bool is_double_[3]{false, false, false};
  Eigen::Vector3d origin_{Eigen::Vector3d::Zero()};
  std::vector<unsigned char> buffer_;
};
} // namespace fan_mesh_tools
