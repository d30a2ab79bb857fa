// grasp-bench's datasets: recursive listing in path order, list files, shards.
#include "apps/bench_dataset.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace grasp::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

/// A fresh directory under the test's temporary directory.
fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("grasp_bench_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(BenchDatasetTest, DirectoryIsListedRecursivelyInPathOrderAndListsResolveRelativePaths) {
  const fs::path dir = TempDir("dataset");
  fs::create_directories(dir / "sub");
  for (const char* name : {"b.obj", "a.STL", "sub/c.ply", "notes.txt", "texture.png"}) std::ofstream(dir / name) << "x";
  std::vector<std::string> names;
  for (const DatasetEntry& e : ListDataset(dir.string())) names.push_back(e.name);
  EXPECT_EQ(names, (std::vector<std::string>{"a.STL", "b.obj", "sub/c.ply"}));

  std::ofstream(dir / "list.txt") << "# meshes\nsub/c.ply\n\n  b.obj  \n" << (dir / "a.STL").string() << "\n";
  const std::vector<DatasetEntry> listed = ListDataset((dir / "list.txt").string());
  ASSERT_EQ(listed.size(), 3u);
  EXPECT_EQ(listed[0].name, "sub/c.ply");
  EXPECT_EQ(fs::path(listed[1].path), dir / "b.obj");
  EXPECT_EQ(listed[2].path, (dir / "a.STL").string());

  std::ofstream(dir / "twice.txt") << "b.obj\nb.obj\n";
  EXPECT_THAT([&] { ListDataset((dir / "twice.txt").string()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("twice.txt:2: 'b.obj' is listed twice")));
  fs::create_directories(dir / "empty");
  EXPECT_THAT([&] { ListDataset((dir / "empty").string()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("no mesh file")));
  EXPECT_THAT([&] { ListDataset((dir / "missing").string()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("missing: no such file")));
}

TEST(BenchDatasetTest, ShardsTakeEveryMeshOnceAndBalance) {
  for (int n = 1; n <= 5; ++n) {
    std::vector<int> taken(23, 0), per_shard;
    for (int k = 1; k <= n; ++k) {
      const Shard shard = ParseShard(std::to_string(k) + "/" + std::to_string(n));
      int count = 0;
      for (long i = 0; i < 23; ++i)
        if (shard.Takes(i)) ++taken[i], ++count;
      per_shard.push_back(count);
    }
    for (int t : taken) EXPECT_EQ(t, 1);
    EXPECT_LE(*std::max_element(per_shard.begin(), per_shard.end()) -
                  *std::min_element(per_shard.begin(), per_shard.end()),
              1);
  }
  for (const char* bad : {"0/2", "3/2", "1", "a/b", "1/2x", "-1/2"})
    EXPECT_THAT([&] { ParseShard(bad); }, ThrowsMessage<std::invalid_argument>(HasSubstr(bad)));
}

}  // namespace
}  // namespace grasp::io
