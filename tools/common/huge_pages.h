// Large takes decode into hundreds of MB of fresh memory, and on virtual machines the page
// faults of first touch then dominate: measured here, fresh 4 KB pages fill at 300-400 MB/s,
// transparent huge pages at about 7 GB/s. glibc's malloc uses huge pages when the tunable
// glibc.malloc.hugetlb=1 is set at process start, so programs call this first thing in
// main(): it sets the tunable and executes the program again, once. MOCAP_NO_HUGEPAGES=1
// turns it off; where the exec fails the program just goes on. (Header-only; not part of
// the library, which never changes the process.)
//
// The second exec costs the program's start once more (6 to 12 ms here), which small takes
// do not win back: measured whole-process (docs/benchmarks.md), huge pages made `mocap fit`
// of a 0.47 MB take 12 ms slower and of a 4.1 MB take 27 ms faster, and a 42 MB take 0.9 s
// faster. So build/bin/mocap re-executes only for large inputs (ReexecForLargeInput); the
// benchmarks, which time large work, always do.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace mocap::tool {

inline void ReexecWithHugePages(char** argv) {
  // MOCAP_NO_HUGEPAGES=1 (any value but empty or 0) turns it off.
  if (const char* off = std::getenv("MOCAP_NO_HUGEPAGES");
      off != nullptr && *off != '\0' && std::strcmp(off, "0") != 0)
    return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables != nullptr && std::strstr(tunables, "glibc.malloc.hugetlb") != nullptr) return;
  // With huge pages, blocks up to 32 MB come from the heap and freed memory stays there
  // (trimmed beyond 1 GB only), so the next marker's buffers reuse pages already touched
  // instead of faulting fresh ones in: 11,700 faults became 4,900 on the 600,000-sample fit.
  const std::string ours =
      "glibc.malloc.hugetlb=1:glibc.malloc.mmap_threshold=33554432:"
      "glibc.malloc.trim_threshold=1073741824";
  const std::string value =
      tunables != nullptr && *tunables != '\0' ? std::string(tunables) + ":" + ours : ours;
  ::setenv("GLIBC_TUNABLES", value.c_str(), 1);
  // The program's real path, so that process lists show its name (not "exe").
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (n <= 0 || static_cast<size_t>(n) >= sizeof(self) - 1) {
    ::execv("/proc/self/exe", argv);
    return;
  }
  self[n] = '\0';
  ::execv(self, argv);
}

// Input of at least this many bytes makes build/bin/mocap re-execute with huge pages.
inline constexpr long long kHugePageInputBytes = 2LL << 20;

// Whether the command line names large input: regular files of `min_bytes` or more in all,
// or a directory (a batch's folder of takes), or the subcommand is `batch` (its takes come
// from a list). Arguments that name nothing (flags, outputs yet to be written) count nothing;
// an output that exists already counts as if it were input (the rule reads no flags: at
// worst a small job pays the second start, 6 to 12 ms).
inline bool LargeInput(char** argv, long long min_bytes) {
  long long bytes = 0;
  bool first_word = true;
  for (char** a = argv + 1; *a != nullptr; ++a) {
    if (**a == '-') continue;
    if (first_word && std::strcmp(*a, "batch") == 0) return true;
    first_word = false;
    struct stat st {};
    if (::stat(*a, &st) != 0) continue;
    if (S_ISDIR(st.st_mode)) return true;
    if (S_ISREG(st.st_mode)) bytes += static_cast<long long>(st.st_size);
    if (bytes >= min_bytes) return true;
  }
  return false;
}

inline void ReexecForLargeInput(char** argv, long long min_bytes = kHugePageInputBytes) {
  if (LargeInput(argv, min_bytes)) ReexecWithHugePages(argv);
}

}  // namespace mocap::tool
