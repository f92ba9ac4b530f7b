#include "driver/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "core/csv.hpp"
#include "core/error.hpp"

namespace gaitlab {

namespace fs = std::filesystem;

namespace {

constexpr const char* kLockFile = "gaitlab.lock";

std::string read_all(int fd) {
  std::string text;
  char buf[256];
  for (off_t at = 0;;) {
    const ssize_t n = ::pread(fd, buf, sizeof buf, at);
    if (n <= 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    at += n;
    if (text.size() > 4096) break;  // not a lock file of ours: its size is a few bytes
  }
  return text;
}

// The value after "key " on its line of a lock file's text, or "".
std::string lock_field(const std::string& text, const std::string& key) {
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string line = text.substr(at, end - at);
    if (line.rfind(key + " ", 0) == 0) return line.substr(key.size() + 1);
    at = end + 1;
  }
  return {};
}

bool all_digits(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

std::vector<std::string> list(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(kLockFile, 0) == 0) continue;  // gaitlab.lock and a shard's gaitlab.lock.*
    out.push_back(name + (e.is_directory(ec) ? "/" : ""));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

bool is_temporary_name(const std::string& filename) {
  // NAME.tmp.<pid>.<n>
  const std::size_t last = filename.rfind('.');
  if (last == std::string::npos || !all_digits(filename.substr(last + 1))) return false;
  const std::size_t pid = filename.rfind('.', last - 1);
  if (pid == std::string::npos || pid < 4 || !all_digits(filename.substr(pid + 1, last - pid - 1)))
    return false;
  return filename.compare(pid - 4, 4, ".tmp") == 0;
}

std::string list_entries(const std::vector<std::string>& entries) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(entries.size(), 5);
  for (std::size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + entries[i];
  if (entries.size() > shown) out += " and " + std::to_string(entries.size() - shown) + " more";
  return out;
}

int open_lock_file(const fs::path& file, const std::string& where) {
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0666);
  if (fd < 0) {
    const int err = errno;
    throw InputError(where + ": cannot open its lock file " + file.filename().string() +
                     (err == ELOOP ? " (it is a symbolic link, which is not followed)"
                                   : " (" + std::string(std::strerror(err)) + ")"));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(where + ": its lock file " + file.filename().string() +
                     " is not a regular file; remove it");
  }
  return fd;
}

std::string lock_holder(int fd) {
  const std::string pid = lock_field(read_all(fd), "pid");
  return all_digits(pid) ? pid : std::string("unknown");
}

int take_lock_file(const fs::path& file, int op, const std::string& where, std::string* holder,
                   bool* created) {
  std::error_code ec;
  for (int attempt = 0;; ++attempt) {
    if (created) *created = !fs::exists(fs::symlink_status(file, ec));
    const int fd = open_lock_file(file, where);
    if (::flock(fd, op | LOCK_NB) != 0) {
      const int err = errno;
      if (holder) *holder = lock_holder(fd);
      ::close(fd);
      if (err == EWOULDBLOCK) return -1;
      throw InputError(where + ": cannot lock " + file.filename().string() + " (" +
                       std::strerror(err) + ")");
    }
    struct stat held {
    }, named{};
    if (::fstat(fd, &held) == 0 && ::stat(file.c_str(), &named) == 0 &&
        held.st_ino == named.st_ino && held.st_dev == named.st_dev)
      return fd;
    ::close(fd);
    if (attempt == 100)
      throw InputError(where + ": its lock file " + file.filename().string() +
                       " keeps being replaced");
  }
}

void drop_lock_file(int fd, const fs::path& file) {
  struct stat held {
  }, named{};
  if (::fstat(fd, &held) == 0 && ::lstat(file.c_str(), &named) == 0 &&
      held.st_ino == named.st_ino && held.st_dev == named.st_dev)
    ::unlink(file.c_str());
  ::close(fd);
}

RunFolder::RunFolder(const std::string& dir, const std::string& command, const std::string& flag)
    : dir_(dir), command_(command), flag_(flag) {
  const std::string where = flag_ + " '" + dir + "'";
  if (dir.empty()) throw InputError(flag_ + " must name a folder");
  std::error_code ec;
  const auto status = fs::status(dir_, ec);
  if (fs::exists(status) && !fs::is_directory(status))
    throw InputError(where + " is a file, not a folder");
  for (fs::path p = fs::absolute(dir_, ec); !p.empty() && !fs::exists(fs::symlink_status(p, ec));
       p = p.parent_path())
    created_dirs_.push_back(p);
  fs::create_directories(dir_, ec);
  if (ec) throw InputError(where + ": cannot create the folder (" + ec.message() + ")");
  std::string pid;
  fd_ = take_lock_file(dir_ / kLockFile, LOCK_EX, where, &pid, &created_lock_);
  if (fd_ < 0) throw InputError(where + " is in use by another gaitlab run (pid " + pid + ")");
  previous_ = lock_field(read_all(fd_), "gaitlab");
  // The pid for the message of a second run; the folder's owner stays as it was until claim().
  const std::string text = (previous_.empty() ? "" : "gaitlab " + previous_ + "\n") + "pid " +
                           std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw InputError(where + ": cannot write its lock file " + kLockFile + " (" +
                     std::strerror(err) + ")");
  }
}

RunFolder::~RunFolder() {
  if (fd_ < 0) return;
  if (!claimed_) {  // under the lock still: nobody else is inside
    std::error_code ec;
    if (created_lock_) fs::remove(dir_ / kLockFile, ec);
    for (const auto& d : created_dirs_) fs::remove(d, ec);  // only while empty
  }
  ::close(fd_);  // closing releases the flock
}

void RunFolder::finish() {
  if (fd_ < 0) return;
  drop_lock_file(fd_, dir_ / kLockFile);
  fd_ = -1;
}

std::vector<std::string> RunFolder::entries() const {
  return list(dir_);
}

std::vector<std::string> RunFolder::entries(const std::string& sub) const {
  return list(dir_ / sub);
}

void RunFolder::claim() {
  const std::string text = "gaitlab " + command_ + "\npid " + std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    throw InputError(flag_ + " '" + dir_.string() + "': cannot write its lock file " + kLockFile +
                     " (" + std::strerror(errno) + ")");
  previous_ = command_;
  claimed_ = true;
  // Under the lock no other writer is active: any temporary here is a killed writer's.
  std::error_code ec;
  std::vector<fs::path> folders{dir_};
  for (auto& e : fs::directory_iterator(dir_, ec))
    if (e.is_directory(ec)) folders.push_back(e.path());
  for (auto& f : folders)
    for (auto& e : fs::directory_iterator(f, ec))
      if (e.is_regular_file(ec) && is_temporary_name(e.path().filename().string()))
        fs::remove(e.path(), ec);
}

void RunFolder::write(const std::string& relative, const std::string& text) {
  write_file_atomic(path(relative).string(), text);
  if (after_step) after_step("write " + relative);
}

void RunFolder::rename(const std::string& from, const std::string& to) {
  std::error_code ec;
  fs::rename(path(from), path(to), ec);
  if (ec)
    throw InputError(flag_ + " '" + dir_.string() + "': cannot rename " + from + " to " + to +
                     " (" + ec.message() + ")");
  if (after_step) after_step("rename " + from + " " + to);
}

void RunFolder::remove(const std::string& relative) {
  std::error_code ec;
  fs::remove_all(path(relative), ec);
  if (ec)
    throw InputError(flag_ + " '" + dir_.string() + "': cannot remove " + relative + " (" +
                     ec.message() + ")");
  if (after_step) after_step("remove " + relative);
}

std::string RunFolder::refusal(const std::string& why) const {
  return flag_ + " '" + dir_.string() + "' holds " + list_entries(entries()) + ": " + why;
}

void check_output_file(const std::string& path, const std::string& flag, bool force) {
  if (path.empty()) throw InputError(flag + " must name a file");
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (fs::is_directory(status) || path.back() == '/')
    throw InputError(flag + " '" + path + "' is a folder; name a file to write");
  if (fs::exists(status) && !force)
    throw InputError(flag + " '" + path +
                     "' exists; nothing is overwritten unless --force is given");
}

}  // namespace gaitlab
