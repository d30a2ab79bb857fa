#pragma once
/// @file
/// grasp-bench's datasets: which mesh files a run covers, in a fixed order, and the
/// deterministic share of them one shard of a split run takes.

#include <string>
#include <vector>

namespace grasp::io {

struct DatasetEntry {
  std::string name;  ///< relative to the dataset directory, or as listed: the row's `file`.
  std::string path;  ///< where to open it.
};

/// The meshes of a dataset, in a fixed order that every machine sharing the dataset agrees on:
/// - a directory: every file under it (recursively) whose extension assimp imports,
///   sorted by relative path;
/// - a file assimp imports: that one mesh;
/// - any other file: a list, one path per line (relative paths from the list's directory;
///   blank lines and lines starting with '#' skipped), in the list's order.
/// With `include` (a shell pattern, fnmatch(3), e.g. "ycb_*.obj"), only the meshes whose
/// name matches.
/// @throws std::invalid_argument naming the path when it is missing or unreadable, when a
///   list names a path twice, or when the dataset has no mesh (that matches).
std::vector<DatasetEntry> ListDataset(const std::string& path, const std::string& include = "");

/// Shard K of N (1 ≤ K ≤ N) takes the meshes whose listing index i has i mod N = K − 1:
/// balanced to one mesh, and the N shards together take every mesh once.
struct Shard {
  int k{1};
  int n{1};
  bool Takes(long index) const { return index % n == k - 1; }
  std::string ToString() const { return std::to_string(k) + "/" + std::to_string(n); }
};

/// Parses "K/N".
/// @throws std::invalid_argument naming the value unless 1 ≤ K ≤ N.
Shard ParseShard(const std::string& text);

}  // namespace grasp::io
