// The drawing plugin checked before the program maps it (drawing.h, drawing_loader.cpp).
// dlopen trusts its file: a truncated copy faults (SIGBUS) when a page past its end is
// touched, bit flips crash the loader or trip its assertions, a FIFO blocks the open forever
// and an ELF of another machine is reported as "No such file or directory". So, first, the
// file's headers are read (never mapped) and checked; then, since a corrupted file can pass
// any header check, a child process loads it and asks the entry for its interface, so that a
// file that crashes or hangs the loader kills only the child. Each failure is a Status
// naming the path and the reason; the program then stops before any work.
#pragma once

#include <string>

#include "mocap/status.h"

namespace mocap::tool {

// What the headers must say, for this build: the checks are in CheckPluginFile.
struct PluginFileLimits {
  // The largest plugin taken (bytes). Ours is about 10 MB; a file larger than this is no
  // plugin of mocap and is refused before anything of it is read.
  long long max_bytes = 1LL << 30;
};

// The file at `path` read and checked, without mapping it: a regular file (not a FIFO,
// device or folder) of sane size, ELF magic, 64-bit, little-endian as this machine, of this
// build's machine (e_machine), a shared object (ET_DYN), its program and section headers
// inside the file, every loadable segment's bytes inside the file, and `entry` in its
// dynamic symbol table as a defined function (STT_FUNC) inside an executable segment.
// kIoError naming `path` and what is wrong.
Status CheckPluginFile(const std::string& path, const std::string& entry,
                       const PluginFileLimits& limits = {});

// How a child process loads the plugin (ProbePluginInChild).
struct PluginProbeOptions {
  // How long the child may take to load the plugin and answer (the real plugin: about
  // 0.1 s with its ~150 libraries; seconds on a loaded machine). Past it, the child is
  // killed and the plugin refused as hanging.
  double timeout_s = 20.0;
};

// Loads `path` in a forked child (dlopen, dlsym(entry), hands the entry's address to
// `check`, which calls it through its real type and checks what it returns, exits); Ok when
// the child exits 0. kIoError naming `path` and how the child
// failed: the loader's message, the signal that killed it (e.g. SIGBUS), `check`'s refusal,
// or the timeout. The parent's memory, files and output are untouched whatever the child
// does (it exits with _exit; what it writes to stderr is captured into the message).
// `check` returns an empty string for a good interface, else why it is not one, as words
// that follow the path ("is from another build ...").
using PluginEntryCheck = std::string (*)(void* entry);
Status ProbePluginInChild(const std::string& path, const std::string& entry, PluginEntryCheck check,
                          const PluginProbeOptions& options = {});

}  // namespace mocap::tool
