// The Gmsh C++ API calls of the remesher (remesh/fill.cpp), defined here and forwarded to
// libgmsh, which is opened with dlopen on the first call. libgmsh needs about 90 shared
// libraries (OpenCASCADE, FLTK, X11, OpenGL, image codecs): linked directly, every
// ecgtwin process would load them at start-up, whatever its verb. The symbols are those of
// gmsh.h (Gmsh 4.8, Debian 12), looked up by their mangled names; a call whose signature
// differs from these definitions fails to link, and a library without a symbol throws.
// Without Gmsh (ECGTWIN_WITH_GMSH=OFF) nothing here is built: remesh/fill.cpp refuses first.
#ifdef ECGTWIN_WITH_GMSH
#include "core/errors.h"

#include <dlfcn.h>
#include <gmsh.h>
#include <string>

namespace {

void* gmsh_library() {
  static void* handle = dlopen(ECGTWIN_GMSH_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw ecgtwin::AlgorithmError(std::string("Gmsh: cannot load " ECGTWIN_GMSH_SONAME ": ") +
                                  (why ? why : "unknown error"));
  }
  return handle;
}

template <class Function>
Function* gmsh_symbol(const char* mangled) {
  void* address = dlsym(gmsh_library(), mangled);
  if (address == nullptr)
    throw ecgtwin::AlgorithmError(std::string("Gmsh: " ECGTWIN_GMSH_SONAME " has no symbol ") + mangled);
  return reinterpret_cast<Function*>(address);
}

using Sizes = std::vector<std::size_t>;
using Ints = std::vector<int>;
using Doubles = std::vector<double>;

} // namespace

namespace gmsh {

void initialize(int argc, char** argv, const bool readConfigFiles) {
  static auto* real = gmsh_symbol<void(int, char**, bool)>("_ZN4gmsh10initializeEiPPcb");
  real(argc, argv, readConfigFiles);
}

void finalize() {
  static auto* real = gmsh_symbol<void()>("_ZN4gmsh8finalizeEv");
  real();
}

void option::setNumber(const std::string& name, const double value) {
  static auto* real = gmsh_symbol<void(const std::string&, double)>(
      "_ZN4gmsh6option9setNumberERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEEd");
  real(name, value);
}

void model::add(const std::string& name) {
  static auto* real = gmsh_symbol<void(const std::string&)>(
      "_ZN4gmsh5model3addERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEE");
  real(name);
}

int model::addDiscreteEntity(const int dim, const int tag, const Ints& boundary) {
  static auto* real = gmsh_symbol<int(int, int, const Ints&)>(
      "_ZN4gmsh5model17addDiscreteEntityEiiRKSt6vectorIiSaIiEE");
  return real(dim, tag, boundary);
}

int model::geo::addSurfaceLoop(const Ints& surfaceTags, const int tag) {
  static auto* real = gmsh_symbol<int(const Ints&, int)>(
      "_ZN4gmsh5model3geo14addSurfaceLoopERKSt6vectorIiSaIiEEi");
  return real(surfaceTags, tag);
}

int model::geo::addVolume(const Ints& shellTags, const int tag) {
  static auto* real = gmsh_symbol<int(const Ints&, int)>(
      "_ZN4gmsh5model3geo9addVolumeERKSt6vectorIiSaIiEEi");
  return real(shellTags, tag);
}

void model::geo::synchronize() {
  static auto* real = gmsh_symbol<void()>("_ZN4gmsh5model3geo11synchronizeEv");
  real();
}

void model::mesh::addNodes(const int dim, const int tag, const Sizes& nodeTags,
                           const Doubles& coord, const Doubles& parametricCoord) {
  static auto* real = gmsh_symbol<void(int, int, const Sizes&, const Doubles&, const Doubles&)>(
      "_ZN4gmsh5model4mesh8addNodesEiiRKSt6vectorImSaImEERKS2_IdSaIdEESA_");
  real(dim, tag, nodeTags, coord, parametricCoord);
}

void model::mesh::addElementsByType(const int tag, const int elementType, const Sizes& elementTags,
                                    const Sizes& nodeTags) {
  static auto* real = gmsh_symbol<void(int, int, const Sizes&, const Sizes&)>(
      "_ZN4gmsh5model4mesh17addElementsByTypeEiiRKSt6vectorImSaImEES6_");
  real(tag, elementType, elementTags, nodeTags);
}

void model::mesh::generate(const int dim) {
  static auto* real = gmsh_symbol<void(int)>("_ZN4gmsh5model4mesh8generateEi");
  real(dim);
}

void model::mesh::getNodes(Sizes& nodeTags, Doubles& coord, Doubles& parametricCoord, const int dim,
                           const int tag, const bool includeBoundary, const bool returnParametricCoord) {
  static auto* real = gmsh_symbol<void(Sizes&, Doubles&, Doubles&, int, int, bool, bool)>(
      "_ZN4gmsh5model4mesh8getNodesERSt6vectorImSaImEERS2_IdSaIdEES8_iibb");
  real(nodeTags, coord, parametricCoord, dim, tag, includeBoundary, returnParametricCoord);
}

void model::mesh::getElementsByType(const int elementType, Sizes& elementTags, Sizes& nodeTags,
                                    const int tag, const std::size_t task, const std::size_t numTasks) {
  static auto* real = gmsh_symbol<void(int, Sizes&, Sizes&, int, std::size_t, std::size_t)>(
      "_ZN4gmsh5model4mesh17getElementsByTypeEiRSt6vectorImSaImEES5_imm");
  real(elementType, elementTags, nodeTags, tag, task, numTasks);
}

} // namespace gmsh
#endif // ECGTWIN_WITH_GMSH
