#pragma once
/// @file
/// The heap of a planning process (the tools and bench/mesh_floor): fewer, larger page
/// faults. Linked into executables only (an OBJECT library), never the installed modules: how
/// a host program's allocator behaves is the host's decision.

namespace grasp::io {

/// The main heap's first kReservedHeapBytes, advised for transparent huge pages.
inline constexpr long kReservedHeapBytes = 32L << 20;

/// Sets glibc's allocator for one planning run; call it first in main(), before any thread
/// starts:
///  - blocks under 32 MiB come from the heap, and the heap keeps up to 64 MiB of free memory
///    at its top (M_MMAP_THRESHOLD, M_TRIM_THRESHOLD, M_TOP_PAD): what one stage frees the
///    next reuses, instead of giving it back and faulting it in again (glibc maps blocks
///    from 128 KiB at first);
///  - the first kReservedHeapBytes of the heap are reserved at once and advised for
///    transparent huge pages (madvise MADV_HUGEPAGE), so that where the kernel's THP mode is
///    "madvise" (Debian's default) a fault maps 2 MiB instead of 4 KiB.
/// Threads other than the main one keep arenas of their own (one arena for all made the
/// site stage's allocations contend for its lock). A small-page fault costs about 15 µs on
/// the project's virtual machines and a 16k-triangle plan touches about 26 MB; plans ran
/// 15-20 % faster (BENCHMARKS.md, issue 17), with the same results. Memory no block uses
/// stays unallocated; a huge page rounds the resident size of what is used up to 2 MiB
/// (16k plans: +1 MiB of peak). Under a sanitizer (its own allocator) it does nothing.
/// Returns whether the huge-page advice was taken.
bool ConfigureProcessHeap();

}  // namespace grasp::io
