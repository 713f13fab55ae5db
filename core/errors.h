#pragma once
/// Typed errors thrown by library code. Library code never prints and never exits; the
/// CLI maps each type to an exit code (docs/architecture.md): AlgorithmError 1, UsageError 2,
/// IoError/FormatError 3.
#include <stdexcept>
#include <string>

namespace ecgtwin {

/// The algorithm could not do what was asked (e.g. the heart would cross the halo). Exit 1.
struct AlgorithmError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The caller asked for something meaningless (unknown axis name, bad option value). Exit 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A file could not be opened, read or written. Exit 3.
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A file's content is malformed. what() is "file:line: message" (line omitted when 0,
/// e.g. for binary files where `where` names the byte offset or the entity instead).
struct FormatError : IoError {
  FormatError(const std::string& file, long line, const std::string& message);
  FormatError(const std::string& file, const std::string& message);
};

} // namespace ecgtwin

#include <vector>

namespace ecgtwin {

/// The name of `valid` closest to `name` (edit distance, case-insensitive), or "" when
/// none is close enough to be a plausible typo (more than half of the name differs).
std::string nearest_name(const std::string& name, const std::vector<std::string>& valid);

/// "; nearest valid name: 'x'" when nearest_name finds one, else "; valid: a, b, c"
/// (the first few), for the error messages that reject a name.
std::string suggest(const std::string& name, const std::vector<std::string>& valid);

} // namespace ecgtwin
