/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The command line of every tool and benchmark, PCL's way (as pcl_gp3_surface's): the
 * positional arguments first, then options of one dash and words joined by underscores
 * (-memory_mb 2048, -q); -h or --help prints the program's help on stdout.
 */

#pragma once

#include <pcl/surface/fan_mesh_parameters.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace fan_mesh_tools {
/** \brief \a text read whole as a T: a whole number that T holds (integral T) or a
 * finite real. \return false (\a value unchanged) when it is not one */
template <typename T>
bool
toNumber (const std::string& text, T& value)
{
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  bool usable = false;
  T parsed{};
  if constexpr (std::is_integral<T>::value) {
    const long long whole = std::strtoll (begin, &end, 10);
    usable = errno == 0 &&
             whole >= static_cast<long long> (std::numeric_limits<T>::lowest()) &&
             static_cast<unsigned long long> (whole < 0 ? 0LL : whole) <=
                 static_cast<unsigned long long> (std::numeric_limits<T>::max());
    parsed = static_cast<T> (whole);
  }
  else {
    const double real = std::strtod (begin, &end);
    usable = errno == 0 && std::isfinite (real);
    parsed = static_cast<T> (real);
  }
  if (end == begin || *end != '\0' || !usable)
    return (false);
  value = parsed;
  return (true);
}

/** \brief \a range as the help and the errors give it: "3 to 64", or with an end left
 * out "(0, 1]"; with \a degrees, the range of radians in degrees. */
std::string
rangeText (const pcl::fan_mesh::ParameterRange& range, bool degrees = false);

/** \brief Whether \a value of option \a name lies in \a range; else false with the
 * error line
 * "-name must be <range>, not <value>". With \a degrees, \a value is in degrees and \a
 * range in radians (as the library takes the angle). */
bool
checkRange (const std::string& name,
            double value,
            const pcl::fan_mesh::ParameterRange& range,
            bool degrees = false);

/** \brief Whether \a value of option \a name is one of \a choices; else false with
 * the error line "-name must be a, b or c, not 'value'". */
bool
checkChoice (const std::string& name,
             const std::string& value,
             const std::vector<std::string>& choices);

/** \brief A program's command line. Each option is declared with the variable its value
 * goes to, then read () checks the whole line and reads the values:
 *
 *   fan_mesh_tools::CommandLine line (argc, argv, printHelp);
 *   line.positionals (2, 2, "need an input cloud and an output mesh");
 *   line.number ("-k", k).text ("-search", search).flag ("-q", quiet);
 *   if (const std::optional<int> exit_code = line.read ())
 *     return (*exit_code);
 *
 * read () prints the help (on stdout, exit code 0) when -h or --help is given; it
 * refuses, with one line on stderr and exit code 1, a missing positional argument, an
 * unknown option, an option of another spelling ("error: '--runs' is spelled '-runs'
 * (see -h)"), a stray argument, an option without its value and a value that is not of
 * the option's kind. An option given twice takes the last value. */
class CommandLine {
public:
  using Help = std::function<void (const char* program)>;

  CommandLine (int argc, char** argv, Help help);

  /** \brief From \a least to \a most arguments before the options (none starting with a
   * dash); fewer: the error "\a missing (see -h)". Default: none. */
  CommandLine&
  positionals (std::size_t least, std::size_t most, const std::string& missing);

  /** \brief Option \a name with a number (as toNumber reads it) into \a value. */
  template <typename T>
  CommandLine&
  number (const std::string& name, T& value)
  {
    return (valued (name, [name, &value] (const std::string& text) {
      return (toNumber (text, value) ||
              refuse (name + " needs a " + kindOf<T>() + ", not '" + text + "'"));
    }));
  }

  /** \brief Option \a name with a number into \a value, or with the word \a word for \a
   * word_value
   * ("-queries all", "-tile_points auto"). */
  template <typename T>
  CommandLine&
  numberOr (const std::string& name, T& value, const std::string& word, T word_value)
  {
    return (valued (name, [name, &value, word, word_value] (const std::string& text) {
      if (text == word)
        value = word_value;
      return (text == word || toNumber (text, value) ||
              refuse (name + " needs a " + kindOf<T>() + " or " + word + ", not '" +
                      text + "'"));
    }));
  }

  /** \brief Option \a name with numbers separated by commas ("50000,500000") into \a
   * values. */
  template <typename T>
  CommandLine&
  list (const std::string& name, std::vector<T>& values)
  {
    return (valued (name, [name, &values] (const std::string& text) {
      std::vector<T> read;
      std::stringstream stream (text);
      for (std::string item; std::getline (stream, item, ',');)
        if (!toNumber (item, read.emplace_back()))
          return (refuse (name + " needs " + kindOf<T>() +
                          "s separated by commas, not '" + text + "'"));
      values = read;
      return (true);
    }));
  }

  /** \brief Option \a name with a text (not empty, not starting with a dash) into \a
   * value. */
  CommandLine&
  text (const std::string& name, std::string& value);

  /** \brief Option \a name with a text that may start with a dash (numbers, as -cam's
   * "-1,0,0/..."), not empty, into \a value. */
  CommandLine&
  anyText (const std::string& name, std::string& value);

  /** \brief Option \a name alone: \a value becomes true when it is given. */
  CommandLine&
  flag (const std::string& name, bool& value);

  /** \brief Checks the command line and reads the options' values into their variables.
   * \return nothing when the program goes on; else its exit code (0 after the help, 1
   * after an error line) */
  std::optional<int>
  read ();

  /** \brief The positional arguments (after read ()). */
  const std::vector<std::string>&
  arguments () const
  {
    return (arguments_);
  }

private:
  using Assign = std::function<bool (const std::string& text)>;

  /** What toNumber reads into a T. */
  template <typename T>
  static std::string
  kindOf ()
  {
    return (std::is_integral<T>::value ? "whole number" : "number");
  }

  struct Option {
    std::string name;
    Assign assign;       ///< empty for a flag
    bool* set = nullptr; ///< a flag's variable
  };

  CommandLine&
  valued (const std::string& name, Assign assign);

  CommandLine&
  add (Option option);

  const Option*
  find (const std::string& name) const;

  /** Prints "error: \a message" on stderr. \return false */
  static bool
  refuse (const std::string& message);

  int argc_;
  char** argv_;
  Help help_;
  std::size_t least_ = 0, most_ = 0;
  std::string missing_;
  std::vector<Option> options_;
  std::vector<std::string> arguments_;
};
} // namespace fan_mesh_tools
