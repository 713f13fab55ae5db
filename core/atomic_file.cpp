#include "core/atomic_file.h"

#include "core/errors.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace ecgtwin {

namespace {

/// The staging of the running verb: target -> finished temporary, in commit order.
struct Staged {
  std::mutex mutex;
  bool active = false;
  std::vector<std::pair<std::string, std::string>> files;
};
Staged& staged() {
  static Staged s;
  return s;
}

std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

/// Hands a finished temporary to the staging; false if no staging is active.
bool stage(const std::string& path, const std::string& tmp) {
  Staged& s = staged();
  std::lock_guard<std::mutex> lock(s.mutex);
  if (!s.active) return false;
  for (auto& [target, old_tmp] : s.files)
    if (target == path) { // written twice in one run: the later content wins
      std::remove(old_tmp.c_str());
      old_tmp = tmp;
      return true;
    }
  s.files.emplace_back(path, tmp);
  return true;
}

std::string parent_directory(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

} // namespace

OutputStaging::OutputStaging() {
  Staged& s = staged();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.active = true;
  s.files.clear();
}

OutputStaging::~OutputStaging() {
  Staged& s = staged();
  std::lock_guard<std::mutex> lock(s.mutex);
  for (const auto& f : s.files) std::remove(f.second.c_str());
  s.files.clear();
  s.active = false;
}

void OutputStaging::commit() {
  Staged& s = staged();
  std::lock_guard<std::mutex> lock(s.mutex);
  // Every rename must be possible before the first is made: a target that is a directory
  // would otherwise fail half-way and leave the earlier outputs in place.
  for (const auto& f : s.files) {
    struct stat st {};
    if (::stat(f.first.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      throw IoError(f.first + ": is a directory; cannot write the output there");
  }
  while (!s.files.empty()) {
    const auto [target, tmp] = s.files.front();
    if (std::rename(tmp.c_str(), target.c_str()) != 0)
      throw IoError(target + ": cannot rename temporary file into place: " + std::strerror(errno));
    s.files.erase(s.files.begin());
  }
  s.active = false;
}

std::string staged_name(const std::string& path) {
  Staged& s = staged();
  std::lock_guard<std::mutex> lock(s.mutex);
  for (const auto& [target, tmp] : s.files)
    if (target == path) return tmp;
  return path;
}

void check_input_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw IoError(path + ": cannot open: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw IoError(path + ": is a directory, not a file");
  if (!S_ISREG(st.st_mode))
    throw IoError(path + ": not a regular file (a FIFO, socket or device is not read)");
}

void check_output_path(const std::string& path) {
  struct stat st {};
  if (path.empty()) throw IoError("an output file name is empty");
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw IoError(path + ": is a directory; give an output file name");
  const std::string dir = parent_directory(path);
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw IoError(path + ": cannot write: directory '" + dir + "' does not exist");
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(temporary_name(path_)) {
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw IoError(path_ + ": cannot open for writing: " + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
}

void AtomicFile::commit() {
  out_.flush();
  const bool good = static_cast<bool>(out_);
  out_.close();
  if (!good || out_.fail()) throw IoError(path_ + ": write failed (disk full?)");
  if (stage(path_, tmp_)) {
    committed_ = true; // the staging owns the temporary now
    return;
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw IoError(path_ + ": cannot rename temporary file into place: " + std::strerror(errno));
  committed_ = true;
}

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  AtomicFile file(path);
  write(file.stream());
  file.commit();
}

std::string read_file(const std::string& path) {
  const std::string source = staged_name(path);
  if (source == path) check_input_file(path);
  std::ifstream in(source, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open: " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw IoError(path + ": cannot read (not a regular file?)");
  std::string data(static_cast<size_t>(size), '\0');
  in.seekg(0);
  in.read(data.data(), size);
  if (!in) throw IoError(path + ": read failed");
  return data;
}

std::string extension_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

} // namespace ecgtwin
