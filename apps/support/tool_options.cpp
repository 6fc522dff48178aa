/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "support/tool_options.h"

#include "io/printable_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <utility>

namespace {
/** PCL's spelling of an option: one dash, then lower-case words (letters, digits)
 * joined by underscores. */
bool
spelledPclWay (const std::string& name)
{
  return (name.size() > 1 && name[0] == '-' && name[1] != '_' && name.back() != '_' &&
          std::all_of (name.begin() + 1, name.end(), [] (char c) {
            return ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_');
          }));
}

/** \a value with the fewest digits (6 at least) that give it back: 180.0001 is not
 * shown as 180. */
std::string
shortest (double value)
{
  char text[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf (text, sizeof (text), "%.*g", digits, value);
    if (std::strtod (text, nullptr) == value)
      break;
  }
  return (text);
}

/** \a arg in PCL's spelling: "--runs" and "-runs" as "-runs", "--gp3-max" and
 * "-gp3-max" as "-gp3_max". */
std::string
pclSpelling (const std::string& arg)
{
  std::string words = arg.substr (std::min (arg.find_first_not_of ('-'), arg.size()));
  std::replace (words.begin(), words.end(), '-', '_');
  return ("-" + words);
}
} // namespace

fan_mesh_tools::CommandLine::CommandLine (int argc, char** argv, Help help)
: argc_ (argc), argv_ (argv), help_ (std::move (help))
{}

fan_mesh_tools::CommandLine&
fan_mesh_tools::CommandLine::positionals (std::size_t least,
                                          std::size_t most,
                                          const std::string& missing)
{
  least_ = least;
  most_ = std::max (least, most);
  missing_ = missing;
  return (*this);
}

fan_mesh_tools::CommandLine&
fan_mesh_tools::CommandLine::text (const std::string& name, std::string& value)
{
  return (valued (name, [name, &value] (const std::string& text) {
    if (text.empty() || text[0] == '-')
      return (refuse (name + " needs a value, not '" + text + "' (see -h)"));
    value = text;
    return (true);
  }));
}

fan_mesh_tools::CommandLine&
fan_mesh_tools::CommandLine::anyText (const std::string& name, std::string& value)
{
  return (valued (name, [name, &value] (const std::string& text) {
    if (text.empty())
      return (refuse (name + " needs a value (see -h)"));
    value = text;
    return (true);
  }));
}

fan_mesh_tools::CommandLine&
fan_mesh_tools::CommandLine::flag (const std::string& name, bool& value)
{
  return (add ({name, nullptr, &value}));
}

fan_mesh_tools::CommandLine&
fan_mesh_tools::CommandLine::valued (const std::string& name, Assign assign)
{
  return (add ({name, std::move (assign), nullptr}));
}

fan_mesh_tools::CommandLine&
fan_mesh_tools::CommandLine::add (Option option)
{
  if (!spelledPclWay (option.name) || option.name == "-h" || find (option.name))
    throw std::logic_error ("option '" + option.name +
                            "' is not one of PCL's spelling, or given twice");
  options_.push_back (std::move (option));
  return (*this);
}

const fan_mesh_tools::CommandLine::Option*
fan_mesh_tools::CommandLine::find (const std::string& name) const
{
  for (const Option& option : options_)
    if (option.name == name)
      return (&option);
  return (nullptr);
}

bool
fan_mesh_tools::CommandLine::refuse (const std::string& message)
{
  std::fprintf (stderr, "error: %s\n", message.c_str());
  return (false);
}

std::optional<int>
fan_mesh_tools::CommandLine::read()
{
  for (int i = 1; i < argc_; ++i)
    if (std::string (argv_[i]) == "-h" || std::string (argv_[i]) == "--help") {
      help_ (argv_[0]);
      return (0);
    }
  int at = 1;
  arguments_.clear();
  for (; at < argc_ && arguments_.size() < most_ && argv_[at][0] != '-'; ++at)
    arguments_.push_back (argv_[at]);
  // The whole line's shape first (names, values present), then the values in their
  // order.
  std::vector<std::pair<const Option*, std::string>> given;
  for (; at < argc_; ++at) {
    const std::string arg = argv_[at];
    const Option* option = find (arg);
    const bool dashed = arg.size() > 1 && arg[0] == '-';
    if (!option) {
      const std::string spelling = pclSpelling (arg);
      if (dashed && spelling != arg && find (spelling))
        refuse ("'" + arg + "' is spelled '" + spelling + "' (see -h)");
      else if (dashed)
        refuse ("unknown option '" + arg + "' (see -h)");
      else
        refuse ((arguments_.size() < least_ ? missing_
                                            : "unexpected argument '" + arg + "'") +
                " (see -h)");
      return (1);
    }
    if (option->assign && at + 1 >= argc_) {
      refuse (arg + " needs a value (see -h)");
      return (1);
    }
    given.emplace_back (option, option->assign ? argv_[++at] : "");
  }
  if (arguments_.size() < least_) {
    refuse (missing_ + " (see -h)");
    return (1);
  }
  for (const auto& [option, value] : given) {
    if (!option->assign)
      *option->set = true;
    else if (!option->assign (value))
      return (1);
  }
  return (std::nullopt);
}

std::string
fan_mesh_tools::rangeText (const pcl::fan_mesh::ParameterRange& range, bool degrees)
{
  const std::string lowest = numberText (degrees ? range.lowest * 180.0 / M_PI
                                                 : range.lowest),
                    highest = numberText (degrees ? range.highest * 180.0 / M_PI
                                                  : range.highest);
  if (!range.lowest_excluded && !range.highest_excluded)
    return (lowest + " to " + highest);
  return ((range.lowest_excluded ? "(" : "[") + lowest + ", " + highest +
          (range.highest_excluded ? ")" : "]"));
}

bool
fan_mesh_tools::checkRange (const std::string& name,
                            double value,
                            const pcl::fan_mesh::ParameterRange& range,
                            bool degrees)
{
  if (range.contains (degrees ? value * M_PI / 180.0 : value))
    return (true);
  std::fprintf (stderr,
                "error: %s must be %s, not %s\n",
                name.c_str(),
                rangeText (range, degrees).c_str(),
                shortest (value).c_str());
  return (false);
}

bool
fan_mesh_tools::checkChoice (const std::string& name,
                             const std::string& value,
                             const std::vector<std::string>& choices)
{
  if (std::find (choices.begin(), choices.end(), value) != choices.end())
    return (true);
  std::string listed;
  for (std::size_t i = 0; i < choices.size(); ++i)
    listed += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  std::fprintf (stderr,
                "error: %s must be %s, not '%s'\n",
                name.c_str(),
                listed.c_str(),
                printableText (value).c_str());
  return (false);
}
