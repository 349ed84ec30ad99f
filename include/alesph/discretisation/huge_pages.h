#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#  include <sys/mman.h>
#endif

namespace alesph
{
  namespace memory
  {
    /**
     * Ask the kernel to back [p, p + bytes) with transparent huge pages
     * (madvise(MADV_HUGEPAGE), for the 2 MiB-aligned part of the range; a
     * no-op elsewhere than on Linux and for ranges under 4 MiB). On this
     * project's machines a first touch of fresh memory costs about 4 ns per
     * byte with 4 KiB pages and 0.1 ns with 2 MiB pages
     * (doc/large_runs.md): the set-up of a large graph is dominated by it
     * unless the big arrays are on huge pages.
     */
    inline void
    advise_huge_pages(void *p, const std::size_t bytes)
    {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
      constexpr std::uintptr_t huge = std::uintptr_t(1) << 21;
      if (p == nullptr || bytes < 2 * huge)
        return;
      const std::uintptr_t begin = reinterpret_cast<std::uintptr_t>(p);
      const std::uintptr_t first = (begin + huge - 1) & ~(huge - 1);
      const std::uintptr_t last  = (begin + bytes) & ~(huge - 1);
      if (last > first)
        madvise(reinterpret_cast<void *>(first), last - first, MADV_HUGEPAGE);
#else
      (void)p;
      (void)bytes;
#endif
    }

    /**
     * Reserve room for @p n entries in an empty @p v and advise huge pages
     * for it, before anything is written (resize() or push_back() then
     * touch the memory on huge pages).
     */
    template <typename T>
    inline void
    reserve_huge(std::vector<T> &v, const std::size_t n)
    {
      if (v.capacity() >= n)
        return;
      v.reserve(n);
      advise_huge_pages(v.data(), n * sizeof(T));
    }
  } // namespace memory
} // namespace alesph
