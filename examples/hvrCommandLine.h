// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// What the example programs' command lines share: an option's value, integers, lists of numbers
// and WxH sizes,
// each failing with a message that names the option and the text.

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hvr
{
namespace commandline
{

/// The value after option argv[i] (i moves past it).
inline std::string Value(int argc, char** argv, int& i)
{
  if (i + 1 >= argc)
    throw std::runtime_error(std::string(argv[i]) + " needs a value (see --help)");
  return argv[++i];
}

inline int Integer(const std::string& text, const std::string& option, long minimum = -(1L << 30))
{
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < minimum || v > (1L << 30))
    throw std::runtime_error(option + " takes an integer" +
      (minimum > -(1L << 30) ? " of at least " + std::to_string(minimum) : std::string()) +
      ", not '" + text + "'");
  return int(v);
}

/// Comma-separated numbers.
inline std::vector<double> Numbers(const std::string& text, const std::string& option)
{
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
  {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0')
      throw std::runtime_error(option + " takes comma-separated numbers, not '" + text + "'");
    values.push_back(v);
  }
  return values;
}

/// A number or a fraction of two, such as 0.004 or 1/255.
inline double Fraction(const std::string& text, const std::string& option)
{
  const auto slash = text.find('/');
  auto number = [&](const std::string& part) {
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !std::isfinite(v))
      throw std::runtime_error(
        option + " takes a number or a fraction, for example 0.004 or 1/255, not '" + text + "'");
    return v;
  };
  if (slash == std::string::npos)
    return number(text);
  const double denominator = number(text.substr(slash + 1));
  if (denominator == 0)
    throw std::runtime_error(option + " takes a fraction with a non-zero denominator, not '" +
      text + "'");
  return number(text.substr(0, slash)) / denominator;
}

/// on or off.
inline bool OnOff(const std::string& text, const std::string& option)
{
  if (text == "on")
    return true;
  if (text == "off")
    return false;
  throw std::runtime_error(option + " takes on or off, not '" + text + "'");
}

/// WxH, both at least 1.
inline void Size(const std::string& text, const std::string& option, int& width, int& height)
{
  const auto x = text.find('x');
  if (x == std::string::npos)
    throw std::runtime_error(option + " takes WxH, for example 1024x768, not '" + text + "'");
  width = Integer(text.substr(0, x), option, 1);
  height = Integer(text.substr(x + 1), option, 1);
}

} // namespace commandline
} // namespace hvr
