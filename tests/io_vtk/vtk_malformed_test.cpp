// The malformed VTK corpus (tests/malformed/{vtu,vtp,vtk}/): every file must be refused
// with an IoError/FormatError whose message is one line naming the file, and no crash.
// (tests/malformed/CMakeLists.txt runs the same files through `ecgtwin convert`.)
#include "core/errors.h"
#include "io/read_mesh.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace ecgtwin {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> corpus() {
  std::vector<fs::path> files;
  for (const char* dir : {"vtu", "vtp", "vtk"})
    for (const auto& e : fs::directory_iterator(fs::path(ECGTWIN_SOURCE_DIR) / "tests/malformed" / dir))
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(VtkMalformed, EveryFileRefusedWithOneLineNamingIt) {
  const auto files = corpus();
  ASSERT_GE(files.size(), 12u);
  for (const auto& f : files) {
    const std::string name = f.filename().string();
    const std::string stem = name.substr(0, name.find('.'));
    const bool surface = name.find(".surface.") != std::string::npos;
    std::string message;
    try {
      if (surface) read_surface(f.string());
      else read_mesh(f.string());
      ADD_FAILURE() << name << " was accepted";
      continue;
    } catch (const IoError& e) {
      message = e.what();
    }
    EXPECT_NE(message.find(stem), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    std::printf("%s\n", message.c_str());
  }
}

} // namespace
} // namespace ecgtwin
