#pragma once
/// Outputs are written to a temporary name beside the target and renamed into place on
/// commit(), so that Make never sees a half-written target. If commit() is not reached
/// (an exception), the temporary file is removed and the target is left untouched.
#include <fstream>
#include <functional>
#include <string>

namespace ecgtwin {

class AtomicFile {
public:
  /// Opens "<path>.tmp.<pid>" for binary writing; throws IoError if it cannot.
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  /// Flushes, closes and renames onto the target; throws IoError on any failure.
  void commit();
  const std::string& path() const { return path_; }

private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// All-or-nothing outputs of one run. While an OutputStaging is alive, AtomicFile::commit()
/// leaves its finished temporary in place and hands it over; OutputStaging::commit()
/// renames every one onto its target, and a staging destroyed without commit() (an
/// error) removes them all, so a failed run leaves none of its outputs and older files of
/// the same names untouched. The CLI opens one around every verb. Thread-safe.
class OutputStaging {
public:
  OutputStaging();
  ~OutputStaging();
  OutputStaging(const OutputStaging&) = delete;
  OutputStaging& operator=(const OutputStaging&) = delete;
  /// Renames every staged file onto its target; throws IoError naming the first failure.
  void commit();
};

/// The file that holds `path`'s content for reading in this run: its staged temporary
/// when `path` was written earlier in the same run, else `path` itself.
std::string staged_name(const std::string& path);

/// Refuses, before anything opens it, an input that does not exist or is not a regular
/// file (a directory, FIFO, socket or device): IoError naming the file.
void check_input_file(const std::string& path);

/// Refuses an output path whose directory does not exist or that is itself a directory
/// (IoError naming it), so that a verb can fail before its expensive work.
void check_output_path(const std::string& path);

/// Writes a file atomically through `write`, which fills the stream.
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// Reads a whole file into memory; throws IoError naming the file if it cannot.
std::string read_file(const std::string& path);

/// Lower-case extension of a path without the dot ("mesh.VTU" -> "vtu"); "" if none.
std::string extension_of(const std::string& path);

} // namespace ecgtwin
