/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Option values of the tools: numbers after an option name (-k 8), checked, and the comma-separated
 * lists of the benchmarks (--sizes 50000,500000, --mls-radius 2,4).
 */

#pragma once

#include <pcl/console/print.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace fan_mesh_tools
{
  /** \brief Reads the value after option \a name into \a value when the option is given; false (with a
    * one-line message) when it is given without a whole number that T holds (integral T) or a finite real
    * after it. */
  template <typename T> bool
  parseNumber (int argc, char** argv, const char* name, T& value)
  {
    for (int i = 1; i < argc; ++i)
    {
      if (std::string (argv[i]) != name)
        continue;
      char* end = nullptr;
      const char* text = i + 1 < argc ? argv[i + 1] : "";
      errno = 0;
      const double parsed = std::is_integral<T>::value ? static_cast<double> (std::strtol (text, &end, 10)) : std::strtod (text, &end);
      const bool fits = !std::is_integral<T>::value || (parsed >= static_cast<double> (std::numeric_limits<T>::lowest ()) &&
                                                        parsed <= static_cast<double> (std::numeric_limits<T>::max ()));
      if (end == text || *end != '\0' || errno != 0 || !std::isfinite (parsed) || !fits)
      {
        pcl::console::print_error ("error: %s needs a %s, not '%s'\n", name, std::is_integral<T>::value ? "whole number" : "number", text);
        return (false);
      }
      value = static_cast<T> (parsed);
    }
    return (true);
  }

  /** \brief The numbers of "a,b,c", each read as a double and cast to T; throws std::invalid_argument
    * (from std::stod) on an item that is not a number. */
  template <typename T> std::vector<T>
  parseList (const std::string& text)
  {
    std::vector<T> values;
    std::stringstream stream (text);
    for (std::string item; std::getline (stream, item, ',');)
      values.push_back (static_cast<T> (std::stod (item)));
    return (values);
  }
} // namespace fan_mesh_tools
