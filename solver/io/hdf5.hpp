#pragma once
// A thin RAII layer over the HDF5 C API: files, groups, 1-D/2-D datasets of double, int64, int32
// and uint8, string and scalar attributes. Every failure throws IoError (writing) or
// CorruptFileError (reading) with the file and object named. HDF5's own error printing is off.

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace gouge::h5 {

class Handle {
public:
    Handle() = default;
    Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
    Handle& operator=(Handle&& o) noexcept;
    ~Handle() { reset(); }
    void reset();
    hid_t release() {  // the caller closes it now
        const hid_t id = id_;
        id_ = -1;
        return id;
    }
    hid_t id() const { return id_; }
    bool valid() const { return id_ >= 0; }

private:
    hid_t id_ = -1;
    herr_t (*close_)(hid_t) = nullptr;
};

void silence_errors();

class File {
public:
    static File create(const std::string& path);     // truncates
    static File open_read(const std::string& path);  // CorruptFileError if not HDF5
    hid_t id() const { return h_.id(); }
    const std::string& path() const { return path_; }
    // Bytes of the file on disk when opened for reading: no dataset in it can hold more (a
    // corrupt header declaring more is refused before anything is allocated).
    std::uint64_t bytes() const { return bytes_; }
    void flush();
    void close();  // throws IoError if the last writes fail

private:
    Handle h_;
    std::string path_;
    std::uint64_t bytes_ = 0;
};

// Groups are addressed by path from the file root ("/state").
void make_group(const File& f, const std::string& path);
bool exists(const File& f, const std::string& path);
std::vector<std::string> children(const File& f, const std::string& group);

// Reads every dataset of the file and checks it against its checksum (CorruptFileError naming
// the first dataset that fails, or has none); returns the bytes read.
std::uint64_t verify_checksums(const File& f);

// Datasets: `cols` = 1 writes a 1-D dataset of `rows` values; otherwise rows x cols, row major.
void write(const File& f, const std::string& path, const double* data, size_t rows,
           size_t cols = 1);
void write(const File& f, const std::string& path, const std::int64_t* data, size_t rows,
           size_t cols = 1);
void write(const File& f, const std::string& path, const std::int32_t* data, size_t rows,
           size_t cols = 1);
void write(const File& f, const std::string& path, const std::uint8_t* data, size_t rows,
           size_t cols = 1);
void write_string(const File& f, const std::string& path, const std::string& text);

struct Shape {
    size_t rows = 0, cols = 1;
};
Shape shape(const File& f, const std::string& path);
std::vector<double> read_double(const File& f, const std::string& path, Shape* s = nullptr);
std::vector<std::int64_t> read_int64(const File& f, const std::string& path, Shape* s = nullptr);
std::vector<std::int32_t> read_int32(const File& f, const std::string& path, Shape* s = nullptr);
std::vector<std::uint8_t> read_uint8(const File& f, const std::string& path, Shape* s = nullptr);
std::string read_string(const File& f, const std::string& path);

// Attributes on an object (group or dataset) at `path`.
void attr(const File& f, const std::string& path, const std::string& name, const std::string& v);
void attr(const File& f, const std::string& path, const std::string& name, double v);
void attr(const File& f, const std::string& path, const std::string& name, std::int64_t v);
bool has_attr(const File& f, const std::string& path, const std::string& name);
std::string attr_string(const File& f, const std::string& path, const std::string& name);
double attr_double(const File& f, const std::string& path, const std::string& name);
std::int64_t attr_int64(const File& f, const std::string& path, const std::string& name);

}  // namespace gouge::h5
