#pragma once
// A stable least-significant-digit radix sort by an unsigned integer key: for the serial
// sorts of the planner's hot path (edge uses while validating a mesh, the normal-line grid's
// voxel visits, proposal lists), where std::sort cost milliseconds of single-threaded time on
// a 16k-triangle mesh (BENCHMARKS.md, issue 17, fifth round).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace grasp::geometry {

/// Sorts `items` by key(item) (a std::uint64_t whose set bits lie below `key_bits`, 0 to 64),
/// stably: items of equal keys keep their order. Passes of 11 bits: three for a 33-bit key.
template <typename T, typename KeyFn>
void RadixSortBy(std::vector<T>* items, int key_bits, KeyFn key) {
  constexpr int kDigit = 11;
  constexpr std::uint64_t kMask = (std::uint64_t{1} << kDigit) - 1;
  std::vector<T> other(items->size());
  std::vector<std::size_t> start(std::size_t{1} << kDigit);
  for (int shift = 0; shift < key_bits; shift += kDigit) {
    std::fill(start.begin(), start.end(), 0);
    for (const T& item : *items) ++start[(key(item) >> shift) & kMask];
    std::size_t sum = 0;
    for (std::size_t& count : start) {
      const std::size_t c = count;
      count = sum;
      sum += c;
    }
    for (const T& item : *items) other[start[(key(item) >> shift) & kMask]++] = item;
    items->swap(other);
  }
}

/// The number of bits that hold every value in [0, largest].
inline int BitsFor(std::uint64_t largest) {
  int bits = 1;
  while (bits < 64 && (largest >> bits) != 0) ++bits;
  return bits;
}

}  // namespace grasp::geometry
