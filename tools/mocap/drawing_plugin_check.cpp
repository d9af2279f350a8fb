// The plugin checked before it is mapped (drawing_plugin_check.h).
#include "drawing_plugin_check.h"

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <fmt/core.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace mocap::tool {
namespace {

// This build's machine, as e_machine says it.
#if defined(__x86_64__)
constexpr uint16_t kMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr uint16_t kMachine = EM_AARCH64;
#elif defined(__riscv)
constexpr uint16_t kMachine = EM_RISCV;
#elif defined(__powerpc64__)
constexpr uint16_t kMachine = EM_PPC64;
#elif defined(__s390x__)
constexpr uint16_t kMachine = EM_S390;
#else
#error "the drawing plugin check knows no e_machine for this architecture"
#endif

std::string MachineName(uint16_t m) {
  switch (m) {
    case EM_386:
      return "i386";
    case EM_X86_64:
      return "x86-64";
    case EM_ARM:
      return "32-bit ARM";
    case EM_AARCH64:
      return "aarch64";
    case EM_RISCV:
      return "RISC-V";
    case EM_PPC64:
      return "ppc64";
    case EM_S390:
      return "s390";
  }
  return "another machine";
}

std::string FileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// The file's bytes by offset, read (never mapped), bounds checked against its size.
class ElfFile {
 public:
  ElfFile(int fd, uint64_t size, const std::string& path) : fd_(fd), size_(size), path_(path) {}
  uint64_t size() const { return size_; }
  Status Error(const std::string& what) const {
    return Status(ErrorCode::kIoError, path_ + ": " + what);
  }
  // `count` items of `item` bytes at `offset`, all inside the file, into `out`.
  Status Read(uint64_t offset, uint64_t count, uint64_t item, const char* what, void* out) const {
    if (item != 0 && count > size_ / item) return Error(Past(what, offset, count * item));
    const uint64_t bytes = count * item;
    if (offset > size_ || bytes > size_ - offset) return Error(Past(what, offset, bytes));
    uint64_t done = 0;
    while (done < bytes) {
      const ssize_t n = ::pread(fd_, static_cast<char*>(out) + done, bytes - done,
                                static_cast<off_t>(offset + done));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return Error(fmt::format("cannot read its {}: {}", what, std::strerror(errno)));
      done += static_cast<uint64_t>(n);
    }
    return Status::Ok();
  }
  std::string Past(const char* what, uint64_t offset, uint64_t bytes) const {
    return fmt::format(
        "its {} ({} bytes at offset {}) run past the end of the file ({} bytes): the file is "
        "truncated or corrupt",
        what, bytes, offset, size_);
  }

 private:
  int fd_;
  uint64_t size_;
  const std::string& path_;
};

Status CheckHeader(const ElfFile& f, const Elf64_Ehdr& h) {
  if (std::memcmp(h.e_ident, ELFMAG, SELFMAG) != 0)
    return f.Error("is not a shared object (no ELF magic \\x7fELF at its start)");
  if (h.e_ident[EI_CLASS] != ELFCLASS64)
    return f.Error(fmt::format(
        "is a {} ELF file; this program is 64-bit (ELFCLASS64)",
        h.e_ident[EI_CLASS] == ELFCLASS32 ? "32-bit (ELFCLASS32)" : "corrupt (unknown class)"));
  if (h.e_ident[EI_DATA] != ELFDATA2LSB)
    return f.Error("is not little-endian (EI_DATA), as this machine is");
  if (h.e_machine != kMachine)
    return f.Error(fmt::format("is built for {} (e_machine {}); this program is {} (e_machine {})",
                               MachineName(h.e_machine), h.e_machine, MachineName(kMachine),
                               kMachine));
  if (h.e_type != ET_DYN)
    return f.Error(
        fmt::format("is not a shared object (e_type {}, expected ET_DYN {})", h.e_type, ET_DYN));
  if (h.e_phentsize != sizeof(Elf64_Phdr) || h.e_phnum == 0)
    return f.Error(fmt::format("has no valid program headers (e_phentsize {}, e_phnum {})",
                               h.e_phentsize, h.e_phnum));
  if (h.e_shentsize != sizeof(Elf64_Shdr) || h.e_shnum == 0)
    return f.Error(fmt::format("has no valid section headers (e_shentsize {}, e_shnum {})",
                               h.e_shentsize, h.e_shnum));
  return Status::Ok();
}

// Every loadable segment inside the file; the executable ones kept for the entry's check.
Status CheckSegments(const ElfFile& f, const std::vector<Elf64_Phdr>& phdrs,
                     std::vector<Elf64_Phdr>* executable) {
  int loads = 0;
  for (size_t i = 0; i < phdrs.size(); ++i) {
    const Elf64_Phdr& p = phdrs[i];
    if (p.p_type != PT_LOAD && p.p_type != PT_DYNAMIC) continue;
    if (p.p_offset > f.size() || p.p_filesz > f.size() - p.p_offset)
      return f.Error(fmt::format(
          "its segment {} (bytes {} to {}) runs past the end of the file ({} bytes): the file "
          "is truncated or corrupt",
          i, p.p_offset, p.p_offset + p.p_filesz, f.size()));
    if (p.p_type != PT_LOAD) continue;
    ++loads;
    if (p.p_filesz > p.p_memsz)
      return f.Error(fmt::format("its segment {} is corrupt (p_filesz {} > p_memsz {})", i,
                                 p.p_filesz, p.p_memsz));
    if ((p.p_flags & PF_X) != 0) executable->push_back(p);
  }
  if (loads == 0) return f.Error("has no loadable segment (PT_LOAD)");
  return Status::Ok();
}

// `entry` in the dynamic symbol table: defined, a function, inside an executable segment.
Status CheckEntry(const ElfFile& f, const std::vector<Elf64_Shdr>& shdrs,
                  const std::vector<Elf64_Phdr>& executable, const std::string& entry) {
  for (const Elf64_Shdr& s : shdrs) {
    if (s.sh_type != SHT_DYNSYM) continue;
    if (s.sh_entsize != sizeof(Elf64_Sym) || s.sh_link >= shdrs.size())
      return f.Error("its dynamic symbol table (.dynsym) is corrupt");
    const Elf64_Shdr& strtab = shdrs[s.sh_link];
    if (strtab.sh_type != SHT_STRTAB)
      return f.Error("its dynamic symbol table (.dynsym) names no string table");
    std::vector<Elf64_Sym> syms(s.sh_size / sizeof(Elf64_Sym));
    std::string names(strtab.sh_size, '\0');
    if (Status st =
            f.Read(s.sh_offset, syms.size(), sizeof(Elf64_Sym), "dynamic symbols", syms.data());
        !st.ok())
      return st;
    if (Status st = f.Read(strtab.sh_offset, names.size(), 1, "symbol names", names.data());
        !st.ok())
      return st;
    for (const Elf64_Sym& sym : syms) {
      if (sym.st_name >= names.size()) continue;
      const char* name = names.data() + sym.st_name;
      if (::strnlen(name, names.size() - sym.st_name) != entry.size() ||
          std::memcmp(name, entry.data(), entry.size()) != 0)
        continue;
      if (sym.st_shndx == SHN_UNDEF)
        return f.Error("does not define " + entry + " (it is only referenced)");
      if (ELF64_ST_TYPE(sym.st_info) != STT_FUNC)
        return f.Error(fmt::format("exports {} as {} (symbol type {}), not as a function", entry,
                                   ELF64_ST_TYPE(sym.st_info) == STT_OBJECT ? "data" : "no code",
                                   ELF64_ST_TYPE(sym.st_info)));
      for (const Elf64_Phdr& p : executable) {
        if (sym.st_value >= p.p_vaddr && sym.st_value - p.p_vaddr < p.p_filesz) return Status::Ok();
      }
      return f.Error(
          fmt::format("exports {} at address {:#x}, outside its executable segments: corrupt",
                      entry, sym.st_value));
    }
    return f.Error("has no " + entry + " (not a mocap drawing plugin)");
  }
  return f.Error("has no dynamic symbol table (.dynsym): not a shared library");
}

Status CheckOpenFile(int fd, const std::string& path, const std::string& entry,
                     const PluginFileLimits& limits) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return Status(ErrorCode::kIoError, path + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    return Status(ErrorCode::kIoError, path + " is " + FileKind(st.st_mode) + ", not a library");
  const ElfFile f(fd, static_cast<uint64_t>(st.st_size), path);
  if (st.st_size < static_cast<off_t>(sizeof(Elf64_Ehdr)))
    return f.Error(fmt::format("is {} bytes, shorter than an ELF header ({} bytes)", st.st_size,
                               sizeof(Elf64_Ehdr)));
  if (st.st_size > limits.max_bytes)
    return f.Error(fmt::format("is {} bytes, larger than any mocap plugin (at most {})", st.st_size,
                               limits.max_bytes));
  Elf64_Ehdr h{};
  if (Status s = f.Read(0, 1, sizeof h, "ELF header", &h); !s.ok()) return s;
  if (Status s = CheckHeader(f, h); !s.ok()) return s;
  std::vector<Elf64_Phdr> phdrs(h.e_phnum);
  if (Status s =
          f.Read(h.e_phoff, phdrs.size(), sizeof(Elf64_Phdr), "program headers", phdrs.data());
      !s.ok())
    return s;
  std::vector<Elf64_Shdr> shdrs(h.e_shnum);
  if (Status s =
          f.Read(h.e_shoff, shdrs.size(), sizeof(Elf64_Shdr), "section headers", shdrs.data());
      !s.ok())
    return s;
  for (size_t i = 0; i < shdrs.size(); ++i) {
    const Elf64_Shdr& s = shdrs[i];
    if (s.sh_type == SHT_NOBITS || s.sh_type == SHT_NULL) continue;
    if (s.sh_offset > f.size() || s.sh_size > f.size() - s.sh_offset)
      return f.Error(f.Past(fmt::format("section {}", i).c_str(), s.sh_offset, s.sh_size));
  }
  std::vector<Elf64_Phdr> executable;
  if (Status s = CheckSegments(f, phdrs, &executable); !s.ok()) return s;
  return CheckEntry(f, shdrs, executable, entry);
}

// The child's side: load, ask, exit. Writes why it failed to `out` (its stderr too).
[[noreturn]] void ProbeChild(const std::string& path, const std::string& entry,
                             PluginEntryCheck check, int out) {
  ::dup2(out, STDERR_FILENO);
  const auto fail = [out](const std::string& why) {
    (void)!::write(out, why.data(), why.size());
    ::_exit(3);
  };
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* reason = ::dlerror();
    fail(reason != nullptr ? reason : "the loader gave no reason");
  }
  void* symbol = ::dlsym(handle, entry.c_str());
  if (symbol == nullptr) fail(path + " has no " + entry + " (not a mocap drawing plugin)");
  // The caller's check calls the entry through the function type it really has (a call
  // through another type is undefined, and UBSan's function check stops it).
  if (std::string why = check(symbol); !why.empty()) fail(path + " " + why);
  ::_exit(0);
}

std::string SignalText(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  const char* text = sigdescr_np(sig);
  return fmt::format("SIG{} ({})", abbrev != nullptr ? abbrev : std::to_string(sig).c_str(),
                     text != nullptr ? text : "unknown signal");
}

// Reads the child's messages until it closes the pipe or the time is up; false on timeout.
bool ReadUntilClosed(int fd, double timeout_s, std::string* text) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        end - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) return false;
    char buf[512];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;
    if (text->size() < 2000) text->append(buf, static_cast<size_t>(n));
  }
}

std::string Trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& c : s) {
    if (c == '\n') c = ' ';
  }
  return s.size() > 600 ? s.substr(0, 600) + "..." : s;
}

}  // namespace

Status CheckPluginFile(const std::string& path, const std::string& entry,
                       const PluginFileLimits& limits) {
  // O_NONBLOCK: a FIFO (or a device) opens at once instead of waiting for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return Status(ErrorCode::kIoError, path + ": " + std::strerror(errno));
  Status s = CheckOpenFile(fd, path, entry, limits);
  ::close(fd);
  return s;
}

Status ProbePluginInChild(const std::string& path, const std::string& entry, PluginEntryCheck check,
                          const PluginProbeOptions& options) {
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0)
    return Status(ErrorCode::kIoError,
                  path + ": cannot start the loading check: " + std::strerror(errno));
  std::fflush(nullptr);  // nothing buffered is written twice
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    return Status(ErrorCode::kIoError,
                  path + ": cannot start the loading check: " + std::strerror(errno));
  }
  if (child == 0) {
    ::close(pipe_fds[0]);
    ProbeChild(path, entry, check, pipe_fds[1]);
  }
  ::close(pipe_fds[1]);
  std::string text;
  const bool closed = ReadUntilClosed(pipe_fds[0], options.timeout_s, &text);
  ::close(pipe_fds[0]);
  if (!closed) ::kill(child, SIGKILL);
  int wstatus = 0;
  while (::waitpid(child, &wstatus, 0) < 0 && errno == EINTR) {
  }
  if (!closed)
    return Status(ErrorCode::kIoError,
                  fmt::format("{}: loading it did not finish within {} s (the file is corrupt, "
                              "or the loader waits on something)",
                              path, options.timeout_s));
  text = Trimmed(std::move(text));
  if (WIFSIGNALED(wstatus))
    return Status(
        ErrorCode::kIoError,
        fmt::format("{}: loading it crashed the loader with {}: the file is corrupt{}", path,
                    SignalText(WTERMSIG(wstatus)), text.empty() ? "" : ": " + text));
  if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0) return Status::Ok();
  if (text.empty()) text = fmt::format("the loader exited with status {}", WEXITSTATUS(wstatus));
  // The loader's own message names the path already; ours do not.
  return Status(ErrorCode::kIoError,
                text.find(path) != std::string::npos ? text : path + ": " + text);
}

}  // namespace mocap::tool
