#pragma once
// Atomic output: every output is written to a temporary file beside it, created exclusively, and
// renamed over it only when everything succeeded, so a failure never leaves a half-written file
// behind and never replaces one output of a run without the others. A set of outputs is
// committed as a set: the files it replaces are kept until the last rename succeeded and put
// back if one fails. What remains non-atomic is a crash or power loss in the middle of the
// renames (the reports' sha256 of every output and the run id in every mesh header show it).
#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace sqe {

/// The output files of one run, written all or nothing:
///
///     OutputFiles files;
///     files.add_input(mesh_path, "mesh");        // outputs may not be the same file
///     files.add_output(out_path, "--out");       // checked, temporary created: fails now
///     ... the long computation ...
///     files.write(out_path, [&](std::ostream& out) { ... });
///     files.commit();                            // all renamed into place
///
/// Temporaries are `.NAME.sqe-XXXXXX` in the output's folder (mkstemp: O_CREAT|O_EXCL, so a
/// planted file or symlink is never followed); they hold no open descriptor between claim and
/// commit, so a run may have any number of outputs. An object destroyed without commit() removes
/// its temporaries and the folders add_folder() created, and leaves every output untouched; so do
/// SIGINT, SIGTERM, SIGHUP, SIGPIPE and SIGXFSZ once remove_temporaries_on_signals() has been
/// called (during commit() such a signal waits until the set is in place, or put back). Not
/// thread-safe (one run, one thread).
class OutputFiles {
 public:
  OutputFiles();
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  /// A file the run reads (`role` names it in messages, e.g. "mesh", "--handles"): no output may
  /// be the same file. A TetGen mesh adds both files of its pair (mesh_files_read), whichever
  /// `path` names. Each is hashed now (for name_run). Missing inputs are not an error here (their
  /// reader says so).
  void add_input(const std::string& path, const std::string& role);

  /// Claims `path` as an output before any work: refuses (InvalidArgument naming `path` and
  /// `role`) a path that is empty, a folder, not a regular file, in a folder that does not exist,
  /// the same file as an input or as another output (device and inode when the file exists, the
  /// canonical path otherwise), or in a folder where its temporary cannot be created.
  void add_output(const std::string& path, const std::string& role);

  /// Makes the folder `path` (and its missing parents) for outputs, now; those it created are
  /// removed again (when empty) if the object is destroyed without commit(). Throws
  /// InvalidArgument naming `path` and `role` when a part of it is not a folder or cannot be made.
  void add_folder(const std::string& path, const std::string& role);

  /// `path` (a file an earlier run wrote, e.g. a frame this run does not write again) is removed
  /// by commit(), as part of the set: put back if the commit fails.
  void remove_at_commit(const std::string& path, const std::string& role);

  /// Writes the temporary of `path` (claimed now if add_output was not called) with `write`.
  /// Throws Error naming `path` when writing fails; exceptions of `write` propagate. Either way
  /// nothing is renamed until commit().
  void write(const std::string& path, const std::function<void(std::ostream&)>& write);

  /// Renames every temporary over its output and removes the remove_at_commit() files, all or
  /// nothing: the replaced files are kept (hard links) until the last rename succeeded and put
  /// back when one fails (Error naming the output). Holds an advisory lock (flock) on every
  /// folder involved meanwhile, so concurrent runs into one folder commit one after the other.
  /// A replaced file keeps its permission bits; a new one gets 0666 minus the umask. Throws Error
  /// (and renames nothing) when a claimed output has not been written.
  void commit();

  /// An output written so far: what the report of the run lists, so that a report and a mesh
  /// from different runs (e.g. a run killed between the renames of commit()) are never taken as
  /// a pair.
  struct Written {
    std::string path, role;
    std::string sha256;  // 64 hex digits of the bytes written
    uint64_t bytes = 0;
  };
  std::vector<Written> written() const;

  /// Names the run: 16 hex digits of the SHA-256 of `description` (what the run computes, e.g.
  /// its options without output paths or thread counts) and of the content every input added so
  /// far had when it was added (before its reader read it, so editing an input during the run
  /// does not change the id). The same inputs and options give the same id (runs stay byte-reproducible); the
  /// mesh writers put it into the header of every mesh written through these files, and reports
  /// record it. Returns the id.
  const std::string& name_run(const std::string& description);
  /// The id of name_run(), or "" before it.
  const std::string& run_id() const { return run_id_; }

 private:
  struct Output;
  struct Removal;
  struct CreatedFolder;
  std::vector<std::unique_ptr<Output>> outputs_;
  std::vector<Removal> removals_;
  std::vector<std::unique_ptr<CreatedFolder>> created_folders_;  // outermost first
  bool committed_ = false;
  struct Input;
  struct Index;
  std::vector<Input> inputs_;
  std::unique_ptr<Index> index_;  // the outputs by path and by file, for the checks of add_output
  std::string run_id_;
};

/// Writes one file all or nothing: `OutputFiles` with this one output. Throws Error naming
/// `path` (exceptions of `write` propagate after the cleanup).
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// Installs handlers for SIGINT, SIGTERM, SIGHUP, SIGPIPE and SIGXFSZ that remove the temporaries
/// of every live OutputFiles and the folders they created, then end the process by the signal as
/// before (a signal ignored when it is called stays ignored). For programs, once, early, from the
/// thread that writes the outputs: a signal delivered to another thread is passed on to it, so
/// the cleanup never races a temporary being created.
void remove_temporaries_on_signals();

}  // namespace sqe
