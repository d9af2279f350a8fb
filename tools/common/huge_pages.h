// Large takes decode into hundreds of MB of fresh memory, and on virtual machines the page
// faults of first touch then dominate: measured here, fresh 4 KB pages fill at 300-400 MB/s,
// transparent huge pages at about 7 GB/s. glibc's malloc uses huge pages when the tunable
// glibc.malloc.hugetlb=1 is set at process start, so programs call this first thing in
// main(): it sets the tunable and executes the program again, once. MOCAP_NO_HUGEPAGES=1
// turns it off; where the exec fails the program just goes on. (Header-only; not part of
// the library, which never changes the process.)
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace mocap::tool {

inline void ReexecWithHugePages(char** argv) {
  if (std::getenv("MOCAP_NO_HUGEPAGES") != nullptr) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables != nullptr && std::strstr(tunables, "glibc.malloc.hugetlb") != nullptr) return;
  const std::string value = tunables != nullptr && *tunables != '\0'
                                ? std::string(tunables) + ":glibc.malloc.hugetlb=1"
                                : std::string("glibc.malloc.hugetlb=1");
  ::setenv("GLIBC_TUNABLES", value.c_str(), 1);
  ::execv("/proc/self/exe", argv);
}

}  // namespace mocap::tool
