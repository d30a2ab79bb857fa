// Import in a child process (apps/isolated_import.h) and assimp's assert handler replaced
// (apps/assimp_assert.cc, linked into this test as into the tools): malformed files that
// crash, abort or hang assimp 5.2 are errors naming the file.
#include "apps/isolated_import.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/temp_dir.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace grasp::io {
namespace {

using geometry::LoadedMesh;
using geometry::LoadMesh;
using geometry::MeshLoadOptions;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

/// A directory for the test's files.
struct TempDir : grasp::testing::TempDir {
  TempDir() : grasp::testing::TempDir("isolated_import_test") {}
};

/// An OFF face whose vertex count is garbage: it fails one of assimp's own asserts, which
/// aborts the process without the replaced handler (fuzz_mesh_import).
const std::string kAssertOff("OFF\n4 4 6\n0 0 0\n0.05 0 0\n0 0.05 0\n0 0 0.05\n3 0 \x01\0\0\0\0\0\x10" "21 3\n"
                             "3 0 3 2\n3 1 2 3\n",
                             75);

/// An OFF file on which the importer of assimp 5.2 (Debian 12) crashes (fuzz_mesh_import).
const std::string kSegvOff(
    "\x4f\x46\x46\x0a\x34\x20\x34\x20\x36\x0a\x30\x20\x30\x20\x30\x0a\x30\x2e\x30\x35\x20\x30\x20\x30"
    "\x0a\x30\x20\x30\x2e\x30\x35\x20\x30\x35\x20\x30\x20\x30\x0a\x30\x20\x30\x2e\x30\x35\x20\x30\x0a"
    "\x30\x20\x30\x20\x30\x2e\x20\x30\x20\x33\x20\x53\x74\x39\x65\x78\x63\x65\x70\x74\x69\x6f\x6e\x30"
    "\x20\x32\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x30\x0a\x30\x20\x6d\x74\x6c\x6c\x69"
    "\x62\x20\x03\x4f\x46\x46\x0a\x34\x20\x34\x20\x36\x0a\x30\x20\x30\x20\x30\x0a\x30\x2e\x30\x35\x20"
    "\x30\x20\x30\xe3\x0a\x30\x20\x30\x2e\x30\x35\x20\x30\x0a\x30\x20\x30\x20\x30\x2e\x30\x35\x0a\x33"
    "\x20\x30\x20\x32\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e"
    "\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x20\x31\x0a\x33"
    "\x20\x30\x20\x31\x33\x20\x30\x20\x32\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x4e\x31\x30\x5f\x5f\x63\x78"
    "\x78\x61\x62\x69\x76\x31\x32\x30\x5f\x5f\x73\x69\x5f\x61\x6c\x61\x73\x73\x5f\x74\x79\x70\x65\x5f"
    "\x69\x6e\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00"
    "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x0e\x0e\x20\x33\x0a\x33\x20"
    "\x30\x20\x33\x28\x32\x0a\x35\x20\x31\x20\x32\x20\x33\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e\x0e"
    "\x0e\x0e\x0e\x0e\x0e\x20\x31\x0a\x33\x20\x30\x20\x31\x20\x0a\x33\x0a\x33\x22\x30\x20\x33\x20\x31"
    "\x0a\x33\x20\x31\x20\x22\x20\x33\x0a",
    345);

TEST(IsolatedImportTest, GivesTheSameMeshAndTurnsImporterCrashesIntoErrors) {
  const std::string mustard = std::string(GRASP_SHARED_MESHES) + "/ycb_006_mustard_bottle.obj";
  MeshLoadOptions options;
  options.scale_to_m = 0.5;
  const LoadedMesh a = LoadMeshIsolated(mustard, options), b = LoadMesh(mustard, options);
  EXPECT_EQ(a.mesh.V, b.mesh.V);
  EXPECT_EQ(a.mesh.F, b.mesh.F);
  EXPECT_EQ(a.report.meshes, b.report.meshes);
  EXPECT_EQ(a.report.duplicate_vertices, b.report.duplicate_vertices);
  EXPECT_EQ(a.report.warnings, b.report.warnings);
  // The importer's own errors come back as they are.
  TempDir dir;
  EXPECT_THAT([&] { LoadMeshIsolated(dir.Write("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n")); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("lines.obj: the scene has only points or lines")));
  EXPECT_THAT([&] { LoadMeshIsolated(dir.Write("garbage.stl", "solid x\n facet normal 0 0 1\n  outer loop\n")); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("garbage.stl: cannot import: ")));
  // A PLY header cut before end_header: assimp 5.2 loops forever on it. The child is
  // stopped at the import timeout.
  EXPECT_THAT([&] { LoadMeshIsolated(dir.Write("hang.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"), {}, 0.5); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("hang.ply: cannot import: assimp's importer did not finish in 0.5 s")));
  // An OFF file on which assimp 5.2 reads out of bounds and dies (fuzz_mesh_import): the
  // child dies, the caller gets an error naming the file.
  EXPECT_THAT([&] { LoadMeshIsolated(dir.Write("segv.off", kSegvOff)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("segv.off: cannot import: assimp's importer crashed")));
}

TEST(IsolatedImportTest, AnAssimpAssertIsAnErrorNotAnAbort) {
  // In this process (the handler throws, the importer gives no scene) and in the child.
  TempDir dir;
  EXPECT_THAT([&] { LoadMesh(dir.Write("assert.off", kAssertOff)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("assert.off: cannot import: assimp's check failed")));
  EXPECT_THAT([&] { geometry::LoadMeshFromMemory(kAssertOff.data(), kAssertOff.size(), "off", "memory.off"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("memory.off: cannot import: assimp's check failed")));
  EXPECT_THAT([&] { LoadMeshFromMemoryIsolated(kAssertOff.data(), kAssertOff.size(), "off", "child.off"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("child.off: cannot import: assimp's check failed")));
}

}  // namespace
}  // namespace grasp::io
