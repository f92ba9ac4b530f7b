#include "core/csv.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>

#include "core/error.hpp"

namespace gaitlab {

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string item;
  std::stringstream in(line);
  while (std::getline(in, item, ',')) {
    while (!item.empty() && (item.back() == '\r' || item.back() == ' ')) item.pop_back();
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    out.push_back(item);
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
}  // namespace

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  std::string list;
  for (auto& c : columns) list += (list.empty() ? "" : ",") + c;
  throw InputError("no column '" + name + "' (columns: " + list + ")");
}

bool CsvTable::has_column(const std::string& name) const {
  for (auto& c : columns)
    if (c == name) return true;
  return false;
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  const std::string& s = rows.at(row).at(col);
  double v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  const std::string where = (source.empty() ? std::string() : "'" + source + "' ") + "row " +
                            std::to_string(row + 1) + ", column '" + columns[col] + "'";
  if (ec != std::errc() || ptr != s.data() + s.size() || s.empty())
    throw InputError(where + ": '" + s + "' is not a number");
  if (!std::isfinite(v)) throw InputError(where + ": value is not finite (" + s + ")");
  return v;
}

std::string CsvTable::comment_value(const std::string& key) const {
  const std::string prefix = key + ":";
  for (auto& c : comments)
    if (c.rfind(prefix, 0) == 0) {
      std::string v = c.substr(prefix.size());
      while (!v.empty() && v.front() == ' ') v.erase(v.begin());
      return v;
    }
  return {};
}

std::string CsvTable::to_string() const {
  std::string out;
  for (auto& c : comments) {
    out += "# ";
    out += c;
    out += '\n';
  }
  auto line = [&](const std::vector<std::string>& cells) {  // appended in place: no temporaries
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i) out += ',';
      out += cells[i];
    }
    out += '\n';
  };
  line(columns);
  for (auto& r : rows) line(r);
  return out;
}

CsvTable read_csv(const std::string& path, const CsvOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path + "': no such file or not readable");
  std::stringstream text;
  text << in.rdbuf();
  return parse_csv(text.str(), path, options);
}

bool parse_number(const std::string& s, double& v) {
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && ec == std::errc() && ptr == s.data() + s.size();
}

bool parse_count(const std::string& s, std::size_t& v) {
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && ec == std::errc() && ptr == s.data() + s.size();
}

bool numeric_row(const std::vector<std::string>& cells) {
  double v = 0;
  for (auto& s : cells)
    if (!parse_number(s, v)) return false;
  return !cells.empty();
}

namespace {
// A header names each column once: with two columns of one name a reader picks one of them
// silently (gait fronts once had the commanded and the achieved `speed`).
void check_unique(const std::vector<std::string>& columns, const std::string& what) {
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    auto [it, fresh] = seen.emplace(columns[i], i);
    if (!fresh)
      throw InputError("'" + what + "': column '" + columns[i] + "' appears twice in the header " +
                       "(columns " + std::to_string(it->second + 1) + " and " +
                       std::to_string(i + 1) + ")");
  }
}
}  // namespace

CsvTable parse_csv(const std::string& text, const std::string& what, const CsvOptions& options) {
  std::istringstream in(text);
  CsvTable t;
  t.source = what;
  std::string line;
  std::size_t lineno = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (options.keep_rows_before_damage && in.eof()) {  // no newline after it: torn
      t.damaged = true;
      break;
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '#') {
      std::string c = line.substr(1);
      if (!c.empty() && c[0] == ' ') c.erase(c.begin());
      t.comments.push_back(c);
      continue;
    }
    auto cells = split(line);
    if (!header_seen) {
      header_seen = true;
      if (!numeric_row(cells)) {
        t.columns = cells;
        check_unique(t.columns, what);
        continue;
      }
      // A row of numbers is data: never swallow it as a header.
      if (options.headerless_columns.empty())
        throw InputError("'" + what + "' line " + std::to_string(lineno) +
                         ": the first row is numbers, not a header naming the columns");
      t.columns = options.headerless_columns;
      t.headerless = true;
      check_unique(t.columns, what);
    }
    if (cells.size() != t.columns.size() && options.keep_rows_before_damage) {
      t.damaged = true;
      break;
    }
    if (cells.size() != t.columns.size())
      throw InputError("'" + what + "' line " + std::to_string(lineno) + ": " +
                       std::to_string(cells.size()) + " fields, " +
                       (t.headerless ? "expected " + std::to_string(t.columns.size()) +
                                           " (headerless: one per column " + t.columns.front() +
                                           ".." + t.columns.back() + ")"
                                     : "header has " + std::to_string(t.columns.size())));
    t.rows.push_back(cells);
  }
  if (!header_seen && !t.damaged) throw InputError("'" + what + "' has no header row");
  return t;
}

void write_file_atomic(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (path.empty() || fs::is_directory(target, ec) || !target.has_filename())
    throw InputError("cannot write '" + path + "': it is a folder");
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec)
      throw InputError("cannot create folder '" + target.parent_path().string() +
                       "': " + ec.message());
  }
  // A name no other writer uses (pid + counter, O_EXCL against a stale leftover of the same
  // pid), so concurrent writers never share a temporary; it is removed on every error path.
  static std::atomic<unsigned long> counter{0};
  fs::path tmp;
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    tmp = target.string() + ".tmp." + std::to_string(::getpid()) + "." +
          std::to_string(counter.fetch_add(1));
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && (errno != EEXIST || attempt > 100))
      throw InputError("cannot write '" + path + "': " + std::strerror(errno));
  }
  auto fail = [&](const std::string& what, int err) {
    if (fd >= 0) ::close(fd);
    fs::remove(tmp, ec);
    throw InputError(what + " '" + path + "': " + std::strerror(err));
  };
  for (std::size_t done = 0; done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("failed writing", errno);
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    fd = -1;
    fail("failed writing", errno);
  }
  fd = -1;
  if (::rename(tmp.c_str(), target.c_str()) != 0) fail("cannot write", errno);
}

void write_csv(const std::string& path, const CsvTable& table) {
  write_file_atomic(path, table.to_string());
}

std::string format_double(double v) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;
  return std::string(buf, ptr);
}

}  // namespace gaitlab
