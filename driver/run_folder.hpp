#pragma once
// A command's output folder (optimise's run folder, an experiment's, the table's): created if
// absent, locked for the command's life, written only through atomic replacements.
//   DIR/gaitlab.lock  "gaitlab <command>\npid <N>\n". An advisory flock on it is held while a
//                     command owns DIR: a second command on DIR is an InputError "--out 'DIR' is
//                     in use by another gaitlab run (pid N)". Its first line says whose folder DIR
//                     is, so a command can tell its own leftovers (a killed run's) from files it
//                     did not write. A command that ends well removes it (finish()), so a
//                     finished folder holds none; a killed or failed one leaves it, naming it.
//                     Removal under the lock is safe because every opener checks, once it holds
//                     the lock, that the path still names the file it locked (take_lock_file).
// What a command may overwrite is its own decision (driver/run.cpp, studies/experiment.cpp,
// studies/thesis_table.cpp); this class gives it the facts (entries(), previous_command()) and
// one-line refusals. Every error is an InputError naming the flag and the path.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace gaitlab {

// Opens (creating it if absent) the lock file `file` for flock: O_NOFOLLOW, and refused unless it
// is a regular file, so a symbolic link, FIFO or folder planted there is never followed or
// written through. InputError starting with `where` otherwise. Returns the descriptor.
int open_lock_file(const std::filesystem::path& file, const std::string& where);

// The pid a lock file's text names ("pid N" line), or "unknown".
std::string lock_holder(int fd);

// Opens `file` (open_lock_file) and takes flock(op | LOCK_NB) on it, op LOCK_EX or LOCK_SH; when
// the file opened was removed meanwhile (a finishing command's, drop_lock_file), the new one is
// opened and locked instead, so the lock held is on the file the path names. Returns the
// descriptor, or -1 when another process holds a conflicting lock (its pid in *holder).
// *created (optional): whether the path was absent before. InputError on other failures.
int take_lock_file(const std::filesystem::path& file, int op, const std::string& where,
                   std::string* holder = nullptr, bool* created = nullptr);
// Removes the lock file `file` if it is still the one `fd` holds exclusively, then closes `fd`.
void drop_lock_file(int fd, const std::filesystem::path& file);

class RunFolder {
 public:
  // Creates `dir` when absent and locks it for `command` ("optimise", "experiment", "table");
  // `flag` names the option in messages.
  RunFolder(const std::string& dir, const std::string& command, const std::string& flag = "--out");
  // Releases the lock, keeping the lock file (a killed or failed command's folder). Never claimed
  // (the command refused the folder, or failed first): the lock file and the folders this object
  // created are removed, so a refused command leaves no trace.
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  const std::string& command() const { return command_; }
  // The command named in the lock file before this one opened it; "" for a new folder or one
  // written before lock files existed.
  const std::string& previous_command() const { return previous_; }
  // DIR's entries other than the lock file, sorted, folders with a trailing '/'.
  std::vector<std::string> entries() const;
  // Entries of DIR/sub (sub a folder inside DIR), same form; empty when absent.
  std::vector<std::string> entries(const std::string& sub) const;
  // Marks DIR as `command`'s folder (call once the command has accepted what DIR holds) and
  // removes temporaries that a killed writer left in DIR and its direct subfolders.
  void claim();
  // The command has ended well: the lock file is removed (under the lock) and the lock released,
  // so a finished folder holds no gaitlab.lock. Nothing may be written through this object after.
  void finish();

  std::filesystem::path path(const std::string& relative) const { return dir_ / relative; }
  // Atomic replacement of DIR/relative (write_file_atomic), then the step hook.
  void write(const std::string& relative, const std::string& text);
  // rename(2) inside DIR, then the step hook.
  void rename(const std::string& from, const std::string& to);
  // Removes DIR/relative (a file or a whole folder) when present, then the step hook.
  void remove(const std::string& relative);

  // "--out 'DIR' holds a, b: <why>", for refusals naming the folder and what is in it.
  std::string refusal(const std::string& why) const;

  // Test hook, called with a step's name after every write, rename and remove: the kill-safety
  // test throws from it to leave the folder as a kill after that step would.
  std::function<void(const std::string&)> after_step;

 private:
  std::filesystem::path dir_;
  std::string command_, flag_, previous_;
  int fd_ = -1;
  bool claimed_ = false, created_lock_ = false;
  std::vector<std::filesystem::path> created_dirs_;  // deepest first
};

// A temporary name write_file_atomic uses (NAME.tmp.<pid>.<n>): a killed writer's leftover.
bool is_temporary_name(const std::string& filename);
// "a, b, c and 4 more": entries for a one-line message.
std::string list_entries(const std::vector<std::string>& entries);

// A single output file the user names (truefront --out, walk --trace): InputError "flag 'path':
// ..." when it is a folder, or exists and `force` is false (nothing is replaced unasked).
void check_output_file(const std::string& path, const std::string& flag, bool force);

}  // namespace gaitlab
