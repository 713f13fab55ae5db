#include "core/huge_pages.h"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace ecgtwin {

void advise_huge_pages(void* p, std::size_t bytes) {
#if defined(MADV_HUGEPAGE)
  const std::uintptr_t page = 4096, a = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t start = (a + page - 1) & ~(page - 1), end = (a + bytes) & ~(page - 1);
  if (bytes >= (std::size_t(2) << 20) && end > start) ::madvise(reinterpret_cast<void*>(start), end - start, MADV_HUGEPAGE);
#else
  (void)p, (void)bytes;
#endif
}

} // namespace ecgtwin
