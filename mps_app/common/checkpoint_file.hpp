#pragma once
// Checkpoint files of the time-stepping applications: a binary record built in memory
// (CheckpointWriter), written atomically (write to <path>.tmp, fsync, rename over <path>, fsync
// the directory: a kill at any instant leaves either the old file or the new one, never a
// torn one), and read back with every field checked (CheckpointReader: a truncated, corrupt or
// foreign file is a pamg::Error naming the file and the field, never garbage state).
//
// Layout: magic "PAMGCKPT", format version, the application's name, the fields in the order
// written (each prefixed by a tag naming it), and an FNV-1a checksum of all that precedes it.
// Values are stored as their bytes (the checkpoint is for the machine that wrote it: a resume
// continues bitwise).
#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace pamg::mps {

class CheckpointWriter {
 public:
  explicit CheckpointWriter(std::string_view application);

  template <class T>
  void put(std::string_view tag, const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put_bytes(tag, &v, sizeof(T), 1);
  }
  template <class T>
  void put(std::string_view tag, const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put_bytes(tag, v.data(), sizeof(T), v.size());
  }
  void put(std::string_view tag, const std::string& s) { put_bytes(tag, s.data(), 1, s.size()); }
  // Positions and velocities (Eigen's fixed-size vectors are not trivially copyable): stored
  // as D doubles each.
  template <int D>
  void put_points(std::string_view tag, const std::vector<Eigen::Matrix<double, D, 1>>& v) {
    std::vector<double> flat(static_cast<std::size_t>(D) * v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
      for (int k = 0; k < D; ++k) flat[D * i + k] = v[i][k];
    put(tag, flat);
  }

  // A field as all_fields() gives it (element size, count, bytes): for tools and tests that
  // copy or edit a checkpoint.
  void put_raw(std::string_view tag, std::size_t elem, std::size_t count, std::string_view bytes);

  // Appends the checksum and writes the file atomically; throws pamg::Error on any I/O error.
  void write(const std::string& path);

 private:
  void put_bytes(std::string_view tag, const void* data, std::size_t elem, std::size_t count);
  std::string buf_;
};

class CheckpointReader {
 public:
  // Reads the whole file and checks magic, version, application and checksum.
  CheckpointReader(const std::string& path, std::string_view application);

  template <class T>
  T get(std::string_view tag) {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    get_bytes(tag, &v, sizeof(T), 1, true);
    return v;
  }
  template <class T>
  std::vector<T> get_vector(std::string_view tag) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t n = get_count(tag, sizeof(T));
    std::vector<T> v(n);
    get_bytes(tag, v.data(), sizeof(T), n, false);
    return v;
  }
  std::string get_string(std::string_view tag);
  template <int D>
  std::vector<Eigen::Matrix<double, D, 1>> get_points(std::string_view tag) {
    const auto flat = get_vector<double>(tag);
    if (flat.size() % D != 0)
      fail("field '" + std::string(tag) + "' holds " + std::to_string(flat.size()) +
           " doubles, not a whole number of " + std::to_string(D) + "D points");
    std::vector<Eigen::Matrix<double, D, 1>> v(flat.size() / D);
    for (std::size_t i = 0; i < v.size(); ++i)
      for (int k = 0; k < D; ++k) v[i][k] = flat[D * i + k];
    return v;
  }
  const std::string& path() const { return path_; }
  // A pamg::Error "checkpoint <path>: <what>" (for the applications' own consistency checks).
  [[noreturn]] void fail(const std::string& what) const;
  // Every field not read yet, in order: the checkpoint's whole content for tools and tests
  // (compare two checkpoints field by field, edit one).
  struct Field {
    std::string tag;
    std::size_t elem = 0, count = 0;
    std::string bytes;
  };
  std::vector<Field> all_fields();
  // Throws unless every field has been read (a file from another build of the application).
  void finish() const;

 private:
  std::size_t get_count(std::string_view tag, std::size_t elem);
  void get_bytes(std::string_view tag, void* out, std::size_t elem, std::size_t count,
                 bool read_header);
  std::string path_;
  std::string buf_;
  std::size_t pos_ = 0;
  std::size_t end_ = 0;  // where the checksum starts
  std::size_t pending_count_ = 0;
  bool header_read_ = false;
};

// The whole file (a scene file kept in a checkpoint); throws pamg::Error naming it.
std::string read_text_file(const std::string& path);

// Writes text to path atomically (same protocol as CheckpointWriter::write).
void write_file_atomically(const std::string& path, std::string_view bytes);

// A text output that a run appends to as it goes (front.csv, torque.csv): its length and the
// checksum of its bytes when a checkpoint was written. A resume cuts the file back to the mark
// (the rows a killed run wrote after the checkpoint, maybe a torn last line, come again from
// the resumed steps) and appends to it; a file shorter than the mark, or whose first bytes are
// not the ones the checkpoint saw (another run's file beside this checkpoint), is refused.
struct FileMark {
  std::uint64_t bytes = 0;
  std::uint64_t checksum = 0;
};
// The mark of the file as it is now (flush the stream first). Throws naming the file.
FileMark mark_file(const std::string& path);
// Cuts path back to the mark, after checking it; throws pamg::Error naming the file.
void restore_file(const std::string& path, const FileMark& mark);

}  // namespace pamg::mps
