#include "apps/bench_dataset.h"

#include <fnmatch.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "apps/file_io.h"
#include "geometry/mesh_loader.h"

namespace grasp::io {
namespace fs = std::filesystem;

namespace {

std::vector<DatasetEntry> ListAll(const std::string& path) {
  std::error_code ec;
  std::vector<DatasetEntry> entries;
  if (!fs::exists(path, ec)) throw std::invalid_argument(path + ": no such file or directory");
  if (fs::is_directory(path, ec)) {
    fs::recursive_directory_iterator it(path, fs::directory_options::skip_permission_denied, ec), end;
    if (ec) throw std::invalid_argument(path + ": cannot list the directory: " + ec.message());
    for (; it != end; it.increment(ec)) {
      if (ec) throw std::invalid_argument(path + ": cannot list the directory: " + ec.message());
      if (!it->is_regular_file(ec) || !geometry::IsImportableMeshFile(it->path().string())) continue;
      entries.push_back({fs::relative(it->path(), path).generic_string(), it->path().string()});
    }
    std::sort(entries.begin(), entries.end(),
              [](const DatasetEntry& a, const DatasetEntry& b) { return a.name < b.name; });
    if (entries.empty()) throw std::invalid_argument(path + ": no mesh file that assimp imports under the directory");
    return entries;
  }
  if (geometry::IsImportableMeshFile(path)) return {{fs::path(path).filename().string(), path}};
  const std::string text = ReadTextFile(path);
  const fs::path base = fs::path(path).parent_path();
  std::set<std::string> seen;
  std::size_t begin = 0, line = 0;
  while (begin < text.size()) {
    ++line;
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string name = text.substr(begin, end - begin);
    begin = end + 1;
    while (!name.empty() && (name.back() == '\r' || name.back() == ' ' || name.back() == '\t')) name.pop_back();
    name.erase(0, name.find_first_not_of(" \t"));
    if (name.empty() || name[0] == '#') continue;
    if (name.find('\0') != std::string::npos)
      throw std::invalid_argument(path + ":" + std::to_string(line) + ": not a text list of mesh paths");
    if (!seen.insert(name).second)
      throw std::invalid_argument(path + ":" + std::to_string(line) + ": '" + name + "' is listed twice");
    const fs::path p(name);
    entries.push_back({name, p.is_absolute() ? name : (base / p).string()});
  }
  if (entries.empty()) throw std::invalid_argument(path + ": the list names no mesh file");
  return entries;
}

}  // namespace

std::vector<DatasetEntry> ListDataset(const std::string& path, const std::string& include) {
  std::vector<DatasetEntry> entries = ListAll(path);
  if (include.empty()) return entries;
  entries.erase(std::remove_if(entries.begin(), entries.end(),
                               [&](const DatasetEntry& e) { return fnmatch(include.c_str(), e.name.c_str(), 0) != 0; }),
                entries.end());
  if (entries.empty()) throw std::invalid_argument(path + ": no mesh matches --include '" + include + "'");
  return entries;
}

Shard ParseShard(const std::string& text) {
  Shard s;
  std::size_t used_k = 0, used_n = 0;
  const std::size_t slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    s.k = std::stoi(text.substr(0, slash), &used_k);
    s.n = std::stoi(text.substr(slash + 1), &used_n);
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard " + text + ": expected K/N, e.g. 2/8");
  }
  if (used_k != slash || used_n != text.size() - slash - 1 || s.n < 1 || s.k < 1 || s.k > s.n)
    throw std::invalid_argument("--shard " + text + ": expected K/N with 1 <= K <= N, e.g. 2/8");
  return s;
}

}  // namespace grasp::io
