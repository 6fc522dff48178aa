/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/mesh_io.h"
#include "io/ply_mesh_writer.h"
#include "io/vtk_mesh_writer.h"

#include <pcl/surface/fan_mesh/cloud_positions.h>
#include <pcl/io/obj_io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/io/vtk_lib_io.h>
#include <pcl/PCLPointField.h>
#include <vtkObject.h>
#include <pcl/common/point_tests.h>
#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/console/print.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <unistd.h>

namespace
{
  using fan_mesh_tools::realAt;
  using fan_mesh_tools::realField;

  /** Silences PCL's console while a reader or writer runs: the tools report failures in one line of
    * their own, and PCL's readers print several (or warnings about fields they skip). */
  class QuietPcl
  {
    public:
      QuietPcl () : level_ (pcl::console::getVerbosityLevel ()) { pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS); }
      ~QuietPcl () { pcl::console::setVerbosityLevel (level_); }
      QuietPcl (const QuietPcl&) = delete;
      QuietPcl& operator= (const QuietPcl&) = delete;

    private:
      pcl::console::VERBOSITY_LEVEL level_;
  };

  /** Whether the next \a lines non-blank text lines of \a in (the data after a header) each hold
    * \a values numbers (any number of them when \a values is 0): PCL's text readers take a value
    * that is not a number as 0, or stop the line there, without a word. \a line_number is the
    * number of the line before them, for the error. */
  bool
  checkTextNumbers (std::istream& in, std::uintmax_t lines, std::size_t values, std::size_t line_number,
                    const std::string& what, std::string& error)
  {
    std::string line;
    for (std::uintmax_t done = 0; done < lines;)
    {
      if (!std::getline (in, line))
      {
        error = "the file ends after " + std::to_string (done) + " of its " + std::to_string (lines) + " " + what;
        return (false);
      }
      ++line_number;
      std::size_t found = 0;
      for (std::size_t at = 0; (at = line.find_first_not_of (" \t\r", at)) != std::string::npos; ++found)
      {
        const std::size_t end = std::min (line.find_first_of (" \t\r", at), line.size ());
        char* stop = nullptr;
        std::strtod (line.c_str () + at, &stop);  // stops at the blank that ends the token, if not before
        if (stop != line.c_str () + end)
        {
          error = "line " + std::to_string (line_number) + ": '" + line.substr (at, std::min<std::size_t> (end - at, 40)) + "' is not a number";
          return (false);
        }
        at = end;
      }
      if (found == 0)
        continue;
      if (values > 0 && found != values)
      {
        error = "line " + std::to_string (line_number) + " holds " + std::to_string (found) + " values where the header's fields give " +
                std::to_string (values);
        return (false);
      }
      ++done;
    }
    return (true);
  }

  /** Whether a PCD file's header is one PCL's reader can take without crashing or allocating more
    * than the file holds (PCL 1.13 crashes on a file without FIELDS and believes any point count). */
  bool
  checkPcdHeader (const std::string& path, std::uintmax_t file_size, std::string& error)
  {
    // First the counts, read here: PCL's header reader allocates for the points it is told of.
    {
      std::ifstream in (path, std::ios::binary);
      std::string line, data;
      std::vector<std::string> sizes, counts;
      std::size_t width = 0, height = 1, points = 0, header_lines = 0;
      bool has_points = false;
      for (std::size_t read = 0; data.empty () && std::getline (in, line) && read < (std::size_t (64) << 20); read += line.size () + 1)
      {
        ++header_lines;
        std::istringstream words (line);
        std::string key;
        words >> key;
        std::vector<std::string> values;
        for (std::string value; words >> value;)
          values.push_back (value);
        if (key == "SIZE")
          sizes = values;
        else if (key == "COUNT")
          counts = values;
        else if (key == "DATA")
          data = values.empty () ? "?" : values[0];
        else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS")
        {
          if (values.size () != 1 || !fan_mesh_tools::wholeNumber (values[0], key == "WIDTH" ? width : key == "HEIGHT" ? height : points))
          {
            error = key + " is not a whole number";
            return (false);
          }
          has_points = has_points || key == "POINTS";
        }
      }
      if (data.empty ())
      {
        error = "not a PCD file (no DATA line)";
        return (false);
      }
      if (counts.empty ())
        counts.assign (sizes.size (), "1");
      std::uintmax_t step = 0;
      std::size_t values = 0;
      for (std::size_t f = 0; f < sizes.size () && f < counts.size (); ++f)
      {
        std::size_t size = 0, count = 0;
        if (!fan_mesh_tools::wholeNumber (sizes[f], size) || !fan_mesh_tools::wholeNumber (counts[f], count) || size == 0 || size > 8 || count == 0 || count > 65536)
        {
          error = "unusable SIZE or COUNT";
          return (false);
        }
        step += size * count;
        values += count;
      }
      if (step == 0 || sizes.size () != counts.size ())
      {
        error = "not a PCD file (no usable SIZE and COUNT lines)";
        return (false);
      }
      if (!has_points)
        points = width * height;
      // Bytes the points take at the least: binary in full, ASCII two a value, compressed 1/100.
      const std::uintmax_t least = data == "binary" ? points * step : data == "ascii" ? points * 2 : points * step / 100;
      if ((width != 0 && points / width > height + 1) || least > file_size)
      {
        error = "the file is shorter than its " + std::to_string (points) + " points";
        return (false);
      }
      if (data == "ascii" && !checkTextNumbers (in, points, values, header_lines, "points", error))
        return (false);
    }
    pcl::PCDReader reader;
    pcl::PCLPointCloud2 header;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0, data_type = 0;
    unsigned int data_index = 0;
    if (reader.readHeader (path, header, origin, orientation, version, data_type, data_index) < 0 || header.fields.empty () ||
        header.point_step == 0)
    {
      error = "not a PCD file (no usable FIELDS, SIZE, TYPE and COUNT lines)";
      return (false);
    }
    const std::uintmax_t points = static_cast<std::uintmax_t> (header.width) * header.height;
    const std::uintmax_t bytes = points * header.point_step;
    if (data_type == 1 && (data_index > file_size || bytes > file_size - data_index))
    {
      error = "the file is shorter than its " + std::to_string (points) + " points";
      return (false);
    }
    if (data_type == 2)  // binary_compressed: two sizes, then the compressed data
    {
      std::uint32_t sizes[2] = {0, 0};
      std::ifstream in (path, std::ios::binary);
      in.seekg (data_index);
      if (!in.read (reinterpret_cast<char*> (sizes), sizeof (sizes)) || sizes[1] != bytes ||
          sizes[0] > file_size - std::min<std::uintmax_t> (file_size, data_index + sizeof (sizes)))
      {
        error = "its compressed data do not fit its " + std::to_string (points) + " points";
        return (false);
      }
    }
    return (true);
  }

  /** Whether a PLY file's element counts are ones PCL's reader can take (PCL 1.13 allocates whatever
    * count the header states, and asserts on some): each a whole number no larger than the file. */
  bool
  checkPlyHeader (const std::string& path, std::uintmax_t file_size, std::string& error)
  {
    std::ifstream in (path, std::ios::binary);
    std::string line;
    // The text format's first element (the vertices, as a rule) is checked value by value too.
    bool ascii = false, first_has_list = false;
    std::string first_element;
    std::size_t first_count = 0, first_properties = 0, header_lines = 0, elements_seen = 0;
    for (std::size_t read = 0; std::getline (in, line) && read < (std::size_t (64) << 20); read += line.size () + 1)
    {
      ++header_lines;
      while (!line.empty () && (line.back () == '\r' || line.back () == ' ' || line.back () == '\t'))
        line.pop_back ();
      if (line == "end_header")
        return (!ascii || first_element.empty () ||
                checkTextNumbers (in, first_count, first_has_list ? 0 : first_properties, header_lines, first_element + " elements", error));
      std::istringstream words (line);
      std::string keyword, name, count;
      if (!(words >> keyword))
        continue;
      if (keyword == "format")
      {
        words >> name;
        ascii = name == "ascii";
        continue;
      }
      if (keyword == "property")
      {
        words >> name;
        const bool in_first = elements_seen == 1;
        first_properties += in_first;
        first_has_list = first_has_list || (in_first && name == "list");
        continue;
      }
      if (keyword != "element")
        continue;
      words >> name >> count;
      std::size_t elements = 0;
      if (!fan_mesh_tools::wholeNumber (count, elements) || elements > file_size)
      {
        error = "element '" + name + "' has an unusable count '" + count + "'";
        return (false);
      }
      if (++elements_seen == 1)
      {
        first_element = name;
        first_count = elements;
      }
    }
    error = "not a PLY file (no end_header)";
    return (false);
  }

  /** Whether an OBJ file's vertex and normal lines are ones PCL's reader can take: PCL 1.13 counts
    * only the 'v' lines with a space after the v, then writes every 'v' line (a tab after it too)
    * into that many points, and reads three values of a 'v' or 'vn' line with fewer. The lines are
    * cut as PCL cuts them: trimmed, then split at tabs, carriage returns and spaces. */
  bool
  checkObjLines (const std::string& path, std::string& error)
  {
    std::ifstream in (path, std::ios::binary);
    std::string line;
    std::size_t line_number = 0;
    while (std::getline (in, line))
    {
      ++line_number;
      const std::size_t first = line.find_first_not_of (" \t\r\n\v\f");
      if (first == std::string::npos)
        continue;
      const std::size_t last = line.find_last_not_of (" \t\r\n\v\f");
      const std::string trimmed = line.substr (first, last - first + 1);
      const std::string keyword = trimmed.substr (0, trimmed.find_first_of ("\t\r "));
      if (keyword != "v" && keyword != "vn")
        continue;
      std::size_t values = 0;
      for (std::size_t at = keyword.size (); (at = trimmed.find_first_not_of ("\t\r ", at)) != std::string::npos;
           at = trimmed.find_first_of ("\t\r ", at))
        ++values;
      if (values < 3)
        error = "line " + std::to_string (line_number) + ": a " + (keyword == "v" ? "vertex" : "normal") +
                " with fewer than three values";
      else if (keyword == "v" && trimmed[1] != ' ')
        error = "line " + std::to_string (line_number) + ": PCL's OBJ reader takes a vertex only with a space after 'v'";
      if (!error.empty ())
        return (false);
    }
    return (true);
  }

  /** OBJ: the points (with every digit of their float or double x, y, z) and the triangles, through a
    * stream whose state is checked (a full disk is a failure). */
  bool
  writeObjMesh (const std::string& path, const pcl::PolygonMesh& mesh, std::string& detail)
  {
    const pcl::PCLPointCloud2& blob = mesh.cloud;
    const pcl::PCLPointField* xyz[3] = {realField (blob, "x"), realField (blob, "y"), realField (blob, "z")};
    const std::size_t n = static_cast<std::size_t> (blob.width) * blob.height;
    if (!xyz[0] || !xyz[1] || !xyz[2] || blob.data.size () < n * blob.point_step)
    {
      detail = "the mesh has no float or double x, y, z for each point";
      return (false);
    }
    const bool doubles = xyz[0]->datatype == pcl::PCLPointField::FLOAT64 || xyz[1]->datatype == pcl::PCLPointField::FLOAT64 ||
                         xyz[2]->datatype == pcl::PCLPointField::FLOAT64;
    std::ofstream out (path);
    out.precision (doubles ? 17 : 9);
    out << "# pcl_fan_mesh: " << n << " vertices, " << mesh.polygons.size () << " faces\n";
    for (std::size_t i = 0; i < n && out; ++i)
      out << "v " << realAt (blob, *xyz[0], i) << ' ' << realAt (blob, *xyz[1], i) << ' ' << realAt (blob, *xyz[2], i) << '\n';
    for (std::size_t f = 0; f < mesh.polygons.size () && out; ++f)
    {
      out << 'f';
      for (const pcl::index_t v : mesh.polygons[f].vertices)
        out << ' ' << v + 1;
      out << '\n';
    }
    out.close ();
    if (!out)
      detail = "the write failed (disk full?)";
    return (static_cast<bool> (out));
  }

  /** \a mesh with double x, y, z turned into float (PCL's STL writer reads them as float); the
    * other fields as they are. */
  pcl::PolygonMesh
  withFloatPositions (const pcl::PolygonMesh& mesh)
  {
    const pcl::PCLPointCloud2& in = mesh.cloud;
    pcl::PolygonMesh out;
    out.header = mesh.header;
    out.polygons = mesh.polygons;
    pcl::PCLPointCloud2& blob = out.cloud;
    blob.header = in.header;
    blob.width = in.width;
    blob.height = in.height;
    blob.is_bigendian = in.is_bigendian;
    blob.is_dense = in.is_dense;
    std::vector<bool> narrowed;
    for (const pcl::PCLPointField& field : in.fields)
    {
      pcl::PCLPointField copy = field;
      const bool narrow = (field.name == "x" || field.name == "y" || field.name == "z") &&
                          field.datatype == pcl::PCLPointField::FLOAT64 && field.count == 1;
      copy.datatype = narrow ? pcl::PCLPointField::FLOAT32 : field.datatype;
      copy.offset = blob.point_step;
      blob.point_step += static_cast<std::uint32_t> (pcl::getFieldSize (copy.datatype) * std::max<std::uint32_t> (copy.count, 1));
      blob.fields.push_back (copy);
      narrowed.push_back (narrow);
    }
    const std::size_t n = static_cast<std::size_t> (in.width) * in.height;
    blob.row_step = blob.point_step * blob.width;
    blob.data.assign (n * blob.point_step, 0);
    for (std::size_t i = 0; i < n && (i + 1) * in.point_step <= in.data.size (); ++i)
      for (std::size_t f = 0; f < in.fields.size (); ++f)
      {
        const std::uint8_t* from = in.data.data () + i * in.point_step + in.fields[f].offset;
        std::uint8_t* to = blob.data.data () + i * blob.point_step + blob.fields[f].offset;
        if (narrowed[f])
        {
          const float value = static_cast<float> (realAt (in, in.fields[f], i));
          std::memcpy (to, &value, sizeof (value));
        }
        else
          std::memcpy (to, from, pcl::getFieldSize (in.fields[f].datatype) * std::max<std::uint32_t> (in.fields[f].count, 1));
      }
    return (out);
  }

  /** Silences VTK's own error output (its writers log failures to stderr) while a writer runs. */
  class QuietVtk
  {
    public:
      QuietVtk () : shown_ (vtkObject::GetGlobalWarningDisplay () != 0) { vtkObject::GlobalWarningDisplayOff (); }
      ~QuietVtk () { vtkObject::SetGlobalWarningDisplay (shown_ ? 1 : 0); }
      QuietVtk (const QuietVtk&) = delete;
      QuietVtk& operator= (const QuietVtk&) = delete;

    private:
      bool shown_;
  };

  /** The temporary file being written (writeAtomically), for the signal handler to remove. */
  char temporary_path[4096];
  std::atomic<bool> writing_temporary {false};

  void
  removeTemporaryAndStop (int signal)
  {
    if (writing_temporary.load ())
      unlink (temporary_path);  // async-signal-safe, as the rest
    std::signal (signal, SIG_DFL);
    std::raise (signal);
  }

  /** Whether float would round \a points by more than a millionth of their extent (a cloud far from
    * its origin: UTM coordinates ...); such values are kept as double. Non-finite points do not count. */
  bool
  needsDouble (const std::vector<Eigen::Vector3d>& points)
  {
    Eigen::Vector3d lower = Eigen::Vector3d::Constant (std::numeric_limits<double>::infinity ()), upper = -lower;
    double largest = 0.0;
    for (const Eigen::Vector3d& p : points)
      if (p.allFinite ())
      {
        lower = lower.cwiseMin (p);
        upper = upper.cwiseMax (p);
        largest = std::max (largest, p.cwiseAbs ().maxCoeff ());
      }
    const double extent = upper.x () >= lower.x () ? (upper - lower).maxCoeff () : 0.0;
    return (extent > 0.0 && largest * std::ldexp (1.0, -24) > 1e-6 * extent);
  }

  /** A cloud of \a points with x, y, z (double or float) in front, followed by the fields other than
    * x, y, z of \a rest (a cloud of as many points) when given, with their bytes. */
  pcl::PCLPointCloud2
  xyzInFront (const std::vector<Eigen::Vector3d>& points, bool as_double, const pcl::PCLPointCloud2* rest)
  {
    const std::size_t size = as_double ? sizeof (double) : sizeof (float);
    pcl::PCLPointCloud2 blob;
    for (int a = 0; a < 3; ++a)
    {
      pcl::PCLPointField field;
      field.name = std::string (1, "xyz"[a]);
      field.offset = static_cast<pcl::uindex_t> (a * size);
      field.datatype = as_double ? pcl::PCLPointField::FLOAT64 : pcl::PCLPointField::FLOAT32;
      field.count = 1;
      blob.fields.push_back (field);
    }
    const auto xyz_bytes = static_cast<pcl::uindex_t> (3 * size);
    blob.point_step = xyz_bytes;
    if (rest)
    {
      for (pcl::PCLPointField field : rest->fields)
        if (field.name != "x" && field.name != "y" && field.name != "z")
        {
          field.offset += xyz_bytes;
          blob.fields.push_back (field);
        }
      blob.point_step += rest->point_step;
      blob.header = rest->header;
    }
    blob.width = static_cast<pcl::uindex_t> (points.size ());
    blob.height = 1;
    blob.row_step = blob.point_step * blob.width;
    blob.is_dense = std::all_of (points.begin (), points.end (), [] (const Eigen::Vector3d& p) { return (p.allFinite ()); });
    blob.data.resize (points.size () * blob.point_step);
    for (std::size_t i = 0; i < points.size (); ++i)
    {
      std::uint8_t* point = blob.data.data () + i * blob.point_step;
      for (int a = 0; a < 3; ++a)
      {
        if (as_double)
          std::memcpy (point + a * size, &points[i][a], sizeof (double));
        else
        {
          const auto value = static_cast<float> (points[i][a]);
          std::memcpy (point + a * size, &value, sizeof (float));
        }
      }
      if (rest)
        std::memcpy (point + xyz_bytes, rest->data.data () + i * rest->point_step, rest->point_step);
    }
    return (blob);
  }

  /** The x, y, z of each line of \a path that starts with \a keyword (empty: any line but blank ones
    * and # comments), in double; false, with \a error, when such a line does not go on with three numbers. */
  bool
  readTextPoints (const std::string& path, const std::string& keyword, std::vector<Eigen::Vector3d>& points,
                  std::string& error)
  {
    std::ifstream in (path);
    std::string line;
    std::size_t line_number = 0;
    points.clear ();
    while (std::getline (in, line))
    {
      ++line_number;
      // Indented lines count (PCL's OBJ reader trims its lines), blank ones do not.
      const std::size_t first = line.find_first_not_of (" \t\r\v\f");
      const std::string text = first == std::string::npos ? std::string () : line.substr (first);
      const bool wanted = keyword.empty () ? !text.empty () && text[0] != '#'
                                           : text.size () > keyword.size () && text.compare (0, keyword.size (), keyword) == 0 &&
                                             std::isspace (static_cast<unsigned char> (text[keyword.size ()]));
      if (!wanted)
        continue;
      std::istringstream fields (text.substr (keyword.size ()));
      Eigen::Vector3d p;
      if (!(fields >> p.x () >> p.y () >> p.z ()))
      {
        error = "line " + std::to_string (line_number) + " does not " + (keyword.empty () ? "start" : "go on") +
                " with three numbers";
        return (false);
      }
      points.push_back (p);
    }
    return (true);
  }

  /** XYZ text: values that float would round (needsDouble) stay double, others load as float. */
  bool
  loadXyzText (const std::string& path, pcl::PCLPointCloud2& blob, std::string& error)
  {
    std::vector<Eigen::Vector3d> points;
    if (!readTextPoints (path, "", points, error))
      return (false);
    blob = xyzInFront (points, needsDouble (points), nullptr);
    return (true);
  }

  /** OBJ: PCL reads its vertices as float; when float rounds them (needsDouble), the 'v' lines are read
    * again in double, and x, y, z become double fields in front of the file's others. */
  void
  keepObjVerticesDouble (const std::string& path, pcl::PCLPointCloud2& blob)
  {
    std::vector<Eigen::Vector3d> points;
    std::string error;
    if (readTextPoints (path, "v", points, error) && points.size () == static_cast<std::size_t> (blob.width) * blob.height &&
        blob.data.size () >= points.size () * blob.point_step && needsDouble (points))
      blob = xyzInFront (points, true, &blob);
  }
} // namespace

std::string
fan_mesh_tools::extensionOf (const std::string& path)
{
  std::string ext = std::filesystem::path (path).extension ().string ();
  if (!ext.empty ())
    ext.erase (0, 1);
  std::transform (ext.begin (), ext.end (), ext.begin (), [] (unsigned char c) { return (std::tolower (c)); });
  return (ext);
}

bool
fan_mesh_tools::wholeNumber (const std::string& text, std::size_t& value)
{
  if (text.empty () || text.size () > 19 || text.find_first_not_of ("0123456789") != std::string::npos)
    return (false);
  value = std::stoull (text);
  return (true);
}

bool
fan_mesh_tools::sameFile (const std::string& a, const std::string& b)
{
  std::error_code ec;
  return (std::filesystem::equivalent (a, b, ec) && !ec);
}

bool
fan_mesh_tools::checkCloudFile (const std::string& path, std::string& error)
{
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size (path, ec);
  std::string problem;
  if (ec)
    problem = "cannot read '" + path + "': " + ec.message ();
  else if (size == 0)
    problem = "'" + path + "' is empty";  // PCL's PCD reader would crash on it
  else
  {
    const std::string ext = extensionOf (path);
    const QuietPcl quiet;
    try
    {
      if ((ext == "pcd" && !checkPcdHeader (path, size, problem)) || (ext == "ply" && !checkPlyHeader (path, size, problem)) ||
          (ext == "obj" && !checkObjLines (path, problem)))
        problem = "cannot parse '" + path + "' as " + ext + ": " + problem;
    }
    catch (const std::exception& e)  // PCL's header reader throws on some (a negative count)
    {
      problem = "cannot parse '" + path + "' as " + ext + ": its header is inconsistent (" + e.what () + ")";
    }
  }
  if (problem.empty ())
    return (true);
  error = problem;
  return (false);
}

bool
fan_mesh_tools::loadCloud (const std::string& path, pcl::PCLPointCloud2& blob, pcl::PointCloud<pcl::PointXYZ>& cloud,
                           std::string& error, Eigen::Vector3d* origin)
{
  if (origin)
    origin->setZero ();
  cloud.clear ();
  blob = pcl::PCLPointCloud2 ();
  std::error_code ec;
  if (!std::filesystem::is_regular_file (path, ec) || access (path.c_str (), R_OK) != 0)
  {
    error = "cannot read '" + path + "': no such readable file";
    return (false);
  }
  const std::string ext = extensionOf (path);
  if (ext != "pcd" && ext != "ply" && ext != "obj" && ext != "xyz" && ext != "txt")
  {
    error = "unsupported input extension '." + ext + "' (use .pcd, .ply, .obj or .xyz)";
    return (false);
  }
  if (!checkCloudFile (path, error))
    return (false);
  int result = -1;
  const QuietPcl quiet;
  try
  {
    if (ext == "pcd")
      result = pcl::io::loadPCDFile (path, blob);
    else if (ext == "ply")
      result = pcl::io::loadPLYFile (path, blob);
    else if (ext == "obj")
    {
      result = pcl::io::loadOBJFile (path, blob);
      if (result >= 0)
        keepObjVerticesDouble (path, blob);
    }
    else
    {
      result = loadXyzText (path, blob, error) ? 0 : -1;
    }
  }
  catch (const std::exception& e)  // PCL's readers throw on some broken files (a length, an allocation)
  {
    result = -1;
    error = e.what ();
  }
  if (result < 0)
  {
    error = "cannot parse '" + path + "' as " + ext + (error.empty () ? "" : ": " + error);
    return (false);
  }
  const std::size_t size = static_cast<std::size_t> (blob.width) * blob.height;
  const std::vector<Eigen::Vector3f> positions = pcl::fan_mesh::positionsOf (blob);
  const bool has_xyz = pcl::getFieldIndex (blob, "x") >= 0 && pcl::getFieldIndex (blob, "y") >= 0 &&
                       pcl::getFieldIndex (blob, "z") >= 0;
  const auto known_type = [&] (const char* name) {
    const int at = pcl::getFieldIndex (blob, name);
    return (at >= 0 && blob.fields[at].datatype >= pcl::PCLPointField::INT8 && blob.fields[at].datatype <= pcl::PCLPointField::FLOAT64);
  };
  if (has_xyz && !(known_type ("x") && known_type ("y") && known_type ("z")))
  {
    error = "'" + path + "' has x, y, z fields of an unknown type";
    return (false);
  }
  if (!has_xyz || positions.size () != size)
  {
    error = "'" + path + "' has no x, y, z fields" + (has_xyz ? " for each of its points" : "");
    return (false);
  }
  cloud.clear ();
  cloud.reserve (size);
  for (const Eigen::Vector3f& p : positions)
    cloud.push_back (pcl::PointXYZ (p.x (), p.y (), p.z ()));
  // Double axes relative to the first finite point (whole units), subtracted in double.
  const pcl::PCLPointField* xyz[3] = {realField (blob, "x"), realField (blob, "y"), realField (blob, "z")};
  const auto finite = std::find_if (cloud.begin (), cloud.end (), [] (const pcl::PointXYZ& p) { return (pcl::isFinite (p)); });
  if (origin && finite != cloud.end () && blob.data.size () >= size * blob.point_step)
    for (int a = 0; a < 3; ++a)
    {
      if (!xyz[a] || xyz[a]->datatype != pcl::PCLPointField::FLOAT64)
        continue;
      const double start = std::floor (realAt (blob, *xyz[a], static_cast<std::size_t> (finite - cloud.begin ())));
      (*origin)[a] = start;
      for (std::size_t i = 0; i < size; ++i)
        cloud[i].data[a] = static_cast<float> (realAt (blob, *xyz[a], i) - start);
    }
  cloud.is_dense = std::all_of (cloud.begin (), cloud.end (), [] (const pcl::PointXYZ& p) { return (pcl::isFinite (p)); });
  return (true);
}

bool
fan_mesh_tools::loadCloud (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud, std::string& error)
{
  pcl::PCLPointCloud2 blob;
  return (loadCloud (path, blob, cloud, error));
}

bool
fan_mesh_tools::loadMesh (const std::string& path, pcl::PolygonMesh& mesh, std::string& error)
{
  std::error_code ec;
  if (!std::filesystem::is_regular_file (path, ec))
  {
    error = "'" + path + "' is not a file";
    return (false);
  }
  if (!checkCloudFile (path, error))
    return (false);
  try
  {
    QuietPcl quiet;
    if (pcl::io::loadPLYFile (path, mesh) >= 0)
      return (true);
  }
  catch (const std::exception&)  // PCL's reader throws on some broken files
  {
  }
  error = "cannot read '" + path + "' as a PLY mesh";
  return (false);
}

bool
fan_mesh_tools::saveMesh (const std::string& path, const pcl::PolygonMesh& mesh, bool ascii, std::string& error)
{
  const std::string ext = extensionOf (path);
  if (ext != "ply" && ext != "vtk" && ext != "obj" && ext != "stl")
  {
    error = "unsupported output extension '." + ext + "' (use .ply, .vtk, .obj or .stl)";
    return (false);
  }
  const QuietPcl quiet;
  return (writeAtomically (path, [&] (const std::string& temporary, std::string& detail) {
    if (ext == "ply")
      return (writePlyMesh (temporary, mesh, ascii, detail));
    if (ext == "obj")
      return (writeObjMesh (temporary, mesh, detail));
    if (ext == "vtk")
      return (writeVtkMesh (temporary, mesh, ascii, detail));
    const QuietVtk quiet_vtk;
    const pcl::PCLPointField* x = realField (mesh.cloud, "x");
    const bool saved = x && x->datatype == pcl::PCLPointField::FLOAT64
                       ? pcl::io::savePolygonFile (temporary, withFloatPositions (mesh), !ascii)
                       : pcl::io::savePolygonFile (temporary, mesh, !ascii);
    if (!saved)
      detail = "the write failed (disk full?)";
    return (saved);
  }, error));
}

const pcl::PCLPointField*
fan_mesh_tools::realField (const pcl::PCLPointCloud2& blob, const std::string& name)
{
  for (const pcl::PCLPointField& field : blob.fields)
    if (field.name == name && (field.datatype == pcl::PCLPointField::FLOAT32 || field.datatype == pcl::PCLPointField::FLOAT64))
      return (&field);
  return (nullptr);
}

double
fan_mesh_tools::realAt (const pcl::PCLPointCloud2& blob, const pcl::PCLPointField& field, std::size_t point)
{
  return (pcl::fan_mesh::fieldValue (blob.data.data () + point * blob.point_step, field));
}

bool
fan_mesh_tools::checkMeshFields (const std::string& path, const pcl::PCLPointCloud2& cloud, bool ascii, std::string& error)
{
  const std::string ext = extensionOf (path);
  std::string detail;
  const bool writable = ext == "ply" ? checkPlyFields (cloud, detail) : ext == "vtk" ? checkVtkFields (cloud, ascii, detail) : true;
  if (!writable)
    error = "cannot write '" + path + "': " + detail;
  return (writable);
}

void
fan_mesh_tools::removeTemporaryOnSignal ()
{
  for (const int signal : {SIGINT, SIGTERM, SIGHUP})
    std::signal (signal, removeTemporaryAndStop);
}

bool
fan_mesh_tools::checkWritableFolder (const std::string& path, std::string& error)
{
  const std::filesystem::path target (path);
  const std::filesystem::path folder = target.has_parent_path () ? target.parent_path () : ".";
  std::error_code ec;
  if (std::filesystem::is_directory (folder, ec) && access (folder.c_str (), W_OK) == 0)
    return (true);
  error = "cannot write '" + path + "': folder '" + folder.string () + "' is missing or not writable";
  return (false);
}

bool
fan_mesh_tools::writeAtomically (const std::string& path,
                                 const std::function<bool (const std::string& temporary, std::string& detail)>& write,
                                 std::string& error)
{
  if (!checkWritableFolder (path, error))
    return (false);
  const std::filesystem::path target (path);
  const std::filesystem::path folder = target.has_parent_path () ? target.parent_path () : ".";
  std::error_code ec;
  if (std::filesystem::is_directory (target, ec))
  {
    error = "cannot write '" + path + "': it is a folder";
    return (false);
  }
  if (target.filename ().string ().size () > 255)
  {
    error = "cannot write '" + path + "': the file name is longer than 255 bytes";
    return (false);
  }
  const std::string ext = extensionOf (path);  // lower case, as the writers compare it
  // A hidden name beside the target, short enough for any target name the folder takes.
  const std::string stem = target.stem ().string ();
  const std::filesystem::path temporary =
      folder / ("." + stem.substr (0, 64) + ".tmp" + std::to_string (getpid ()) + (ext.empty () ? "" : "." + ext));
  std::string detail;
  bool written = false;
  const std::string temporary_text = temporary.string ();
  if (temporary_text.size () < sizeof (temporary_path))
  {
    std::memcpy (temporary_path, temporary_text.c_str (), temporary_text.size () + 1);
    writing_temporary.store (true);
  }
  struct Finished
  {
    ~Finished () { writing_temporary.store (false); }
  } finished;
  try
  {
    written = write (temporary.string (), detail);
  }
  catch (const std::exception& e)  // a writer that throws (PCL's PCD writer on a full disk)
  {
    detail = e.what ();
    detail.erase (0, detail.find_first_not_of (": "));  // PCL's messages begin with an empty file name
  }
  if (!written || !std::filesystem::exists (temporary, ec))
  {
    std::filesystem::remove (temporary, ec);
    error = "cannot write '" + path + "'" + (detail.empty () ? "" : ": " + detail);
    return (false);
  }
  std::filesystem::rename (temporary, target, ec);
  if (ec)
  {
    std::filesystem::remove (temporary, ec);
    error = "cannot write '" + path + "': " + ec.message ();
    return (false);
  }
  return (true);
}

bool
fan_mesh_tools::movePositions (pcl::PCLPointCloud2& blob, const pcl::PointCloud<pcl::PointXYZ>& from,
                               const pcl::PointCloud<pcl::PointXYZ>& to)
{
  const std::size_t n = static_cast<std::size_t> (blob.width) * blob.height;
  if (n != from.size () || n != to.size () || blob.data.size () < n * blob.point_step)
    return false;
  for (int axis = 0; axis < 3; ++axis)
  {
    const pcl::PCLPointField* field = realField (blob, std::string (1, "xyz"[axis]));
    if (!field)
      return false;
    for (std::size_t i = 0; i < n; ++i)
    {
      const float shift = to[i].data[axis] - from[i].data[axis];
      if (!std::isfinite (shift) || shift == 0.0f)
        continue;
      std::uint8_t* at = blob.data.data () + i * blob.point_step + field->offset;
      if (field->datatype == pcl::PCLPointField::FLOAT32)
      {
        const float value = to[i].data[axis];  // the float field is what the points were read from
        std::memcpy (at, &value, sizeof (value));
      }
      else
      {
        const double value = realAt (blob, *field, i) + shift;
        std::memcpy (at, &value, sizeof (value));
      }
    }
  }
  return true;
}
