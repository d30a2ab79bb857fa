// assimp 5.2 as Debian builds it checks its own invariants with ai_assert, and the library's
// handler for a failed one aborts the process. Malformed files reach them (found by
// fuzz_mesh_import: an OFF face with a garbage vertex count fails an assert in the
// triangulation step), so a bad file would kill a tool instead of being reported. This
// definition takes the place of the library's (ELF symbol interposition: the executable's
// definition wins) and throws instead; Importer::ReadFile() catches it, frees the scene and
// returns none, and the loader reports the file as one assimp cannot read.
//
// It is linked into the tools, the fuzz targets and the tests that need it (an OBJECT
// library, so that the definition is in the executable), not into the installed geometry
// library: replacing a handler of a host program's assimp is the host's decision.
// tests/apps/isolated_import_test.cc checks that such a file is an error, not an abort.
#include <stdexcept>
#include <string>

namespace Assimp {
void aiAssertViolation(const char* expression, const char* file, int line) {
  throw std::runtime_error(std::string("assimp's check failed: ") + expression + " (" + file + ":" +
                           std::to_string(line) + ")");
}
}  // namespace Assimp
