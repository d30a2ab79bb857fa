#include "apps/isolated_import.h"

#include "geometry/obj_import.h"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace grasp::io {
namespace {

[[noreturn]] void Fail(const std::string& name, const std::string& what) {
  throw std::invalid_argument(name + ": " + what);
}

// The child's answer on the pipe: a status byte, then the error text or the soup.
enum : char { kSoupOk = 0, kSoupError = 1 };

bool WriteAll(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

template <typename T>
bool Take(const std::string& bytes, std::size_t* at, T* out, std::size_t count = 1) {
  if (count == 0) return true;  // (an empty vector's data() may be null: no memcpy)
  if (bytes.size() - *at < sizeof(T) * count) return false;
  std::memcpy(static_cast<void*>(out), bytes.data() + *at, sizeof(T) * count);  // fixed-size Eigen vectors are plain doubles/ints
  *at += sizeof(T) * count;
  return true;
}

/// Runs `import` (assimp) in a forked child and returns its soup.
/// @throws std::invalid_argument naming the file for an import error or a crashed child.
geometry::TriangleSoup ImportIsolated(const std::string& name, double timeout,
                                      const std::function<geometry::TriangleSoup()>& import) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error(name + ": cannot create a pipe: " + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    throw std::runtime_error(name + ": cannot start the import process: " + std::strerror(errno));
  }
  if (pid == 0) {  // the child: import, send, exit without running the parent's cleanup
    close(fds[0]);
    // Die of a fault plainly, for the parent to report: handlers the parent installed (a
    // fuzzer's, a sanitizer's, a crash reporter's) are not for the importer's faults.
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) signal(sig, SIG_DFL);
    std::string message;
    try {
      const geometry::TriangleSoup soup = import();
      const char status = kSoupOk;
      const std::uint64_t counts[4] = {static_cast<std::uint64_t>(soup.meshes),
                                       static_cast<std::uint64_t>(soup.points_and_lines),
                                       soup.points.size(), soup.faces.size()};
      const bool sent = WriteAll(fds[1], &status, 1) && WriteAll(fds[1], counts, sizeof counts) &&
                        WriteAll(fds[1], soup.points.data(), soup.points.size() * sizeof(Eigen::Vector3d)) &&
                        WriteAll(fds[1], soup.faces.data(), soup.faces.size() * sizeof(Eigen::Vector3i));
      _exit(sent ? 0 : 4);
    } catch (const std::exception& e) {
      message = e.what();
    } catch (...) {
      message = name + ": cannot import: unknown error";
    }
    const char status = kSoupError;
    const std::uint64_t length = message.size();
    const bool sent = WriteAll(fds[1], &status, 1) && WriteAll(fds[1], &length, sizeof length) &&
                      WriteAll(fds[1], message.data(), message.size());
    _exit(sent ? 0 : 4);
  }
  close(fds[1]);
  std::string bytes;
  char buffer[1 << 16];
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>(timeout));
  bool timed_out = false;
  for (;;) {
    const double left = std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
    pollfd ready{fds[0], POLLIN, 0};
    const int polled = left > 0 ? poll(&ready, 1, static_cast<int>(std::ceil(1000 * left))) : 0;
    if (polled < 0 && errno == EINTR) continue;
    if (polled == 0) {
      timed_out = true;
      kill(pid, SIGKILL);
      break;
    }
    const ssize_t n = read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    std::ostringstream out;
    out << "cannot import: assimp's importer did not finish in " << timeout
        << " s and was stopped (a malformed file can make it loop forever)";
    Fail(name, out.str());
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string how = WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status)) : "exit code " +
                                                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    if (WIFSIGNALED(status)) {
      if (const char* what = sigdescr_np(WTERMSIG(status))) how += std::string(" (") + what + ")";
    }
    Fail(name, "cannot import: assimp's importer crashed on this file (" + how +
                   "): it is malformed, or a variant the importer mishandles");
  }
  std::size_t at = 0;
  char kind = 0;
  if (!Take(bytes, &at, &kind)) Fail(name, "cannot import: the import process sent nothing");
  if (kind == kSoupError) {
    std::uint64_t length = 0;
    Take(bytes, &at, &length);
    throw std::invalid_argument(bytes.substr(at, static_cast<std::size_t>(length)));
  }
  std::uint64_t counts[4] = {0, 0, 0, 0};
  geometry::TriangleSoup soup;
  bool whole = Take(bytes, &at, counts, 4);
  soup.meshes = static_cast<int>(counts[0]);
  soup.points_and_lines = static_cast<int>(counts[1]);
  soup.points.resize(whole ? counts[2] : 0);
  soup.faces.resize(whole ? counts[3] : 0);
  whole = whole && Take(bytes, &at, soup.points.data(), soup.points.size()) &&
          Take(bytes, &at, soup.faces.data(), soup.faces.size()) && at == bytes.size();
  if (!whole) Fail(name, "cannot import: the import process sent a short answer");
  return soup;
}

double Timeout(double timeout, std::size_t bytes) {
  return timeout > 0 ? timeout : 30.0 + 2.0 * static_cast<double>(bytes) / 1e6;
}

}  // namespace

geometry::LoadedMesh LoadMeshIsolated(const std::string& path, const geometry::MeshLoadOptions& options,
                                      double timeout) {
  if (geometry::IsObjFormat(std::filesystem::path(path).extension().string())) return geometry::LoadMesh(path, options);
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  const geometry::TriangleSoup soup = ImportIsolated(path, Timeout(timeout, ec ? 0 : static_cast<std::size_t>(bytes)),
                                                     [&] { return geometry::ImportTriangleSoup(path, options); });
  return geometry::MeshFromTriangleSoup(soup, path);
}

geometry::LoadedMesh LoadMeshFromMemoryIsolated(const void* data, std::size_t size, const std::string& format_hint,
                                                const std::string& name, const geometry::MeshLoadOptions& options,
                                                double timeout) {
  if (geometry::IsObjFormat(format_hint)) return geometry::LoadMeshFromMemory(data, size, format_hint, name, options);
  const geometry::TriangleSoup soup = ImportIsolated(name, Timeout(timeout, size), [&] {
    return geometry::ImportTriangleSoupFromMemory(data, size, format_hint, name, options);
  });
  return geometry::MeshFromTriangleSoup(soup, name);
}

}  // namespace grasp::io
