/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Option values of the tools: numbers after an option name (-k 8), checked, and the comma-separated
 * lists of the benchmarks (--sizes 50000,500000, --mls-radius 2,4).
 */

#pragma once

#include "io/mesh_io.h"

#include <pcl/console/print.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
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
      bool usable = false;
      T parsed {};
      if constexpr (std::is_integral<T>::value)
      {
        const long long whole = std::strtoll (text, &end, 10);
        usable = errno == 0 && whole >= static_cast<long long> (std::numeric_limits<T>::lowest ()) &&
                 static_cast<unsigned long long> (std::max (whole, 0LL)) <= static_cast<unsigned long long> (std::numeric_limits<T>::max ());
        parsed = static_cast<T> (whole);
      }
      else
      {
        const double real = std::strtod (text, &end);
        usable = errno == 0 && std::isfinite (real);
        parsed = static_cast<T> (real);
      }
      if (end == text || *end != '\0' || !usable)
      {
        pcl::console::print_error ("error: %s needs a %s, not '%s'\n", name, std::is_integral<T>::value ? "whole number" : "number", text);
        return (false);
      }
      value = parsed;
    }
    return (true);
  }

  /** \brief Checks the arguments from \a first on: each must be one of \a valued (followed by its
    * value) or of \a switches. False (with a one-line message) on an unknown option, a stray argument
    * or a valued option given last without its value. */
  inline bool
  checkOptions (int argc, char** argv, int first, const std::vector<std::string>& valued,
                const std::vector<std::string>& switches)
  {
    const auto known = [] (const std::vector<std::string>& names, const std::string& arg) {
      for (const std::string& name : names)
        if (name == arg)
          return (true);
      return (false);
    };
    for (int i = first; i < argc; ++i)
    {
      const std::string arg = argv[i];
      if (known (switches, arg))
        continue;
      if (!known (valued, arg))
      {
        pcl::console::print_error ("error: %s '%s' (see -h)\n", !arg.empty () && arg[0] == '-' ? "unknown option" : "unexpected argument",
                                   arg.c_str ());
        return (false);
      }
      if (++i >= argc)
      {
        pcl::console::print_error ("error: %s needs a value (see -h)\n", arg.c_str ());
        return (false);
      }
    }
    return (true);
  }

  /** \brief Runs a tool's \a body (argc, argv), turning an exception that escapes it (an allocation
    * that fails, a library's throw) into one error line and exit code 1; a signal that ends the tool
    * while it writes a file removes the temporary (removeTemporaryOnSignal). */
  template <typename Body> int
  guardedMain (int argc, char** argv, const Body& body)
  {
    removeTemporaryOnSignal ();
    try
    {
      return (body (argc, argv));
    }
    catch (const std::bad_alloc&)
    {
      std::fflush (stdout);
      pcl::console::print_error ("error: out of memory\n");
    }
    catch (const std::exception& e)
    {
      std::fflush (stdout);
      pcl::console::print_error ("error: %s\n", e.what ());
    }
    return (1);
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
