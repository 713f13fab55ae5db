#pragma once
/// Numbers spelled by a whole string: the one strict rule every reader of text numbers
/// (command-line values, header fields, list items) goes through. Leading blanks are
/// allowed (as strtod allows them), anything after the number is not, nor an empty string,
/// nor a value too large for the type (a double too small for one rounds to 0 or a
/// subnormal, as strtod rounds it). "inf" and "nan" parse: callers that need a finite
/// number check it. The caller names what it read in its own error.
#include <optional>
#include <string>

namespace ecgtwin {

std::optional<double> parse_double(const std::string& text);
std::optional<long> parse_long(const std::string& text);
/// A long that also fits an int.
std::optional<int> parse_int(const std::string& text);

} // namespace ecgtwin
