#include "sqe/io/atomic_file.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <streambuf>

#include <fcntl.h>
#include <pthread.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"
#include "sqe/io/sha256.h"

namespace sqe {
namespace {

namespace fs = std::filesystem;

// The temporaries a signal handler removes: storage the handler can walk without allocating or
// locking. Slots come in chunks that are linked on demand and never freed, so any number of
// temporaries is covered. state: 0 free, 1 being filled, 2 a live temporary.
struct SlotChunk;
struct TemporarySlot {
  std::atomic<int> state{0};
  std::atomic<const char*> path{nullptr};  // owned by the registrant, unchanged while registered
  std::atomic<bool> folder{false};         // a folder the run created: removed when empty
  SlotChunk* chunk = nullptr;              // the chunk it is in
};
struct SlotChunk {
  SlotChunk() {
    for (auto& slot : slots) slot.chunk = this;
  }
  TemporarySlot slots[64];
  std::atomic<int> used{0};  // slots taken: a full chunk is skipped without looking at its slots
  std::atomic<SlotChunk*> next{nullptr};
};
SlotChunk g_first_chunk;

// While a commit renames its files, a signal only records itself: the commit finishes (or rolls
// back) and then ends the process by it, so a set is never left half renamed by SIGINT.
std::atomic<bool> g_committing{false};
std::atomic<int> g_deferred_signal{0};

TemporarySlot* register_temporary(const std::string& path, bool folder = false) {
  for (SlotChunk* chunk = &g_first_chunk;;) {
    if (chunk->used.load() < static_cast<int>(std::size(chunk->slots))) {
      for (auto& slot : chunk->slots) {
        int expected = 0;
        if (!slot.state.compare_exchange_strong(expected, 1)) continue;
        chunk->used.fetch_add(1);
        slot.path.store(path.c_str());
        slot.folder.store(folder);
        slot.state.store(2);
        return &slot;
      }
    }
    SlotChunk* next = chunk->next.load();
    if (!next) {
      auto* fresh = new SlotChunk;  // never freed: a handler may be walking it
      if (chunk->next.compare_exchange_strong(next, fresh)) next = fresh;
      else delete fresh;  // another thread linked one first; `next` is it
    }
    chunk = next;
  }
}

void unregister_temporary(TemporarySlot*& slot) {
  if (slot) {
    slot->state.store(0);
    slot->chunk->used.fetch_sub(1);
  }
  slot = nullptr;
}

/// The most nested folders a run creates that a signal removes again.
constexpr int kMaxFolderDepth = 16;

void remove_registered_temporaries() {
  for (SlotChunk* chunk = &g_first_chunk; chunk; chunk = chunk->next.load())
    for (auto& slot : chunk->slots)
      if (slot.state.load() == 2 && !slot.folder.load()) ::unlink(slot.path.load());
  // Then the folders, emptied now: one sweep per level, since slots are in no particular order.
  for (int sweep = 0; sweep < kMaxFolderDepth; ++sweep)
    for (SlotChunk* chunk = &g_first_chunk; chunk; chunk = chunk->next.load())
      for (auto& slot : chunk->slots)
        if (slot.state.load() == 2 && slot.folder.load()) ::rmdir(slot.path.load());
}

// The thread that writes and commits outputs (the one that installed the handlers). A signal
// delivered to another thread (a worker of the thread pool) is passed on to it, so the cleanup
// runs while that thread is stopped and cannot create a temporary meanwhile.
pthread_t g_output_thread;
std::atomic<bool> g_output_thread_known{false};

extern "C" void remove_temporaries_and_reraise(int signal_number) {
  if (g_output_thread_known.load() && !pthread_equal(pthread_self(), g_output_thread)) {
    pthread_kill(g_output_thread, signal_number);
    return;
  }
  if (g_committing.load()) {
    g_deferred_signal.store(signal_number);
    return;
  }
  remove_registered_temporaries();
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

/// The signals that remove temporaries.
constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGXFSZ};

/// Blocks the cleanup signals on this thread for its scope: between creating a temporary (or a
/// folder) and registering it, a signal would leave it behind.
class BlockSignals {
 public:
  BlockSignals() {
    sigset_t set;
    sigemptyset(&set);
    for (const int s : kCleanupSignals) sigaddset(&set, s);
    pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~BlockSignals() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  BlockSignals(const BlockSignals&) = delete;
  BlockSignals& operator=(const BlockSignals&) = delete;

 private:
  sigset_t previous_;
};

/// Marks a commit in progress (signals deferred, see above); at the end of its scope a signal
/// that arrived meanwhile ends the process as it would have.
class DeferSignals {
 public:
  DeferSignals() { g_committing.store(true); }
  ~DeferSignals() {
    g_committing.store(false);
    if (const int deferred = g_deferred_signal.exchange(0)) {
      remove_registered_temporaries();
      std::signal(deferred, SIG_DFL);
      std::raise(deferred);
    }
  }
  DeferSignals(const DeferSignals&) = delete;
  DeferSignals& operator=(const DeferSignals&) = delete;
};

/// Exclusive advisory locks (flock) on the folders of a commit, taken in a fixed order and held
/// until the end of the scope, so two runs committing into the same folder take turns and their
/// sets never interleave. A folder that cannot be locked (e.g. a file system without flock) is
/// committed into unlocked.
class FolderLocks {
 public:
  explicit FolderLocks(std::vector<std::string> folders) {
    std::sort(folders.begin(), folders.end());
    folders.erase(std::unique(folders.begin(), folders.end()), folders.end());
    for (const std::string& folder : folders) {
      const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      if (fd < 0) continue;
      while (::flock(fd, LOCK_EX) != 0 && errno == EINTR) {
      }
      fds_.push_back(fd);
    }
  }
  ~FolderLocks() {
    for (const int fd : fds_) ::close(fd);  // closing releases the lock
  }
  FolderLocks(const FolderLocks&) = delete;
  FolderLocks& operator=(const FolderLocks&) = delete;

 private:
  std::vector<int> fds_;
};

std::string folder_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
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
  dev_t temporary_device = 0;  // the file mkstemp created: a write reopens exactly it
  ino_t temporary_inode = 0;
  TemporarySlot* slot = nullptr;
  bool written = false;
  std::string sha256;  // of the bytes written
  uint64_t bytes = 0;
};

/// A file the run reads, as it was when added.
struct OutputFiles::Input {
  std::string path, role;
  Identity identity;
  std::string sha256;  // of the content when it was added, or "unreadable"
};

/// The outputs by the path they were claimed with, and by the file they name (same_file's rule:
/// device and inode between files that exist, the canonical path otherwise), so claiming and
/// writing each of many outputs costs a lookup, not a pass over the others.
struct OutputFiles::Index {
  std::map<std::string, Output*> by_path;
  std::map<std::pair<dev_t, ino_t>, const Output*> existing;
  std::map<std::string, const Output*> missing;  // by canonical path
  std::map<std::string, const Output*> every;    // by canonical path

  const Output* same_file_as(const Identity& id) const {
    if (id.exists) {
      if (const auto it = existing.find({id.device, id.inode}); it != existing.end()) return it->second;
      if (const auto it = missing.find(id.canonical); it != missing.end()) return it->second;
      return nullptr;
    }
    const auto it = every.find(id.canonical);
    return it == every.end() ? nullptr : it->second;
  }
  void add(Output* output) {
    by_path.emplace(output->path, output);
    if (output->identity.exists) existing.emplace(std::make_pair(output->identity.device, output->identity.inode), output);
    else missing.emplace(output->identity.canonical, output);
    every.emplace(output->identity.canonical, output);
  }
};

/// A folder add_folder() made (registered, so a signal removes it too when it is empty).
struct OutputFiles::CreatedFolder {
  std::string path;
  TemporarySlot* slot = nullptr;
};

/// A file an earlier run wrote that this run's set replaces by nothing (remove_at_commit).
struct OutputFiles::Removal {
  std::string path, role;
};

OutputFiles::OutputFiles() : index_(std::make_unique<Index>()) {}

OutputFiles::~OutputFiles() {
  for (auto& o : outputs_) {
    if (!o->temporary.empty()) ::unlink(o->temporary.c_str());
    unregister_temporary(o->slot);
  }
  // Folders this run created are removed again, deepest first, when nothing else is in them.
  for (auto it = created_folders_.rbegin(); it != created_folders_.rend(); ++it) {
    if (!committed_) ::rmdir((*it)->path.c_str());
    unregister_temporary((*it)->slot);
  }
}

void OutputFiles::add_folder(const std::string& path, const std::string& role) {
  const std::string what = describe(path, role);
  if (path.empty()) throw InvalidArgument((role.empty() ? std::string("folder") : role) + ": empty path");
  std::vector<fs::path> missing;
  for (fs::path level = fs::path(path).lexically_normal(); !level.empty(); level = level.parent_path()) {
    struct stat st;
    if (::stat(level.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode))
        throw InvalidArgument(what + ": '" + level.string() + "' is not a folder");
      break;
    }
    missing.push_back(level);
    if (level == level.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    auto folder = std::make_unique<CreatedFolder>();
    folder->path = it->string();
    {
      const BlockSignals blocked;
      if (::mkdir(folder->path.c_str(), 0777) != 0) {
        if (errno == EEXIST) continue;  // made meanwhile by someone else: not ours to remove
        throw InvalidArgument(what + ": cannot create the folder '" + folder->path + "': " + std::strerror(errno));
      }
      folder->slot = register_temporary(folder->path, true);
    }
    created_folders_.push_back(std::move(folder));
  }
}

void OutputFiles::add_input(const std::string& path, const std::string& role) {
  if (path.empty()) return;
  for (const std::string& file : mesh_files_read(path)) {
    const Identity input = identify(file);
    if (const Output* o = index_->same_file_as(input))
      throw InvalidArgument(describe(o->path, o->role) + ": is the same file as the " + role + " " + file +
                            "; an output never replaces an input");
    // Hashed now, before its reader reads it and long before the run is named after the solve,
    // so a file edited during the run does not lend the result its new content's id.
    std::string content;
    try {
      content = sha256_of_file(file);
    } catch (const Error&) {
      content = "unreadable";  // its reader says why; the run id stays defined
    }
    inputs_.push_back({file, role, input, content});
  }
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
  const fs::path folder = folder_of(path);
  if (::stat(folder.c_str(), &st) != 0)
    throw InvalidArgument(what + ": folder '" + folder.string() + "' does not exist");
  if (!S_ISDIR(st.st_mode)) throw InvalidArgument(what + ": '" + folder.string() + "' is not a folder");

  auto output = std::make_unique<Output>();
  output->path = path;
  output->role = role;
  output->identity = identify(path);
  for (const Input& input : inputs_)
    if (same_file(output->identity, input.identity))
      throw InvalidArgument(what + ": is the same file as the " + input.role + " " + input.path +
                            "; an output never replaces an input");
  if (const Output* o = index_->same_file_as(output->identity))
    throw InvalidArgument(what + ": is the same file as the output " + describe(o->path, o->role));

  output->temporary = (folder / ("." + name.string() + ".sqe-XXXXXX")).string();
  int fd = -1;
  {
    const BlockSignals blocked;
    fd = ::mkstemp(output->temporary.data());  // O_CREAT | O_EXCL: never an existing file or symlink
    if (fd >= 0) output->slot = register_temporary(output->temporary);
  }
  if (fd < 0)
    throw InvalidArgument(what + ": cannot create a file in folder '" + folder.string() + "': " +
                          std::strerror(errno));
  const bool known = ::fstat(fd, &st) == 0;
  ::close(fd);  // reopened to be written: a run with many outputs holds no descriptor meanwhile
  if (!known) {
    ::unlink(output->temporary.c_str());
    unregister_temporary(output->slot);
    throw InvalidArgument(what + ": cannot examine its temporary file: " + std::strerror(errno));
  }
  output->temporary_device = st.st_dev;
  output->temporary_inode = st.st_ino;
  index_->add(output.get());
  outputs_.push_back(std::move(output));
}

void OutputFiles::remove_at_commit(const std::string& path, const std::string& role) {
  const Identity removed = identify(path);
  for (const Input& input : inputs_)
    if (same_file(removed, input.identity))
      throw InvalidArgument(describe(path, role) + ": is the same file as the " + input.role + " " + input.path +
                            "; an input is never removed");
  removals_.push_back({path, role});
}

void OutputFiles::write(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const auto found = index_->by_path.find(path);
  Output* output = found == index_->by_path.end() ? nullptr : found->second;
  if (!output) {
    add_output(path, "");
    output = outputs_.back().get();
  }
  const std::string what = describe(output->path, output->role);
  output->written = false;
  // The temporary mkstemp made, and no other file put under its name since (O_NOFOLLOW, inode).
  const int fd = ::open(output->temporary.c_str(), O_WRONLY | O_TRUNC | O_NOFOLLOW | O_CLOEXEC);
  struct stat st;
  if (fd < 0 || ::fstat(fd, &st) != 0 || st.st_dev != output->temporary_device ||
      st.st_ino != output->temporary_inode) {
    const int reason = fd < 0 ? errno : EEXIST;
    if (fd >= 0) ::close(fd);
    throw Error(what + ": cannot reopen its temporary file " + output->temporary + ": " + std::strerror(reason));
  }
  Sha256 hash;
  auto buffer = std::make_unique<DescriptorBuffer>(fd, hash);
  std::ostream out(buffer.get());
  out.precision(17);
  try {
    write(out);
  } catch (...) {
    ::close(fd);
    throw;
  }
  out.flush();
  const int error = !out || buffer->error() ? (buffer->error() ? buffer->error() : EIO) : 0;
  // A replaced file keeps its permission bits; a new one gets 0666 minus the umask.
  const mode_t umask_bits = ::umask(0);
  ::umask(umask_bits);
  const mode_t mode = ::stat(output->path.c_str(), &st) == 0 ? (st.st_mode & 07777) : (0666 & ~umask_bits);
  const int mode_error = ::fchmod(fd, mode) == 0 ? 0 : errno;
  const int close_error = ::close(fd) == 0 ? 0 : errno;
  if (error || close_error) throw Error(what + ": write failed: " + std::strerror(error ? error : close_error));
  if (mode_error) throw Error(what + ": cannot set the permissions: " + std::strerror(mode_error));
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
  for (const Input& input : inputs_) hash.update("\n" + input.role + " " + input.sha256);
  run_id_ = hash.hex_digest().substr(0, 16);
  return run_id_;
}

namespace {

/// One file of a commit: `path` gets `incoming` (a temporary, or "" for a removal); the file it
/// held is kept as `backup` until the whole set is in place, and put back otherwise.
struct CommitStep {
  std::string path, incoming, backup, what;
  bool had_old = false, done = false;
};

/// A unique name in the folder of `path` for keeping its old file during a commit.
std::string backup_name(const std::string& path) {
  std::string pattern = (fs::path(folder_of(path)) / ("." + fs::path(path).filename().string() + ".sqe-old-XXXXXX")).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0) return "";
  ::close(fd);
  return pattern;
}

/// Puts back what the steps done so far replaced, last first.
void roll_back(std::vector<CommitStep>& steps) {
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
    if (!it->done) continue;
    if (it->had_old) ::rename(it->backup.c_str(), it->path.c_str());
    else if (!it->incoming.empty()) ::unlink(it->path.c_str());
  }
  for (const CommitStep& step : steps)
    if (!step.backup.empty()) ::unlink(step.backup.c_str());  // gone when rolled back; else unused
}

}  // namespace

void OutputFiles::commit() {
  for (const auto& o : outputs_)
    if (!o->written) throw Error(describe(o->path, o->role) + ": never written; no output was replaced");
  std::vector<CommitStep> steps;
  std::vector<std::string> folders;
  for (const auto& o : outputs_) {
    steps.push_back({o->path, o->temporary, "", describe(o->path, o->role)});
    folders.push_back(folder_of(o->path));
  }
  for (const Removal& r : removals_) {
    steps.push_back({r.path, "", "", describe(r.path, r.role)});
    folders.push_back(folder_of(r.path));
  }
  const DeferSignals deferred;
  const FolderLocks locks(folders);
  // The old files are kept under a second name (a hard link: the file itself stays in place)
  // until every new one is in place; a file system without hard links commits without them.
  for (CommitStep& step : steps) {
    struct stat st;
    if (::lstat(step.path.c_str(), &st) != 0) continue;
    step.backup = backup_name(step.path);
    if (step.backup.empty()) continue;
    ::unlink(step.backup.c_str());
    if (::link(step.path.c_str(), step.backup.c_str()) == 0) {
      step.had_old = true;
    } else {
      step.backup.clear();
    }
  }
  for (CommitStep& step : steps) {
    const bool moved = step.incoming.empty() ? (::unlink(step.path.c_str()) == 0 || errno == ENOENT)
                                             : ::rename(step.incoming.c_str(), step.path.c_str()) == 0;
    if (!moved) {
      const int reason = errno;
      roll_back(steps);
      throw Error(step.what + ": cannot " + (step.incoming.empty() ? "remove it" : "rename the temporary file into place") +
                  ": " + std::strerror(reason) + "; every output of the run was left as it was");
    }
    step.done = true;
  }
  for (const CommitStep& step : steps)
    if (step.had_old) ::unlink(step.backup.c_str());
  for (auto& o : outputs_) {
    unregister_temporary(o->slot);
    o->temporary.clear();
  }
  for (auto& folder : created_folders_) unregister_temporary(folder->slot);  // they hold the outputs now
  committed_ = true;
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
  for (const int s : kCleanupSignals) sigaddset(&action.sa_mask, s);  // one cleanup at a time
  action.sa_flags = 0;  // the handler resets the action itself (a forwarded signal needs it)
  g_output_thread = pthread_self();
  g_output_thread_known.store(true);
  for (const int s : kCleanupSignals) {
    struct sigaction previous {};
    if (::sigaction(s, nullptr, &previous) == 0 && previous.sa_handler == SIG_IGN) continue;  // e.g. nohup
    ::sigaction(s, &action, nullptr);
  }
}

}  // namespace sqe
