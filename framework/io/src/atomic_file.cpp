#include "sqe/io/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <streambuf>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sqe/errors.h"
#include "sqe/io/sha256.h"

namespace sqe {
namespace {

namespace fs = std::filesystem;

// The temporaries a signal handler removes: fixed storage, no allocation in the handler.
// state: 0 free, 1 being filled, 2 a live temporary.
struct TemporarySlot {
  std::atomic<int> state{0};
  char path[4096];
};
TemporarySlot g_temporaries[128];

int register_temporary(const std::string& path) {
  if (path.size() >= sizeof(TemporarySlot::path)) return -1;
  for (int i = 0; i < static_cast<int>(std::size(g_temporaries)); ++i) {
    int expected = 0;
    if (!g_temporaries[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_temporaries[i].path, path.c_str(), path.size() + 1);
    g_temporaries[i].state.store(2);
    return i;
  }
  return -1;  // more live temporaries than slots: removed on errors, not on signals
}

void unregister_temporary(int slot) {
  if (slot >= 0) g_temporaries[slot].state.store(0);
}

extern "C" void remove_temporaries_and_reraise(int signal_number) {
  for (auto& slot : g_temporaries)
    if (slot.state.load() == 2) ::unlink(slot.path);
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

/// An ostream buffer over a file descriptor (the temporary's, so the file written is the one
/// mkstemp created, whatever happens to its name meanwhile).
class DescriptorBuffer : public std::streambuf {
 public:
  /// Every byte written also goes into `hash`.
  DescriptorBuffer(int fd, Sha256& hash) : fd_(fd), hash_(hash) { setp(buffer_, buffer_ + sizeof buffer_); }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const char* p = pbase();
    size_t left = static_cast<size_t>(pptr() - pbase());
    hash_.update(p, left);
    while (left > 0) {
      const ssize_t written = ::write(fd_, p, left);
      if (written < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      p += written;
      left -= static_cast<size_t>(written);
    }
    setp(buffer_, buffer_ + sizeof buffer_);
    return true;
  }
  int fd_;
  Sha256& hash_;
  int error_ = 0;
  char buffer_[1 << 16];
};

/// Which file a path names: device and inode when it exists, else its canonical spelling.
struct Identity {
  bool exists = false;
  dev_t device = 0;
  ino_t inode = 0;
  std::string canonical;
};

Identity identify(const std::string& path) {
  Identity id;
  struct stat st;
  if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.device = st.st_dev;
    id.inode = st.st_ino;
  }
  std::error_code error;
  fs::path canonical = fs::weakly_canonical(fs::absolute(path, error), error);
  if (error) canonical = fs::absolute(path).lexically_normal();
  id.canonical = canonical.string();
  return id;
}

bool same_file(const Identity& a, const Identity& b) {
  if (a.exists && b.exists) return a.device == b.device && a.inode == b.inode;
  return a.canonical == b.canonical;
}

std::string describe(const std::string& path, const std::string& role) {
  return role.empty() ? path : path + " (" + role + ")";
}

}  // namespace

struct OutputFiles::Output {
  std::string path, role, temporary;
  Identity identity;
  int fd = -1;
  int slot = -1;
  bool written = false;
  std::string sha256;  // of the bytes written
  uint64_t bytes = 0;
};

OutputFiles::OutputFiles() = default;

OutputFiles::~OutputFiles() {
  for (auto& o : outputs_) {
    if (o->fd >= 0) ::close(o->fd);
    if (!o->temporary.empty()) ::unlink(o->temporary.c_str());
    unregister_temporary(o->slot);
  }
}

void OutputFiles::add_input(const std::string& path, const std::string& role) {
  if (path.empty()) return;
  const Identity input = identify(path);
  for (const auto& o : outputs_)
    if (same_file(o->identity, input))
      throw InvalidArgument(describe(o->path, o->role) + ": is the same file as the " + role + " " + path +
                            "; an output never replaces an input");
  inputs_.emplace_back(path, role);
}

void OutputFiles::add_output(const std::string& path, const std::string& role) {
  const std::string what = describe(path, role);
  if (path.empty()) throw InvalidArgument((role.empty() ? std::string("output") : role) + ": empty path");
  struct stat st;
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw InvalidArgument(what + ": is a folder, not a file");
    if (!S_ISREG(st.st_mode))
      throw InvalidArgument(what + ": is not a regular file (a device, pipe or socket is never replaced)");
  }
  const fs::path name = fs::path(path).filename();
  if (name.empty() || name == "." || name == "..") throw InvalidArgument(what + ": names a folder, not a file");
  const fs::path folder = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  if (::stat(folder.c_str(), &st) != 0)
    throw InvalidArgument(what + ": folder '" + folder.string() + "' does not exist");
  if (!S_ISDIR(st.st_mode)) throw InvalidArgument(what + ": '" + folder.string() + "' is not a folder");

  auto output = std::make_unique<Output>();
  output->path = path;
  output->role = role;
  output->identity = identify(path);
  for (const auto& [input, input_role] : inputs_)
    if (same_file(output->identity, identify(input)))
      throw InvalidArgument(what + ": is the same file as the " + input_role + " " + input +
                            "; an output never replaces an input");
  for (const auto& o : outputs_)
    if (same_file(output->identity, o->identity))
      throw InvalidArgument(what + ": is the same file as the output " + describe(o->path, o->role));

  std::string pattern = (folder / ("." + name.string() + ".sqe-XXXXXX")).string();
  const int fd = ::mkstemp(pattern.data());  // O_CREAT | O_EXCL: never an existing file or symlink
  if (fd < 0)
    throw InvalidArgument(what + ": cannot create a file in folder '" + folder.string() + "': " +
                          std::strerror(errno));
  output->fd = fd;
  output->temporary = pattern;
  output->slot = register_temporary(pattern);
  outputs_.push_back(std::move(output));
}

void OutputFiles::write(const std::string& path, const std::function<void(std::ostream&)>& write) {
  Output* output = nullptr;
  for (auto& o : outputs_)
    if (o->path == path) output = o.get();
  if (!output) {
    add_output(path, "");
    output = outputs_.back().get();
  }
  const std::string what = describe(output->path, output->role);
  if (output->written && (::ftruncate(output->fd, 0) != 0 || ::lseek(output->fd, 0, SEEK_SET) != 0))
    throw Error(what + ": cannot rewrite the temporary file: " + std::strerror(errno));
  output->written = false;
  Sha256 hash;
  auto buffer = std::make_unique<DescriptorBuffer>(output->fd, hash);
  std::ostream out(buffer.get());
  out.precision(17);
  write(out);
  out.flush();
  if (!out || buffer->error())
    throw Error(what + ": write failed: " + std::strerror(buffer->error() ? buffer->error() : EIO));
  output->bytes = hash.size();
  output->sha256 = hash.hex_digest();
  output->written = true;
}

std::vector<OutputFiles::Written> OutputFiles::written() const {
  std::vector<Written> list;
  for (const auto& o : outputs_)
    if (o->written) list.push_back({o->path, o->role, o->sha256, o->bytes});
  return list;
}

const std::string& OutputFiles::name_run(const std::string& description) {
  Sha256 hash;
  hash.update(description);
  for (const auto& [path, role] : inputs_) {
    std::string content;
    try {
      content = sha256_of_file(path);
    } catch (const Error&) {
      content = "unreadable";  // its reader says why; the run id stays defined
    }
    hash.update("\n" + role + " " + content);
  }
  run_id_ = hash.hex_digest().substr(0, 16);
  return run_id_;
}

void OutputFiles::commit() {
  for (const auto& o : outputs_)
    if (!o->written) throw Error(describe(o->path, o->role) + ": never written; no output was replaced");
  const mode_t umask_bits = ::umask(0);
  ::umask(umask_bits);
  for (auto& o : outputs_) {
    struct stat st;
    const mode_t mode = ::stat(o->path.c_str(), &st) == 0 ? (st.st_mode & 07777) : (0666 & ~umask_bits);
    const std::string what = describe(o->path, o->role);
    if (::fchmod(o->fd, mode) != 0) throw Error(what + ": cannot set the permissions: " + std::strerror(errno));
    const int closed = ::close(o->fd);
    o->fd = -1;
    if (closed != 0) throw Error(what + ": write failed: " + std::strerror(errno));
  }
  for (auto& o : outputs_) {
    if (std::rename(o->temporary.c_str(), o->path.c_str()) != 0)
      throw Error(describe(o->path, o->role) + ": cannot rename the temporary file into place: " +
                  std::strerror(errno));
    unregister_temporary(o->slot);
    o->slot = -1;
    o->temporary.clear();
  }
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  OutputFiles files;
  files.add_output(path, "");
  files.write(path, write);
  files.commit();
}

void remove_temporaries_on_signals() {
  struct sigaction action {};
  action.sa_handler = remove_temporaries_and_reraise;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction previous {};
    if (::sigaction(s, nullptr, &previous) == 0 && previous.sa_handler == SIG_IGN) continue;  // e.g. nohup
    ::sigaction(s, &action, nullptr);
  }
}

}  // namespace sqe
