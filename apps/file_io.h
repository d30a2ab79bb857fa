#pragma once
/// @file
/// Reading input files and writing output files safely: an output is written to a
/// temporary file beside it and renamed into place, so a reader never sees half of it.

#include <string>

namespace grasp::io {

/// The whole file as bytes.
/// @throws std::invalid_argument naming the path when it is a directory or unreadable.
std::string ReadTextFile(const std::string& path);

/// Checks, before any work, that an output file can be written at `path`: its directory
/// exists and is writable, and `path` is not a directory.
/// @throws std::invalid_argument naming the path and the problem (bad input: exit 2).
void CheckOutputPath(const std::string& path);

/// Writes `text` to `path` atomically (a temporary file in the same directory, flushed,
/// then renamed over `path`). On failure the old file, if any, is left untouched and the
/// temporary file is removed. SIGINT, SIGTERM and SIGHUP are held back until it is done,
/// so an interrupt leaves the old file or the new one, never a partial one or a temporary.
/// @throws std::runtime_error naming the path.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace grasp::io
