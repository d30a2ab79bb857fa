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
///  - every block comes from the heap (M_MMAP_THRESHOLD 256 MiB) of one arena for all
///    threads (M_ARENA_MAX 1), and nothing is given back to the kernel while the process runs
///    (M_TRIM_THRESHOLD 1 GiB, M_TOP_PAD kReservedHeapBytes): what one stage frees the next
///    reuses, instead of returning it and faulting it in again;
///  - the first kReservedHeapBytes of the heap are reserved at once and advised for
///    transparent huge pages (madvise MADV_HUGEPAGE), so that where the kernel's THP mode is
///    "madvise" (Debian's default) the kernel maps 2 MiB at a fault instead of 4 KiB.
/// A small-page fault costs about 15 µs on the project's virtual machines (BENCHMARKS.md,
/// issue 17), and a 16k-triangle plan touches about 26 MB: this took a quarter of a plan's
/// wall time. It changes no result. Memory the heap does not touch stays unallocated; a
/// huge page rounds the resident size of what it does touch up to 2 MiB. Under a sanitizer
/// (its own allocator) it does nothing. Returns whether the huge-page advice was taken.
bool ConfigureProcessHeap();

}  // namespace grasp::io
