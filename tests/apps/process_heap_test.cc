// The tools' heap policy (apps/process_heap.h): blocks below 32 MiB come from the heap, its
// reserved first part is advised for huge pages, and larger blocks are mapped on their own.
// One test, in a process of its own: the policy is process-wide and set once.
#include "apps/process_heap.h"

#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define GRASP_TEST_UNDER_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define GRASP_TEST_UNDER_SANITIZER 1
#endif
#endif

namespace grasp::io {
namespace {

#ifndef GRASP_TEST_UNDER_SANITIZER
/// Bytes in mmapped blocks, and in the main heap, as glibc counts them.
std::size_t MappedBytes() { return mallinfo2().hblkhd; }
std::size_t HeapBytes() { return mallinfo2().arena; }

/// The summed size (kB) of this process's regions advised for huge pages ("hg" in VmFlags).
long AdvisedKilobytes() {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  long size = 0, advised = 0;
  while (std::getline(smaps, line)) {
    if (line.rfind("Size:", 0) == 0) size = std::stol(line.substr(5));
    if (line.rfind("VmFlags:", 0) == 0 && (line + " ").find(" hg ") != std::string::npos) advised += size;
  }
  return advised;
}
#endif

TEST(ProcessHeapTest, SmallBlocksComeFromAnAdvisedHeapAndLargeOnesAreMapped) {
#ifdef GRASP_TEST_UNDER_SANITIZER
  GTEST_SKIP() << "a sanitizer's allocator: the policy does nothing";
#else
  const bool thp = std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled");
  EXPECT_EQ(ConfigureProcessHeap(), thp);
  EXPECT_GE(HeapBytes(), static_cast<std::size_t>(kReservedHeapBytes));
  if (thp) {
    EXPECT_GE(AdvisedKilobytes(), kReservedHeapBytes / 1024 - 2 * 2048);  // less the unaligned ends
  }
  // 16 MiB: from the heap, not mapped (glibc's default maps anything over 128 KiB at first).
  const std::size_t mapped = MappedBytes();
  void* small = std::malloc(16u << 20);
  ASSERT_NE(small, nullptr);
  std::memset(small, 1, 16u << 20);
  EXPECT_EQ(MappedBytes(), mapped);
  // 40 MiB: mapped on its own, and unmapped when freed.
  void* large = std::malloc(40u << 20);
  ASSERT_NE(large, nullptr);
  EXPECT_GE(MappedBytes(), mapped + (40u << 20));
  std::free(large);
  EXPECT_EQ(MappedBytes(), mapped);
  // Freed, the small block stays in the heap for the next allocation (no trim below 64 MiB).
  const std::size_t heap = HeapBytes();
  std::free(small);
  EXPECT_EQ(HeapBytes(), heap);
#endif
}

}  // namespace
}  // namespace grasp::io
