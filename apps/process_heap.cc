#include "apps/process_heap.h"

#include <malloc.h>
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define GRASP_UNDER_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define GRASP_UNDER_SANITIZER 1
#endif
#endif

namespace grasp::io {

bool ConfigureProcessHeap() {
#ifdef GRASP_UNDER_SANITIZER
  return false;
#else
  // One block of the reserved size, from the heap (the mmap threshold above it for the
  // moment), grows the heap by it; freed, it stays the heap's top, and the pages of its
  // aligned interior keep the advice for whatever is allocated there later.
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(2 * kReservedHeapBytes));
  mallopt(M_TOP_PAD, static_cast<int>(kReservedHeapBytes));
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(2 * kReservedHeapBytes));
  void* block = std::malloc(static_cast<std::size_t>(kReservedHeapBytes));
  bool advised = false;
  if (block != nullptr) {
    constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
    const std::uintptr_t at = reinterpret_cast<std::uintptr_t>(block);
    const std::uintptr_t begin = (at + kHugePage - 1) & ~(kHugePage - 1);
    const std::uintptr_t end = (at + static_cast<std::uintptr_t>(kReservedHeapBytes)) & ~(kHugePage - 1);
    advised = end > begin && madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) == 0;
    std::free(block);
  }
  // Blocks of 32 MiB and more (a 1M-triangle mesh's arrays) are mapped and unmapped on their
  // own, as glibc's default does at most: kept in the heap, they stayed resident after use.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  return advised;
#endif
}

}  // namespace grasp::io
