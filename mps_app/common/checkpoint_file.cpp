#include "common/checkpoint_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pamg/error.hpp"

namespace pamg::mps {

namespace {
constexpr std::string_view kMagic = "PAMGCKPT";
constexpr std::uint32_t kVersion = 1;

std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void append_u64(std::string& b, std::uint64_t v) {
  b.append(reinterpret_cast<const char*>(&v), sizeof v);
}

[[noreturn]] void io_error(const std::string& what, const std::string& path) {
  throw Error(what + " " + path + ": " + std::strerror(errno));
}
}  // namespace

void write_file_atomically(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) io_error("cannot create", tmp);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) {
      const int e = errno;
      ::close(fd);
      errno = e;
      io_error("cannot write", tmp);
    }
    done += static_cast<std::size_t>(w);
  }
  // The data must be on disk before the rename makes it the checkpoint.
  if (::fsync(fd) != 0) {
    ::close(fd);
    io_error("cannot sync", tmp);
  }
  if (::close(fd) != 0) io_error("cannot close", tmp);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) io_error("cannot rename " + tmp + " to", path);
  // And the rename itself (the directory entry) survives a crash of the machine.
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

CheckpointWriter::CheckpointWriter(std::string_view application) {
  buf_.append(kMagic);
  buf_.append(reinterpret_cast<const char*>(&kVersion), sizeof kVersion);
  append_u64(buf_, application.size());
  buf_.append(application);
}

void CheckpointWriter::put_bytes(std::string_view tag, const void* data, std::size_t elem,
                                 std::size_t count) {
  append_u64(buf_, tag.size());
  buf_.append(tag);
  append_u64(buf_, elem);
  append_u64(buf_, count);
  buf_.append(static_cast<const char*>(data), elem * count);
}

void CheckpointWriter::put_raw(std::string_view tag, std::size_t elem, std::size_t count,
                               std::string_view bytes) {
  if (bytes.size() != elem * count)
    throw Error("checkpoint field '" + std::string(tag) + "': " + std::to_string(bytes.size()) +
                " bytes for " + std::to_string(count) + " elements of " + std::to_string(elem));
  put_bytes(tag, bytes.data(), elem, count);
}

void CheckpointWriter::write(const std::string& path) {
  std::string out = buf_;
  append_u64(out, fnv1a(buf_));
  write_file_atomically(path, out);
}

std::string read_text_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error("cannot read " + path + " (no such file?)");
  std::ostringstream s;
  s << f.rdbuf();
  if (f.bad()) throw Error("reading " + path + " failed");
  return s.str();
}

CheckpointReader::CheckpointReader(const std::string& path, std::string_view application)
    : path_(path) {
  if (!std::filesystem::is_regular_file(path))
    throw Error("cannot read checkpoint " + path + " (no such file?)");
  buf_ = read_text_file(path);
  if (buf_.size() < kMagic.size() + 4 + 8 + 8 || buf_.compare(0, kMagic.size(), kMagic) != 0)
    fail("not a pamg checkpoint (bad magic or too short)");
  end_ = buf_.size() - 8;
  std::uint64_t sum;
  std::memcpy(&sum, buf_.data() + end_, 8);
  if (sum != fnv1a(std::string_view(buf_).substr(0, end_)))
    fail("checksum mismatch (the file is corrupt or truncated)");
  pos_ = kMagic.size();
  std::uint32_t version;
  std::memcpy(&version, buf_.data() + pos_, 4);
  pos_ += 4;
  if (version != kVersion)
    fail("format version " + std::to_string(version) + ", this build reads version " +
         std::to_string(kVersion));
  std::uint64_t len;
  std::memcpy(&len, buf_.data() + pos_, 8);
  pos_ += 8;
  if (len > end_ - pos_) fail("truncated application name");
  const std::string_view app(buf_.data() + pos_, len);
  pos_ += len;
  if (app != application)
    fail("written by '" + std::string(app) + "', not by '" + std::string(application) + "'");
}

void CheckpointReader::fail(const std::string& what) const {
  throw Error("checkpoint " + path_ + ": " + what);
}

std::size_t CheckpointReader::get_count(std::string_view tag, std::size_t elem) {
  auto u64 = [&](const char* what) {
    if (end_ - pos_ < 8) fail(std::string("truncated at ") + what + " of '" + std::string(tag) + "'");
    std::uint64_t v;
    std::memcpy(&v, buf_.data() + pos_, 8);
    pos_ += 8;
    return v;
  };
  const std::uint64_t len = u64("the tag");
  if (len > end_ - pos_) fail("truncated tag, expected '" + std::string(tag) + "'");
  const std::string_view got(buf_.data() + pos_, len);
  pos_ += len;
  if (got != tag) fail("field '" + std::string(got) + "' where '" + std::string(tag) + "' belongs");
  const std::uint64_t e = u64("the element size");
  if (e != elem)
    fail("field '" + std::string(tag) + "' has " + std::to_string(e) + "-byte elements, expected " +
         std::to_string(elem));
  const std::uint64_t count = u64("the count");
  if (elem != 0 && count > (end_ - pos_) / elem)
    fail("field '" + std::string(tag) + "' claims " + std::to_string(count) +
         " elements, more than the file holds");
  pending_count_ = count;
  header_read_ = true;
  return count;
}

void CheckpointReader::get_bytes(std::string_view tag, void* out, std::size_t elem,
                                 std::size_t count, bool read_header) {
  if (read_header) {
    if (get_count(tag, elem) != count)
      fail("field '" + std::string(tag) + "' has " + std::to_string(pending_count_) +
           " elements, expected " + std::to_string(count));
  }
  if (!header_read_) fail("internal: no header for '" + std::string(tag) + "'");
  if (elem * count > 0) std::memcpy(out, buf_.data() + pos_, elem * count);
  pos_ += elem * count;
  header_read_ = false;
}

std::string CheckpointReader::get_string(std::string_view tag) {
  const std::size_t n = get_count(tag, 1);
  std::string s(buf_.data() + pos_, n);
  pos_ += n;
  header_read_ = false;
  return s;
}

FileMark mark_file(const std::string& path) {
  const std::string bytes = read_text_file(path);
  return {bytes.size(), fnv1a(bytes)};
}

void restore_file(const std::string& path, const FileMark& mark) {
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw Error("resume: cannot read " + path + ", the checkpoint needs its first " +
                std::to_string(mark.bytes) + " bytes (rows would be lost)");
  std::string head(mark.bytes, '\0');
  f.read(head.data(), static_cast<std::streamsize>(mark.bytes));
  if (static_cast<std::uint64_t>(f.gcount()) != mark.bytes)
    throw Error("resume: " + path + " has " + std::to_string(f.gcount()) +
                " bytes, the checkpoint needs its first " + std::to_string(mark.bytes) +
                " bytes (rows would be lost)");
  f.close();
  if (fnv1a(head) != mark.checksum)
    throw Error("resume: the first " + std::to_string(mark.bytes) + " bytes of " + path +
                " are not the ones the checkpoint was written with (a file of another run or "
                "scene beside this checkpoint?)");
  std::filesystem::resize_file(path, mark.bytes);
}

std::vector<CheckpointReader::Field> CheckpointReader::all_fields() {
  std::vector<Field> out;
  while (pos_ < end_) {
    if (end_ - pos_ < 8) fail("truncated field header");
    std::uint64_t len;
    std::memcpy(&len, buf_.data() + pos_, 8);
    if (len > end_ - pos_ - 8) fail("truncated tag");
    Field f;
    f.tag.assign(buf_.data() + pos_ + 8, len);
    if (end_ - pos_ - 8 - len < 8) fail("truncated element size of '" + f.tag + "'");
    std::uint64_t elem;
    std::memcpy(&elem, buf_.data() + pos_ + 8 + len, 8);
    f.elem = elem;
    f.count = get_count(f.tag, f.elem);
    f.bytes.assign(buf_.data() + pos_, f.elem * f.count);
    pos_ += f.elem * f.count;
    header_read_ = false;
    out.push_back(std::move(f));
  }
  return out;
}

void CheckpointReader::finish() const {
  if (pos_ != end_)
    fail(std::to_string(end_ - pos_) + " bytes left unread (written by another build?)");
}

}  // namespace pamg::mps
